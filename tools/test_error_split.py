#!/usr/bin/env python3
"""tools/error_split.py on a tiny glossy frame against a trc pt reference: with the default run's SH order
deliberately tiny (2), the band-limit variant lowers the glossy pixels' error; the per-material pixel counts add up
to the image; the whole image's split is the pixel-weighted mean of the materials'; the interpolation variant has
records at (nearly) every pixel that needs one; bad input is one line with exit status 2 and nothing written.

    tools/test_error_split.py --trc PATH --out DIR

Exit 77 (skipped) without the venv's packages.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.path.join(ROOT, "tools", "error_split.py")
W, H = 40, 32


def group_mean(rows, metric, key):
    """The pixel-weighted mean of a variant's own error over rows ("default": the default run's; "pt": trc pt's)."""
    n = sum(r["pixels"] for r in rows)
    return sum(r["pixels"] * (r[metric][key] if key in ("default", "pt") else r[metric][key]["own"]) for r in rows) / n


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--trc", required=True)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    try:
        import flip_evaluator  # noqa: F401
        import OpenEXR  # noqa: F401
    except ImportError as e:
        print(f"skipped: {e}")
        return 77
    shutil.rmtree(args.out, ignore_errors=True)
    failures = []
    out = os.path.join(args.out, "split")
    r = subprocess.run([sys.executable, TOOL, "--trc", args.trc, "--scenes", "scenes/glossy-spheres.json", "--resolution", f"{W}x{H}",
                        "--spp", "4", "--sh-order", "2", "--reference", "pt", "--ref-spp", "64", "--out", out, "--quiet"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        failures.append(f"split: exit {r.returncode}: {r.stderr.strip()[-400:]}")
    else:
        with open(os.path.join(out, "table.json")) as f:
            result = json.load(f)["scenes"][0]
        rows = {row["material"]: row for row in result["rows"]}
        materials = [row for row in result["rows"] if row["material"] != "all"]
        if rows["all"]["pixels"] != W * H or sum(m["pixels"] for m in materials) != W * H:
            failures.append(f"pixel counts: all {rows['all']['pixels']}, materials {[(m['material'], m['pixels']) for m in materials]}, "
                            f"expected both to make {W * H}")
        for metric in ["relmse", "flip"]:
            for key in ["default", "band", "interp", "noise", "pt"]:
                whole = rows["all"][metric][key] if key in ("default", "pt") else rows["all"][metric][key]["own"]
                if abs(group_mean(materials, metric, key) - whole) > 1e-9 + 1e-6 * abs(whole):
                    failures.append(f"{metric} {key}: the image's {whole} is not its materials' pixel-weighted mean "
                                    f"{group_mean(materials, metric, key)}")
        glossy = [m for m in materials if m["material"].endswith(("(phong)", "(ggx)"))]
        if not glossy:
            failures.append(f"no glossy material among {list(rows)}")
        else:
            default, band = group_mean(glossy, "relmse", "default"), group_mean(glossy, "relmse", "band")
            # Order 2 (bands 0, 1) cannot hold the Phong floor's or the GGX lobes' highlights: order 12 must do much better.
            if not band < 0.7 * default:
                failures.append(f"glossy pixels' relMSE: band-limit variant (order {result['runs']['band']['sh_order']}) {band:.5f} "
                                f"against the order-2 default's {default:.5f}, expected below 0.7x")
            if result["runs"]["band"]["hemisphere"] != result["runs"]["default"]["hemisphere"]:
                failures.append(f"band-limit variant gathered with other strata: {result['runs']}")
        need = result["pixels_asking"]
        if not (result["runs"]["interp"]["records"] > 0.6 * need and result["runs"]["interp"]["records"] > 2 * result["runs"]["default"]["records"]):
            failures.append(f"records per pixel needing one: interpolation {result['runs']['interp']['records'] / need:.2f}, "
                            f"default {result['runs']['default']['records'] / need:.2f}; expected > 0.6 and > 2x the default's")
    for bad, expect in [(["--resolution", "0x5"], "--resolution"), (["--scenes", "scenes/nope.json"], "nope.json"),
                        (["--spp", "0"], "--spp"), (["--frame", "99"], "out of range")]:
        bad_out = os.path.join(args.out, "bad")
        r = subprocess.run([sys.executable, TOOL, "--trc", args.trc, "--scenes", "scenes/glossy-spheres.json", "--out", bad_out] + bad,
                           capture_output=True, text=True)
        lines = r.stderr.strip().splitlines()
        if r.returncode != 2 or len(lines) != 1 or expect not in lines[0] or os.path.exists(bad_out):
            failures.append(f"{' '.join(bad)}: exit {r.returncode}, stderr {r.stderr!r}, expected one line naming {expect!r}, exit 2, "
                            "nothing written")
    for f in failures:
        print("FAILED:", f)
    print(f"{'passed' if not failures else f'{len(failures)} failed'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

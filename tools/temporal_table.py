#!/usr/bin/env python3
"""Temporal caching against per-frame caching on animated scenes: records, time, flicker, error.

    tools/temporal_table.py [--scenes A.json,B.json] [--mode radiance|diffuse] [--frames A:B]
        [--resolution WxH] [--spp N] [--ref-spp N] [--temporal LIST] [--out DIR] [--trc PATH]

For each scene: a pt reference sequence at --ref-spp, then the cache mode with every --temporal
mode. For each run: records created over the sequence (new hemisphere samplings, replacements
included), wall time of the sequence, flicker (`trc diff`'s temporal error against the reference),
mean relMSE per frame, the largest frame-to-frame jump (popping) and records expired. Writes
DIR/table.md (and prints it) with the ratios of each mode to `off`.

Options and defaults:
  --scenes LIST     (default scenes/glossy-spheres.json,scenes/moving-light.json,scenes/flythrough.json)
  --mode M          cache mode (default radiance)
  --frames A:B      (default 0:59)
  --resolution WxH  (default 96x96)
  --spp N           cache modes' samples per pixel (default 8)
  --ref-spp N       the pt reference's (default 256)
  --temporal LIST   (default off,lifespan,extrapolated,interpolated,auto)
  --out DIR         renders and table.md (default out/temporal)
  --trc PATH        trc executable (default build/release/trc)

Exit status 0, or 2 on bad input (one line).
"""

import argparse
import json
import os
import subprocess
import sys

from tool_util import write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def render(trc, scene, out, args):
    """Runs trc render; returns its stats.json."""
    subprocess.run([trc, "render", scene, "--quiet", "--out", out] + args, check=True)
    return json.load(open(os.path.join(out, "stats.json")))


def diff(trc, test, ref):
    r = subprocess.run([trc, "diff", test, ref, "--json"], check=True, capture_output=True, text=True)
    return json.loads(r.stdout)


def main():
    p = argparse.ArgumentParser(description="temporal caching against per-frame caching")
    p.add_argument("--scenes", default="scenes/glossy-spheres.json,scenes/moving-light.json,scenes/flythrough.json")
    p.add_argument("--mode", choices=["radiance", "diffuse"], default="radiance")
    p.add_argument("--frames", default="0:59")
    p.add_argument("--resolution", default="96x96")
    p.add_argument("--spp", type=int, default=8)
    p.add_argument("--ref-spp", type=int, default=256)
    p.add_argument("--temporal", default="off,lifespan,extrapolated,interpolated,auto")
    p.add_argument("--out", default="out/temporal")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"))
    a = p.parse_args()
    for s in a.scenes.split(","):
        if not os.path.isfile(s):
            print("temporal_table.py: error: %s: no such scene file" % s, file=sys.stderr)
            return 2
    common = ["--frames", a.frames, "--resolution", a.resolution]
    lines = ["| scene | temporal | records created | vs off | seconds | speed-up | flicker | vs off | mean relMSE | vs off | max jump | expired |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in a.scenes.split(","):
        name = os.path.splitext(os.path.basename(s))[0]
        ref = os.path.join(a.out, name, "reference")
        first, last = (int(x) for x in a.frames.split(":"))
        if not all(os.path.isfile(os.path.join(ref, "frame_%04d.exr" % f)) for f in range(first, last + 1)):
            render(a.trc, s, ref, common + ["--mode", "pt", "--spp", str(a.ref_spp), "--seed", "77"])
        base = None
        for t in a.temporal.split(","):
            out = os.path.join(a.out, name, t)
            st = render(a.trc, s, out, common + ["--mode", a.mode, "--spp", str(a.spp), "--temporal", t])
            d = diff(a.trc, out, ref)
            row = {"records": sum(f["records_created"] for f in st["frames"]), "seconds": st["total_seconds"], "flicker": d["flicker"],
                   "relmse": d["mean_relmse"], "jump": d["max_jump_test"], "expired": sum(f.get("records_expired", 0) for f in st["frames"]),
                   "as": st.get("temporal", {}).get("mode", t)}
            if t == "off":
                base = row
            b = base or row
            label = t if row["as"] == t else "%s (%s)" % (t, row["as"])
            lines.append("| %s | %s | %d | %.2f | %.2f | %.1fx | %.4g | %.2f | %.4g | %.2f | %.4g | %d |" % (
                name, label, row["records"], row["records"] / b["records"], row["seconds"], b["seconds"] / row["seconds"], row["flicker"],
                row["flicker"] / b["flicker"], row["relmse"], row["relmse"] / b["relmse"], row["jump"], row["expired"]))
            print(lines[-1], flush=True)
    write_table(a.out, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())

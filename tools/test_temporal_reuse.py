#!/usr/bin/env python3
"""tools/temporal_reuse.py on tiny runs: a still sequence (no flicker at all, so no ratio to take) writes its table
instead of failing, a moving one gives per-frame caching's row 1.00x in every ratio, and bad input is one line with
exit status 2.

    tools/test_temporal_reuse.py --trc PATH --out DIR
"""

import argparse
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.path.join(ROOT, "tools", "temporal_reuse.py")


def run(args, out, scene):
    return subprocess.run([sys.executable, TOOL, "--trc", args.trc, "--scenes", scene, "--resolution", "16x12", "--frames", "2", "--spp", "1",
                           "--ref-spp", "2", "--reference", "pt", "--out", out, "--quiet"], capture_output=True, text=True)


def rows(out):
    with open(os.path.join(out, "table.md")) as f:
        return [line.split("|")[1:-1] for line in f if line.startswith("| ") and "---" not in line][1:]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--trc", required=True)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    shutil.rmtree(args.out, ignore_errors=True)
    failures = []
    # ghosting's sphere rests for its first 20 frames: per-frame caching and the reference do not flicker at all.
    still = os.path.join(args.out, "still")
    r = run(args, still, "scenes/ghosting.json")
    if r.returncode != 0:
        failures.append(f"still sequence: exit {r.returncode}: {r.stderr.strip()[-300:]}")
    elif not all("(off: 0)" in row[7] for row in rows(still)):
        failures.append(f"still sequence: flicker cells {[row[7] for row in rows(still)]}, expected '(off: 0)'")
    moving = os.path.join(args.out, "moving")
    r = run(args, moving, "scenes/sliding-sphere.json")
    if r.returncode != 0:
        failures.append(f"moving sequence: exit {r.returncode}: {r.stderr.strip()[-300:]}")
    else:
        off = [row for row in rows(moving) if "off" in row[1]]
        if len(off) != 1 or [c.strip() for c in (off[0][3], off[0][5], off[0][6], off[0][7])] != ["1.00x"] * 4:
            failures.append(f"moving sequence: per-frame caching's row {off}, expected 1.00x in every ratio")
    r = subprocess.run([sys.executable, TOOL, "--trc", args.trc, "--frames", "1", "--out", os.path.join(args.out, "bad")], capture_output=True, text=True)
    if r.returncode != 2 or len(r.stderr.strip().splitlines()) != 1 or os.path.exists(os.path.join(args.out, "bad")):
        failures.append(f"--frames 1: exit {r.returncode}, stderr {r.stderr!r}, expected one line, exit 2, nothing written")
    for f in failures:
        print("FAILED:", f)
    print(f"{3 - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The ghosting case of temporal caching: how long a lighting change takes to show.

    tools/ghosting.py [--scene scenes/ghosting.json] [--lifespans 5,10,20,inf] [--modes lifespan,interpolated]
        [--detection on,off] [--resolution WxH] [--ref-spp N] [--out DIR] [--trc PATH]

The scene is static for 20 frames, then an object moves (frames 20-30). For each --max-lifespan, temporal
mode and --change-detection setting, diffuse mode renders the sequence; every frame's relMSE against a pt reference sequence
is compared with per-frame caching's (`--temporal off`). A frame is ghosted when its relMSE exceeds
1.05x off's (the image-wide relMSE dilutes a ghost that covers a small region). Prints, per run, the ghosted frames and how many there are.

Exit status 0, or 2 on bad input (one line).
"""

import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(trc, scene, out, args):
    subprocess.run([trc, "render", scene, "--quiet", "--out", out] + args, check=True)


def relmse(trc, test, ref):
    r = subprocess.run([trc, "diff", test, ref, "--json"], check=True, capture_output=True, text=True)
    return [f["relmse"] for f in json.loads(r.stdout)["frames"]]


def main():
    p = argparse.ArgumentParser(description="the ghosting case of temporal caching")
    p.add_argument("--scene", default="scenes/ghosting.json")
    p.add_argument("--lifespans", default="5,10,20,inf")
    p.add_argument("--detection", default="on,off")
    p.add_argument("--modes", default="lifespan,interpolated")
    p.add_argument("--resolution", default="64x64")
    p.add_argument("--ref-spp", type=int, default=256)
    p.add_argument("--out", default="out/ghosting")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"))
    a = p.parse_args()
    if not os.path.isfile(a.scene):
        print("ghosting.py: error: %s: no such scene file" % a.scene, file=sys.stderr)
        return 2
    common = ["--resolution", a.resolution]
    ref = os.path.join(a.out, "reference")
    run(a.trc, a.scene, ref, common + ["--mode", "pt", "--spp", str(a.ref_spp), "--seed", "77"])
    run(a.trc, a.scene, os.path.join(a.out, "off"), common + ["--mode", "diffuse", "--temporal", "off"])
    off = relmse(a.trc, os.path.join(a.out, "off"), ref)
    print("per-frame caching: mean relMSE %.4g" % (sum(off) / len(off)))
    for d in a.detection.split(","):
        for n in a.lifespans.split(","):
            for m in a.modes.split(","):
                out = os.path.join(a.out, "%s-%s-%s" % (m, n, d))
                run(a.trc, a.scene, out, common + ["--mode", "diffuse", "--temporal", m, "--max-lifespan", n, "--change-detection", d])
                e = relmse(a.trc, out, ref)
                ghost = [f for f, (x, o) in enumerate(zip(e, off)) if x > 1.05 * o]
                print("--change-detection %-3s --temporal %-12s --max-lifespan %-3s: %2d ghosted frames %s, worst relMSE %.4g (off %.4g)" % (
                    d, m, n, len(ghost), ghost, max(e), max(off)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

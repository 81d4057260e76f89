#!/usr/bin/env python3
"""Record lifetimes at events: change detection (docs/algorithms.md §1.8) against the seed's delta_t_max.

    tools/lifetimes.py [--out DIR] [--trc PATH] [--resolution WxH] [--spp N] [--ref-spp N] [--frames N]
        [--parts late-light,reuse]

late-light  scenes/hard/late-light.json (the lamp comes in at frame 11), diffuse and radiance mode, every temporal
            mode, with trc's defaults (no delta_t_max, change detection on) and with the seed's (--max-lifespan 20,
            --change-detection off): the mean of frames 11.. against per-frame caching's (--temporal off), the frames
            more than 5% off it, and the worst frame's relMSE against a pt reference over per-frame caching's.
reuse       glossy-spheres, moving-light and flythrough, radiance mode, --temporal auto (interpolated where objects or
            lights move, records that never expire in flythrough, where only the camera moves), frames 0..N-1: records created,
            replacements, lives ended by a detected change, mean relMSE against a pt reference, and the share of
            the frames' time change detection took (stats.json seconds_change_detection), defaults against the seed's.

Prints markdown tables and writes them to DIR/table.md. Exit status 0, 2 on bad input (one line).
"""

import json
import os
import subprocess
import sys

import numpy as np
import OpenEXR

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_util import TRC_LUMINANCE, InputError, Parser, write_table  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LUM = np.array(TRC_LUMINANCE)
SEED = ["--max-lifespan", "20", "--change-detection", "off"]  # the seed's lifetimes: delta_t_max 20, nothing detected


def render(a, scene, out, args):
    if not os.path.isfile(os.path.join(out, "stats.json")):
        subprocess.run([a.trc, "render", scene, "--quiet", "--out", out, "--resolution", a.resolution] + args, check=True)
    with open(os.path.join(out, "stats.json")) as f:
        return json.load(f)


def relmse(a, test, ref):
    r = subprocess.run([a.trc, "diff", test, ref, "--json"], check=True, capture_output=True, text=True)
    return [f["relmse"] for f in json.loads(r.stdout)["frames"]]


def means(out):
    """The mean luminance of every frame_NNNN.exr in out, in frame order."""
    names = sorted(n for n in os.listdir(out) if n.startswith("frame_") and n.endswith(".exr"))
    return [float((OpenEXR.File(os.path.join(out, n)).channels()["RGB"].pixels @ LUM).mean()) for n in names]


def late_light(a):
    scene = os.path.join(ROOT, "scenes/hard/late-light.json")
    base = os.path.join(a.out, "late-light")
    spp = ["--spp", str(a.spp)]
    ref = os.path.join(base, "pt")
    render(a, scene, ref, ["--mode", "pt", "--spp", str(a.ref_spp), "--seed", "77"])
    lines = ["| cache | temporal | settings | mean of frames 11.. / per-frame caching's | frames > 5% off | worst frame relMSE / per-frame's |",
             "|---|---|---|---|---|---|"]
    for mode in ("diffuse", "radiance"):
        off = os.path.join(base, mode + "-off")
        render(a, scene, off, ["--mode", mode, "--temporal", "off"] + spp)
        off_err, off_mean = relmse(a, off, ref), means(off)
        for temporal in ("lifespan", "extrapolated", "interpolated"):
            for name, extra in (("defaults", []), ("seed", SEED)):
                out = os.path.join(base, "%s-%s-%s" % (mode, temporal, name))
                render(a, scene, out, ["--mode", mode, "--temporal", temporal] + spp + extra)
                err, mean = relmse(a, out, ref), means(out)
                lit = range(11, len(mean))
                ratio = sum(mean[f] for f in lit) / sum(off_mean[f] for f in lit)
                wrong = sum(1 for f in lit if abs(mean[f] - off_mean[f]) > 0.05 * off_mean[f])
                worst = max(err[f] / off_err[f] for f in lit)
                lines.append("| %s | %s | %s | %.3f | %d of %d | %.2f |" % (mode, temporal, name, ratio, wrong, len(lit), worst))
    return lines


def reuse(a):
    lines = ["| scene | settings | records created | replaced | ended by a change | mean relMSE | change detection share |", "|---|---|---|---|---|---|---|"]
    frames = ["--frames", "0:%d" % (a.frames - 1)]
    for scene in ("glossy-spheres", "moving-light", "flythrough"):
        path = os.path.join(ROOT, "scenes", scene + ".json")
        base = os.path.join(a.out, "reuse", scene)
        ref = os.path.join(base, "pt")
        render(a, path, ref, ["--mode", "pt", "--spp", str(a.ref_spp), "--seed", "77"] + frames)
        for name, extra in (("defaults", []), ("seed", SEED)):
            out = os.path.join(base, name)
            s = render(a, path, out, ["--mode", "radiance", "--spp", str(a.spp)] + frames + extra)
            fs = s["frames"]
            err = relmse(a, out, ref)
            share = sum(f.get("seconds_change_detection", 0.0) for f in fs) / sum(f["seconds"] for f in fs)
            lines.append("| %s | %s | %d | %d | %d | %.5f | %.2f%% |" % (scene, name, sum(f["records_created"] for f in fs), sum(f["records_replaced"] for f in fs),
                                                                    sum(f.get("records_change_ended", 0) for f in fs), sum(err) / len(err), 100.0 * share))
    return lines


def main():
    p = Parser(description="record lifetimes at events: change detection against delta_t_max")
    p.add_argument("--out", default="out/lifetimes")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"))
    p.add_argument("--resolution", default="64x64")
    p.add_argument("--spp", type=int, default=4)
    p.add_argument("--ref-spp", type=int, default=256)
    p.add_argument("--frames", type=int, default=60)
    p.add_argument("--parts", default="late-light,reuse")
    a = p.parse_args()
    try:
        if not os.access(a.trc, os.X_OK):
            raise InputError("--trc %s: not an executable" % a.trc)
        parts = a.parts.split(",")
        for part in parts:
            if part not in ("late-light", "reuse"):
                raise InputError("--parts: unknown part '%s' (known: late-light, reuse)" % part)
    except InputError as e:
        print("lifetimes.py: error: %s" % e, file=sys.stderr)
        return 2
    lines = ["# Record lifetimes at %s, %d spp (reference pt %d spp)" % (a.resolution, a.spp, a.ref_spp), ""]
    if "late-light" in parts:
        lines += late_light(a) + [""]
    if "reuse" in parts:
        lines += reuse(a)
    write_table(a.out, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())

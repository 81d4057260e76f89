#!/usr/bin/env python3
"""Peak memory of a temporal sequence against its length (docs/algorithms.md §1.10).

    tools/sequence_memory.py [--scene PATH] [--resolution WxH] [--frames LIST] [--spp N] [--bounces B]
        [--sh-orders LIST] [--out DIR] [--trc PATH] [--quiet]

The scene's motion (every animated object's keys, over its first key frame to its last) is repeated back and forth
until the longest --frames, so that a sequence of any length moves as steadily as the scene does. For each length:
radiance mode with trc's defaults and with `--temporal off`, and the defaults in `--temporal lifespan`; for each
run its peak memory (stats.json `peak_rss_mb`), CPU seconds, and the records held after pass 1 (stats.json
`records_held`, `record_bytes_held`): the most over the frames, and bytes per record by kind at that frame. Each
further --sh-orders order gets a defaults run at the first length (radiance records' bytes by SH order). Writes
DIR/table.md (printed too) with the machine and the date.

Options and defaults:
  --scene PATH       (default scenes/sliding-sphere.json)
  --resolution WxH   (default 256x256)
  --frames LIST      sequence lengths (default 20,60,200)
  --spp N            (default 4)
  --bounces B        (default 2)
  --sh-orders LIST   (default 8: trc's default order only)
  --out DIR          renders and table.md (default out/sequence-memory); runs already there are kept
  --trc PATH         trc executable (default build/release/trc)

Exit status 0, 2 on bad input (one line), 1 if a render fails.
"""

import copy
import datetime
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from temporal_reuse import log, trc_run  # noqa: E402
from tool_util import InputError, Parser, machine, write_atomic, write_table  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def repeated_keys(keys, frames):
    """keys (sorted by frame, the first at frame f0, the last at f1) played forward, backward, forward ... up to frame
    frames - 1: a motion of the same speed that turns back at its ends."""
    f0, f1 = keys[0]["frame"], keys[-1]["frame"]
    period = f1 - f0
    if period <= 0:
        return keys
    out, cycle = [], 0
    while f0 + cycle * period <= frames - 1 + period:
        run = keys if cycle % 2 == 0 else list(reversed(keys))
        for k in run if cycle == 0 else run[1:]:
            at = k["frame"] - f0 if cycle % 2 == 0 else f1 - k["frame"]
            key = copy.deepcopy(k)
            key["frame"] = f0 + cycle * period + at
            out.append(key)
        cycle += 1
    return out


def stretched_scene(path, frames, out_dir):
    """The scene at path with `frames` frames and its motion repeated (repeated_keys), written to out_dir; mesh paths
    made absolute so that it loads from there."""
    with open(path) as f:
        scene = json.load(f)
    base = os.path.dirname(os.path.abspath(path))
    scene["frames"] = frames
    for o in scene.get("objects", []):
        if "mesh" in o and not os.path.isabs(o["mesh"]):
            o["mesh"] = os.path.join(base, o["mesh"])
        if len(o.get("keys", [])) > 1:
            o["keys"] = repeated_keys(sorted(o["keys"], key=lambda k: k["frame"]), frames)
    os.makedirs(out_dir, exist_ok=True)
    target = os.path.join(out_dir, f"{os.path.splitext(os.path.basename(path))[0]}-{frames}.json")
    write_atomic(target, json.dumps(scene, indent=1) + "\n")
    return target


def held(stats):
    """The frame that held the most records, and its records and bytes per kind (0s for --temporal off)."""
    best = None
    for f in stats["frames"]:
        h, b = f.get("records_held", {}), f.get("record_bytes_held", {})
        n = h.get("irradiance", 0) + h.get("radiance", 0)
        if best is None or n > best[0]:
            best = (n, h, b)
    return best


def per_record(h, b, kind):
    n = h.get(kind, 0)
    return f"{b.get(kind, 0) / n / 1024:.1f}" if n else "-"


def main():
    p = Parser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scene", default=os.path.join(ROOT, "scenes/sliding-sphere.json"))
    p.add_argument("--resolution", default="256x256")
    p.add_argument("--frames", default="20,60,200")
    p.add_argument("--spp", type=int, default=4)
    p.add_argument("--bounces", type=int, default=2)
    p.add_argument("--sh-orders", default="8")
    p.add_argument("--out", default="out/sequence-memory")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"))
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args()
    try:
        try:
            lengths = [int(x) for x in a.frames.split(",")]
            orders = [int(x) for x in a.sh_orders.split(",")]
        except ValueError:
            raise InputError(f"--frames {a.frames} / --sh-orders {a.sh_orders}: comma-separated integers")
        if not lengths or min(lengths) < 2:
            raise InputError(f"--frames {a.frames}: lengths of at least 2 frames")
        if not os.path.isfile(a.scene):
            raise InputError(f"{a.scene}: no such scene")
        if not os.access(a.trc, os.X_OK):
            raise InputError(f"{a.trc}: not an executable")
    except InputError as e:
        print(f"sequence_memory.py: {e}", file=sys.stderr)
        return 2
    name = os.path.splitext(os.path.basename(a.scene))[0]
    lines = [f"{name} (motion repeated back and forth), {a.resolution}, {a.spp} spp, {a.bounces} bounces, radiance mode; "
             f"{machine()}, {datetime.date.today()}", "",
             "| frames | run | peak MB | CPU s | most records held (irradiance + radiance) | KB per irradiance record | KB per radiance record |",
             "|---:|---|---:|---:|---:|---:|---:|"]
    # trc_run reads the resolution, frames, bounces and quiet from a namespace like temporal_reuse.py's.
    runs = [(n, "defaults", []) for n in lengths] + [(n, "`--temporal lifespan`", ["--temporal", "lifespan"]) for n in lengths] + \
        [(n, "`--temporal off`", ["--temporal", "off"]) for n in lengths] + \
        [(lengths[0], f"defaults, `--sh-order {o}`", ["--sh-order", str(o)]) for o in orders if o != 8]
    for n, label, extra in runs:
        scene = stretched_scene(a.scene, n, os.path.join(a.out, "scenes"))
        key = "-".join([str(n)] + [x.strip("-") for x in extra]) or str(n)
        log(a, f"{n} frames: {label}")
        run_args = copy.copy(a)
        run_args.frames = n
        stats, cpu = trc_run(run_args, a.trc, scene, os.path.join(a.out, key), ["--mode", "radiance", "--spp", str(a.spp)] + extra)
        most = held(stats)
        lines.append(f"| {n} | {label} | {stats['peak_rss_mb']:.0f} | {cpu:.1f} | {most[1].get('irradiance', 0)} + {most[1].get('radiance', 0)} | "
                     f"{per_record(most[1], most[2], 'irradiance')} | {per_record(most[1], most[2], 'radiance')} |")
    write_table(a.out, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""trc pt against Mitsuba 3 at equal spp, one frame of each scene, side by side in one run.

    tools/pt_speed.py [--scenes A.json,B.json] [--resolutions 128,256] [--spp N] [--frame F]
        [--runs N] [--trc PATH] [--variant V] [--out FILE.json]

For each scene and square resolution: trc `render --mode pt` of the frame (seconds: stats.json
total_seconds, the frame alone: the scene's BVH is built before it) and Mitsuba 3 (tools/mitsuba_scene.py,
the same frame converted; seconds: mi.render alone, which like trc's leaves out building the scene and
its BVH (mi.load_dict); the time with the conversion and mi.load_dict is also written; both after one
untimed warm-up render at the same size and spp, so the first JIT compile is left out). Each is run --runs times,
alternating, and the fastest run counts (the machine's other load only ever slows a run down). Both use
every core (trc's default threads; Dr.Jit's LLVM backend uses all cores). Prints the machine (lscpu's CPU
model, its widest vector ISA, the cores) and the date, then a table, and writes --out as JSON with them.

Options and defaults:
  --scenes LIST     comma-separated scene files (default: every shipped scene: scenes/cornell-box.json,
                    scenes/diffuse-room.json, scenes/flythrough.json, scenes/ghosting.json,
                    scenes/glossy-spheres.json, scenes/moving-light.json)
  --resolutions L   comma-separated square sizes in pixels (default: 128,256)
  --spp N           samples per pixel of both (default: 64)
  --frame F         the frame (default: 0)
  --runs N          runs of each, the fastest counts (default: 3)
  --trc PATH        trc executable (default: build/release/trc)
  --variant V       Mitsuba variant (default: llvm_ad_rgb)
  --out FILE.json   the table as JSON (default: out/pt-speed.json)

Exit status: 0; 2 on bad input (one line naming the option or file); 1 when a render fails.
"""

import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mitsuba_scene as ms  # noqa: E402
from tool_util import InputError, Parser, machine  # noqa: E402

PROG = "pt_speed.py"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = ["cornell-box", "diffuse-room", "flythrough", "ghosting", "glossy-spheres", "moving-light"]


def trc_seconds(args, scene, size, out):
    cmd = [args.trc, "render", scene, "--quiet", "--out", out, "--mode", "pt", "--spp", str(args.spp),
           "--frames", f"{args.frame}:{args.frame}", "--resolution", f"{size}x{size}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"command failed with exit status {r.returncode}: {' '.join(cmd)}: {r.stderr.strip()[-300:]}")
    return json.load(open(os.path.join(out, "stats.json")))["total_seconds"]


def mitsuba_seconds(args, scene, size):
    """(mi.render alone, conversion + mi.load_dict + mi.render) in seconds."""
    start = time.perf_counter()
    mi, loaded, _ = ms.load_frame(scene, args.frame, args.spp, None, (size, size), 0, args.variant)
    rendering = time.perf_counter()
    ms.render_loaded(mi, loaded, args.spp, 0)
    end = time.perf_counter()
    return end - rendering, end - start


def positive(text, opt):
    try:
        v = int(text)
    except ValueError:
        raise InputError(f"{opt}: expected a positive integer, got {text!r}")
    if v < 1:
        raise InputError(f"{opt}: expected a positive integer, got {text!r}")
    return v


def setup(args):
    args.scene_paths = [s for s in (args.scenes or ",".join(f"scenes/{n}.json" for n in SCENES)).split(",") if s]
    for i, s in enumerate(args.scene_paths):
        if not os.path.exists(s) and os.path.exists(os.path.join(ROOT, s)):
            args.scene_paths[i] = s = os.path.join(ROOT, s)
        if not os.path.isfile(s):
            raise InputError(f"--scenes: {s}: no such scene file")
        try:
            ms.check_supported(ms.load_scene(s), s)
        except ms.InputError as e:
            raise InputError(str(e))
    args.sizes = [positive(t, "--resolutions") for t in args.resolutions.split(",") if t]
    for opt in ("spp", "runs"):
        positive(str(getattr(args, opt)), f"--{opt}")
    if args.frame < 0:
        raise InputError(f"--frame: expected >= 0, got {args.frame}")
    if not (os.path.isfile(args.trc) and os.access(args.trc, os.X_OK)):
        raise InputError(f"--trc: {args.trc}: no such executable (cmake --preset release && cmake --build --preset release)")


def main(argv=None):
    p = Parser(prog=PROG, description="trc pt against Mitsuba 3 at equal spp (tools/README.md, section pt_speed.py).")
    p.add_argument("--scenes", help="comma-separated scene files (default: every shipped scene)")
    p.add_argument("--resolutions", default="128,256", help="square sizes (default: %(default)s)")
    p.add_argument("--spp", type=int, default=64, help="samples per pixel (default: %(default)s)")
    p.add_argument("--frame", type=int, default=0, help="frame (default: %(default)s)")
    p.add_argument("--runs", type=int, default=3, help="runs of each, the fastest counts (default: %(default)s)")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"), help="trc executable (default: build/release/trc)")
    p.add_argument("--variant", default=ms.DEFAULT_VARIANT, help="Mitsuba variant (default: %(default)s)")
    p.add_argument("--out", default=os.path.join(ROOT, "out", "pt-speed.json"), help="JSON output (default: out/pt-speed.json)")
    args = p.parse_args(argv)
    try:
        setup(args)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    rows = []
    where = machine()
    print(f"{PROG}: {where}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    print(f"{'scene':16s} {'size':>5s} {'trc s':>8s} {'Mitsuba s':>10s} {'trc/Mitsuba':>12s} {'Mitsuba s with load':>20s}")
    with tempfile.TemporaryDirectory() as tmp:
        for scene in args.scene_paths:
            name = os.path.splitext(os.path.basename(scene))[0]
            for size in args.sizes:
                try:
                    mitsuba_seconds(args, scene, size)  # warm-up: the JIT compile for this size and spp
                    t, m = [], []
                    for _ in range(args.runs):
                        t.append(trc_seconds(args, scene, size, os.path.join(tmp, name)))
                        m.append(mitsuba_seconds(args, scene, size))
                except Exception as e:  # a failed trc command, or Mitsuba/Dr.Jit errors
                    print(f"{PROG}: {name} at {size}x{size}: {e}", file=sys.stderr)
                    return 1
                row = {"scene": name, "size": size, "spp": args.spp, "frame": args.frame, "trc_seconds": min(t),
                       "mitsuba_seconds": min(r for r, _ in m), "mitsuba_seconds_with_load": min(w for _, w in m),
                       "trc_runs": t, "mitsuba_runs": [r for r, _ in m]}
                row["ratio"] = row["trc_seconds"] / row["mitsuba_seconds"]
                rows.append(row)
                print(f"{name:16s} {size:5d} {row['trc_seconds']:8.3f} {row['mitsuba_seconds']:10.3f} {row['ratio']:12.2f} {row['mitsuba_seconds_with_load']:20.3f}", flush=True)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out + ".tmp", "w") as f:
        json.dump({"machine": where, "date": time.strftime("%Y-%m-%d", time.gmtime()), "runs": args.runs, "variant": args.variant, "rows": rows}, f, indent=1)
    os.replace(args.out + ".tmp", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Temporal reuse against per-frame caching where objects and lights move (docs/algorithms.md §1.9).

    tools/temporal_reuse.py [--scenes LIST] [--resolution WxH] [--frames N] [--spp N] [--bounces B]
        [--reference mitsuba|pt] [--ref-spp N] [--baseline PATH] [--out DIR] [--trc PATH] [--quiet]

For each scene: a reference sequence (Mitsuba 3, tools/mitsuba_scene.py, llvm_ad_rgb, or trc pt) at --ref-spp, then
radiance mode with trc's defaults and with `--temporal off` (per-frame caching) at the same spp, and, with
--baseline, the defaults of another trc build. For each run: CPU seconds of the whole render (user + system of the
trc process: what it costs on any number of cores), mean relMSE over the frames against the reference, the worst
frame's relMSE over per-frame caching's at that frame, flicker (`trc diff`'s temporal error), peak memory
(stats.json `peak_rss_mb`), records created and, for the defaults, records updated (followed records, §1.9). Writes
DIR/table.md (printed too) with the machine (CPU model from lscpu) and the date.

Options and defaults:
  --scenes LIST      (default scenes/sliding-sphere.json,scenes/glossy-spheres.json,scenes/moving-light.json,
                     scenes/ghosting.json,scenes/flythrough.json)
  --resolution WxH   (default 128x128)
  --frames N         frames 0..N-1 (default 30)
  --spp N            the cached runs' samples per pixel (default 4)
  --bounces B        (default 2)
  --reference R      mitsuba (default) or pt
  --ref-spp N        (default 256)
  --baseline PATH    another trc executable whose defaults get a row too (default none)
  --out DIR          renders and table.md (default out/temporal-reuse); runs already there are kept
  --trc PATH         trc executable (default build/release/trc)

Exit status 0, 2 on bad input (one line), 1 if a render fails.
"""

import datetime
import json
import os
import resource
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_util import InputError, Parser, machine, write_atomic, write_table  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = "scenes/sliding-sphere.json,scenes/glossy-spheres.json,scenes/moving-light.json,scenes/ghosting.json,scenes/flythrough.json"


def log(a, text):
    if not a.quiet:
        print(text, file=sys.stderr, flush=True)


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def trc_run(a, trc, scene, out, extra):
    """Renders into out unless out/cpu.json says it is done; returns (stats.json, CPU seconds)."""
    done = os.path.join(out, "cpu.json")
    if not os.path.isfile(done):
        before = child_cpu()
        subprocess.run([trc, "render", scene, "--quiet", "--out", out, "--resolution", a.resolution, "--frames", f"0:{a.frames - 1}",
                        "--bounces", str(a.bounces)] + extra, check=True)
        write_atomic(done, json.dumps({"cpu_seconds": child_cpu() - before}) + "\n")
    with open(os.path.join(out, "stats.json")) as f, open(done) as g:
        return json.load(f), json.load(g)["cpu_seconds"]


def mitsuba_reference(a, scene, out):
    import mitsuba_scene as ms
    if os.path.isfile(os.path.join(out, "done.json")):
        return
    os.makedirs(out, exist_ok=True)
    width, height = (int(v) for v in a.resolution.split("x"))
    for f in range(a.frames):
        mi, loaded, _ = ms.load_frame(scene, f, a.ref_spp, a.bounces, (width, height), 77)
        image, _ = ms.render_loaded(mi, loaded, a.ref_spp, 77)
        ms.write_exr(os.path.join(out, f"frame_{f:04d}.exr"), image)
    write_atomic(os.path.join(out, "done.json"), json.dumps({"mitsuba_spp": a.ref_spp}) + "\n")


def diff(a, test, ref):
    r = subprocess.run([a.trc, "diff", test, ref, "--json"], check=True, capture_output=True, text=True)
    d = json.loads(r.stdout)
    return [f["relmse"] for f in d["frames"]], d["flicker"]


def ratio(x, y):
    """x / y as a table cell; where y is 0 (no flicker at all, a still sequence), the value itself."""
    return f"{x / y:.2f}x" if y > 0 else f"{x:.2g} (off: 0)"


def main():
    p = Parser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenes", default=SCENES)
    p.add_argument("--resolution", default="128x128")
    p.add_argument("--frames", type=int, default=30)
    p.add_argument("--spp", type=int, default=4)
    p.add_argument("--bounces", type=int, default=2)
    p.add_argument("--reference", choices=["mitsuba", "pt"], default="mitsuba")
    p.add_argument("--ref-spp", type=int, default=256)
    p.add_argument("--baseline")
    p.add_argument("--out", default="out/temporal-reuse")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"))
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args()
    try:
        if a.frames < 2:
            raise InputError(f"--frames {a.frames}: at least 2")
        for exe in [a.trc] + ([a.baseline] if a.baseline else []):
            if not os.access(exe, os.X_OK):
                raise InputError(f"{exe}: not an executable")
        scenes = [s if os.path.isabs(s) else os.path.join(ROOT, s) for s in a.scenes.split(",")]
        for s in scenes:
            if not os.path.isfile(s):
                raise InputError(f"{s}: no such scene")
    except InputError as e:
        print(f"temporal_reuse.py: {e}", file=sys.stderr)
        return 2
    lines = [f"{a.resolution}, {a.frames} frames, {a.spp} spp, {a.bounces} bounces, radiance mode, against {a.ref_spp}-spp "
             f"{'Mitsuba 3' if a.reference == 'mitsuba' else 'trc pt'} frames; {machine()}, {datetime.date.today()}", "",
             "| scene | run | CPU s | vs off | mean relMSE | vs off | worst frame vs off's | flicker vs off | peak MB | records created | updated |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for scene in scenes:
        name = os.path.splitext(os.path.basename(scene))[0]
        base = os.path.join(a.out, name, a.resolution)
        ref = os.path.join(base, f"ref-{a.reference}")
        log(a, f"{name}: reference")
        if a.reference == "mitsuba":
            mitsuba_reference(a, scene, ref)
        else:
            trc_run(a, a.trc, scene, ref, ["--mode", "pt", "--spp", str(a.ref_spp), "--seed", "77"])
        runs = [("`--temporal off`", a.trc, "off", ["--temporal", "off"]), ("defaults", a.trc, "defaults", [])]
        if a.baseline:
            runs.append(("baseline defaults", a.baseline, "baseline", []))
        rows = {}
        for label, exe, key, extra in runs:
            log(a, f"{name}: {label}")
            stats, cpu = trc_run(a, exe, scene, os.path.join(base, key), ["--mode", "radiance", "--spp", str(a.spp)] + extra)
            rel, flicker = diff(a, os.path.join(base, key), ref)
            rows[key] = (label, stats, cpu, rel, flicker)
        off = rows["off"]
        for key in ["off", "defaults", "baseline"]:
            if key not in rows:
                continue
            label, stats, cpu, rel, flicker = rows[key]
            mean, mean_off = sum(rel) / len(rel), sum(off[3]) / len(off[3])
            worst = max(x / y if y > 0 else float("inf") for x, y in zip(rel, off[3]))  # relMSE has the reference's noise: > 0
            created = sum(f.get("records_created", 0) for f in stats["frames"])
            updated = sum(f.get("records_updated", 0) for f in stats["frames"])
            lines.append(f"| {name} | {label} | {cpu:.1f} | {cpu / off[2]:.2f}x | {mean:.5f} | {mean / mean_off:.2f}x | {worst:.2f}x | "
                         f"{ratio(flicker, off[4])} | {stats['peak_rss_mb']:.0f} | {created} | {updated} |")
    write_table(a.out, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())

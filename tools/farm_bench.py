"""Measures tools/farm on this machine and projects it past it (docs/cluster.md).

  .venv/bin/python tools/farm_bench.py [--frames 8] [--spp 2] [--sizes 256,512] [--out out/farm-bench]

On scenes/glossy-spheres.json in radiance + interpolated mode, at each size (W = H):
  pass 1        `trc render --records-out` with 2 threads: its share of the whole sequence's time (one
                `trc render` of both passes with 2 threads);
  pass 2        one `trc render --records-in` process with 2 threads, against tools/farm with 1 and 2 single-
                threaded workers (LocalCluster; the farm's total minus its pass 1): the speed-up;
and fits the model
  pass 1 per frame      a1 * pixels          (2 threads, one machine)
  pass 2 per frame      a2 * pixels * spp    (one single-threaded worker)
  per task              c                    (trc start, BRDF tables, records file read, transfer of the frames)
  records file          b * pixels * frames  bytes, sent to every machine at a stated bandwidth
to project a 300-frame 1920x1080 sequence on 1, 10 and 100 machines of 2 single-threaded workers. Writes
OUT/bench.json and prints the tables of docs/cluster.md. The figures are one run on a shared machine: noisy.
"""

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TRC = os.path.join(ROOT, "build", "release", "trc")
SCENE = os.path.join(ROOT, "scenes", "glossy-spheres.json")
BANDWIDTH = 1e9 / 8  # bytes/s: 1 Gbit/s Ethernet


def timed(cmd):
    t0 = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.monotonic() - t0


def measure(size, frames, spp, out):
    job = [SCENE, "--resolution", f"{size}x{size}", "--spp", str(spp), "--frames", f"0:{frames - 1}", "--mode", "radiance", "--temporal", "interpolated", "--quiet"]
    d = os.path.join(out, str(size))
    os.makedirs(d, exist_ok=True)
    records = os.path.join(d, "records.trc")
    m = {"size": size, "frames": frames, "spp": spp, "pixels": size * size}
    m["whole_2_threads"] = timed([TRC, "render", *job, "--threads", "2", "--out", os.path.join(d, "whole")])
    m["pass1_2_threads"] = timed([TRC, "render", *job, "--threads", "2", "--records-out", records])
    m["records_bytes"] = os.path.getsize(records)
    m["pass2_2_threads"] = timed([TRC, "render", *job, "--threads", "2", "--records-in", records, "--out", os.path.join(d, "pass2")])
    for workers in (1, 2):
        o = os.path.join(d, f"farm-{workers}")
        subprocess.run([sys.executable, os.path.join(ROOT, "tools", "farm.py"), "render", *job, "--workers", str(workers), "--out", o], check=True,
                       stderr=subprocess.DEVNULL)
        s = json.load(open(os.path.join(o, "stats.json")))
        m[f"farm_{workers}"] = {"total": s["total_seconds"], "pass1": s["farm"]["seconds_pass1"], "pass2": s["total_seconds"] - s["farm"]["seconds_pass1"],
                                "tasks": s["farm"]["tasks"] - 1, "frame_seconds": sum(e["seconds"] for e in s["frames"])}
    return m


def fit(ms):
    """The model's constants. Pass 2 of the 1-worker farm is tasks * c + frames * a2 * pixels * spp: a least-squares
    line through the sizes gives a2 (slope) and c (intercept); a frame's "seconds" in stats.json cannot, since it
    carries its share of pass 1. a1 and b are averaged over the sizes."""
    n = len(ms)
    a1 = sum(m["pass1_2_threads"] / (m["frames"] * m["pixels"]) for m in ms) / n
    xs = [m["frames"] * m["pixels"] * m["spp"] for m in ms]
    ys = [m["farm_1"]["pass2"] for m in ms]
    tasks = sum(m["farm_1"]["tasks"] for m in ms) / n
    mx, my = sum(xs) / n, sum(ys) / n
    a2 = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / max(1e-30, sum((x - mx) ** 2 for x in xs))
    c = max(0.0, (my - a2 * mx) / tasks)
    b = sum(m["records_bytes"] / (m["frames"] * m["pixels"]) for m in ms) / n
    return {"a1_s_per_pixel_frame": a1, "a2_s_per_pixel_sample_frame": a2, "c_s_per_task": c, "b_bytes_per_pixel_frame": b}


def project(model, machines, frames=300, width=1920, height=1080, spp=2, workers_per_machine=2):
    px = width * height
    pass1 = model["a1_s_per_pixel_frame"] * px * frames
    size = model["b_bytes_per_pixel_frame"] * px * frames
    transfer = size * machines / BANDWIDTH  # the scheduler sends the file to every machine, one after another
    workers = machines * workers_per_machine
    per_frame = model["a2_s_per_pixel_sample_frame"] * px * spp
    tasks_per_worker = 2
    frames_per_task = math.ceil(frames / (workers * tasks_per_worker))
    pass2 = math.ceil(frames / (frames_per_task * workers)) * (frames_per_task * per_frame + model["c_s_per_task"])
    return {"machines": machines, "pass1": pass1, "records_mb": size / 1e6, "transfer": transfer, "pass2": pass2, "total": pass1 + transfer + pass2,
            "pass1_share": pass1 / (pass1 + transfer + pass2)}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--frames", type=int, default=8)
    p.add_argument("--spp", type=int, default=2)
    p.add_argument("--sizes", default="256,512")
    p.add_argument("--out", default=os.path.join(ROOT, "out", "farm-bench"))
    p.add_argument("--refit", metavar="BENCH.json", help="fit and print the measurements of an earlier run instead of measuring")
    args = p.parse_args()
    if args.refit:
        earlier = json.load(open(args.refit))
        ms, date = earlier["measured"], earlier["date"]
    else:
        ms = [measure(int(s), args.frames, args.spp, args.out) for s in args.sizes.split(",")]
        date = subprocess.run(["date", "-u"], capture_output=True, text=True).stdout.strip()
    model = fit(ms)
    projections = [project(model, n, spp=args.spp) for n in (1, 10, 100)]
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
    result = {"date": date, "cpu": cpu, "cores": os.cpu_count(),
              "measured": ms, "model": model, "bandwidth_bytes_per_s": BANDWIDTH, "projections": projections}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "bench.json"), "w") as f:
        json.dump(result, f, indent=2)
    print(f"{result['date']}, {cpu}, {os.cpu_count()} cores; glossy-spheres, radiance + interpolated, {args.frames} frames, {args.spp} spp\n")
    print("| size | whole (2 threads) | pass 1 (2 threads) | pass 1 share | pass 2, 1 process 2 threads | farm pass 2, 1 worker | 2 workers | speed-up 1 / 2 workers | records file |")
    print("|---|---|---|---|---|---|---|---|---|")
    for m in ms:
        f1, f2, p2 = m["farm_1"]["pass2"], m["farm_2"]["pass2"], m["pass2_2_threads"]
        print(f"| {m['size']}² | {m['whole_2_threads']:.2f} s | {m['pass1_2_threads']:.2f} s | {m['pass1_2_threads'] / m['whole_2_threads']:.0%} | {p2:.2f} s | "
              f"{f1:.2f} s | {f2:.2f} s | {p2 / f1:.2f}× / {p2 / f2:.2f}× | {m['records_bytes'] / 1e3:.0f} kB |")
    print(f"\nmodel: a1 = {model['a1_s_per_pixel_frame']:.3g} s/(pixel·frame), a2 = {model['a2_s_per_pixel_sample_frame']:.3g} s/(pixel·sample·frame), "
          f"c = {model['c_s_per_task']:.2f} s/task, b = {model['b_bytes_per_pixel_frame']:.3g} B/(pixel·frame); {BANDWIDTH * 8 / 1e9:.0f} Gbit/s\n")
    print(f"| machines (2 workers each) | pass 1 | records file | transfer | pass 2 | total | pass 1 share |")
    print("|---|---|---|---|---|---|---|")
    for r in projections:
        print(f"| {r['machines']} | {r['pass1'] / 60:.1f} min | {r['records_mb']:.0f} MB | {r['transfer']:.1f} s | {r['pass2'] / 60:.1f} min | {r['total'] / 60:.1f} min | {r['pass1_share']:.0%} |")


if __name__ == "__main__":
    main()

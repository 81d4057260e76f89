"""tools/farm against real processes on 127.0.0.1 (tests/CMakeLists.txt runs each case as a ctest test).

  --case same-pixels    a `dask scheduler` and two `dask worker`s; an 8-frame animated scene in radiance +
                        interpolated mode (pass 1, records broadcast, ranges shaded from them) and in pt
                        (independent frames), and once on the embedded LocalCluster: every frame's EXR and PNG
                        are byte-identical to a single-process `trc render`; stats.json lists each frame once
  --case kill-worker    a worker killed (SIGKILL) while it shades a range: the run completes, frames identical
  --case kill-client    the client killed after some frames are written, then --resume: frames identical, the
                        frames written before are not rendered again (same inode and mtime; the farm's stats
                        list only the missing frames as rendered by the second run)
  --case bad-input      an unreachable --scheduler, a scene that does not parse, a bad trc option: one line,
                        exit 2, nothing written

Exit status 0 when the case passes, 1 when it fails (the failed checks are printed).
"""

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FARM = [sys.executable, os.path.join(ROOT, "tools", "farm.py")]
SCENE = os.path.join(ROOT, "scenes", "glossy-spheres.json")
SMALL = ["--resolution", "32x32", "--spp", "1", "--frames", "0:7"]
FRAMES = range(8)
RADIANCE = ["--mode", "radiance", "--temporal", "interpolated", "--hemisphere", "6"]
PT = ["--mode", "pt"]

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print(f"FAILED: {what}", flush=True)
    return ok


def frame(f, ext="exr"):
    return f"frame_{f:04d}.{ext}"


def read(path):
    with open(path, "rb") as f:
        return f.read()


def trc_single(trc, out, options):
    """The reference: one trc render process of the whole sequence (2 threads)."""
    subprocess.run([trc, "render", SCENE, *options, "--threads", "2", "--quiet", "--out", out], check=True)


def farm(out, options, *extra, background=False):
    cmd = [*FARM, "render", SCENE, "--out", out, *extra, *options]
    if background:
        return subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180)


def same_frames(ref, out, what):
    """Every frame's EXR and PNG byte-identical to the reference's, and stats.json listing each frame once."""
    for f in FRAMES:
        for ext in ("exr", "png"):
            a, b = os.path.join(ref, frame(f, ext)), os.path.join(out, frame(f, ext))
            if not check(os.path.exists(b), f"{what}: {b} missing"):
                continue
            check(read(a) == read(b), f"{what}: {frame(f, ext)} differs from the single-process render's")
    stats = json.load(open(os.path.join(out, "stats.json")))
    check([e["frame"] for e in stats["frames"]] == list(FRAMES), f"{what}: stats.json frames {[e['frame'] for e in stats['frames']]}")
    check(not [n for n in os.listdir(out) if ".tmp-" in n], f"{what}: temporaries left in {out}")
    return stats


class Cluster:
    """`dask scheduler` and `dask worker --nthreads 1` processes on 127.0.0.1, no dashboard."""

    def __init__(self, tmp, workers=2):
        self.file = os.path.join(tmp, "scheduler.json")
        dask = [sys.executable, "-m", "dask"]
        quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.scheduler = subprocess.Popen([*dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", self.file], **quiet)
        deadline = time.monotonic() + 60
        while not os.path.exists(self.file):
            if time.monotonic() > deadline or self.scheduler.poll() is not None:
                raise RuntimeError("dask scheduler did not start")
            time.sleep(0.1)
        time.sleep(0.2)  # the file is written whole before the scheduler listens; give it a moment
        self.address = json.load(open(self.file))["address"]
        self.workers = [
            subprocess.Popen([*dask, "worker", "--scheduler-file", self.file, "--nthreads", "1", "--no-dashboard", "--no-nanny", "--host", "127.0.0.1",
                              "--local-directory", os.path.join(tmp, f"worker-{i}")], **quiet)
            for i in range(workers)]
        from distributed import Client

        self.client = Client(self.address, timeout=30)
        self.client.wait_for_workers(workers, timeout=60)
        self.pids = self.client.run(os.getpid)  # worker address -> its process id

    def close(self):
        self.client.close()
        for p in [*self.workers, self.scheduler]:
            if p.poll() is None:
                p.kill()
            p.wait()


def case_same_pixels(trc, tmp):
    cluster = Cluster(tmp)
    try:
        for name, options in (("radiance+interpolated", RADIANCE), ("pt", PT)):
            ref, out = os.path.join(tmp, f"ref-{name}"), os.path.join(tmp, f"farm-{name}")
            trc_single(trc, ref, SMALL + options)
            r = farm(out, SMALL + options, "--scheduler", cluster.address, "--frames-per-task", "3", "--trc", trc)
            check(r.returncode == 0, f"{name}: tools/farm exited {r.returncode}: {r.stderr.strip()}")
            stats = same_frames(ref, out, name)
            check(stats["farm"]["job"] == ("two-pass" if name != "pt" else "independent"), f"{name}: job {stats['farm']['job']}")
            check(stats["farm"]["workers"] == 2, f"{name}: {stats['farm']['workers']} workers")
            check(len({e["worker"] for e in stats["frames"]}) == 2, f"{name}: the frames were not shaded on both workers")
            check(not os.path.exists(os.path.join(out, "records-pass1.trc")), f"{name}: the records file is left behind")
    finally:
        cluster.close()
    ref, out = os.path.join(tmp, "ref-radiance+interpolated"), os.path.join(tmp, "farm-local")
    r = farm(out, SMALL + RADIANCE, "--workers", "2", "--quiet", "--trc", trc)
    check(r.returncode == 0, f"LocalCluster: tools/farm exited {r.returncode}: {r.stderr.strip()}")
    check(r.stderr == "", f"LocalCluster: --quiet printed {r.stderr!r}")
    same_frames(ref, out, "LocalCluster")


def start_to_interrupt(trc, tmp):
    """The reference render, a cluster, and tools/farm started on it in the background (one frame a task)."""
    options = SMALL + RADIANCE
    ref, out = os.path.join(tmp, "ref"), os.path.join(tmp, "farm")
    trc_single(trc, ref, options)
    cluster = Cluster(tmp)
    run = farm(out, options, "--scheduler", cluster.address, "--frames-per-task", "1", "--trc", trc, background=True)
    return options, ref, out, cluster, run


def case_kill_worker(trc, tmp):
    options, ref, out, cluster, run = start_to_interrupt(trc, tmp)
    try:
        killed = None
        deadline = time.monotonic() + 120
        while killed is None and run.poll() is None and time.monotonic() < deadline:
            busy = {w: keys for w, keys in cluster.client.processing().items() if any("trc-frames-" in str(k) for k in keys)}
            if busy and os.path.exists(os.path.join(out, frame(0))):  # a range in flight, some frames written: the middle
                address = sorted(busy)[0]
                for p in cluster.workers:
                    if p.pid == cluster.pids[address]:
                        p.send_signal(signal.SIGKILL)
                        killed = (address, sorted(busy[address]))
            time.sleep(0.01)
        _, err = run.communicate(timeout=180)
        if not check(killed is not None, "no worker was killed while shading (the run ended first): the case tests nothing"):
            return
        print(f"killed {killed[0]} while it ran {killed[1]}")
        check(run.returncode == 0, f"tools/farm exited {run.returncode} after a worker was killed: {err.strip()}")
        stats = same_frames(ref, out, "a worker killed")
        check(len(cluster.client.scheduler_info()["workers"]) == 1, "the killed worker is still registered")
        check(all(e["worker"] != killed[0] or e["frame"] not in [int(str(k).split("-")[2]) for k in killed[1]] for e in stats["frames"]),
              "a frame of the killed task came from the killed worker")
    finally:
        cluster.close()


def case_kill_client(trc, tmp):
    options, ref, out, cluster, run = start_to_interrupt(trc, tmp)
    try:
        stats_path, written = os.path.join(out, "stats.json"), []
        deadline = time.monotonic() + 120
        while run.poll() is None and time.monotonic() < deadline:
            try:
                written = [e["frame"] for e in json.load(open(stats_path))["frames"]]
            except (OSError, ValueError, KeyError):
                written = []
            if len(written) >= 2:
                run.send_signal(signal.SIGKILL)
                break
            time.sleep(0.005)
        run.wait()
        written = [e["frame"] for e in json.load(open(stats_path))["frames"]]
        if not check(run.returncode == -signal.SIGKILL and 2 <= len(written) < len(FRAMES),
                     f"the client was not killed in the middle (exit {run.returncode}, {len(written)} frames written): the case tests nothing"):
            return
        print(f"client killed with frames {written} written")
        before = {f: [(os.stat(os.path.join(out, frame(f, e))).st_ino, os.stat(os.path.join(out, frame(f, e))).st_mtime_ns) for e in ("exr", "png")]
                  for f in written}
        r = farm(out, options, "--scheduler", cluster.address, "--frames-per-task", "2", "--trc", trc, "--resume")
        check(r.returncode == 0, f"--resume: tools/farm exited {r.returncode}: {r.stderr.strip()}")
        stats = same_frames(ref, out, "resumed")
        for f in written:
            after = [(os.stat(os.path.join(out, frame(f, e))).st_ino, os.stat(os.path.join(out, frame(f, e))).st_mtime_ns) for e in ("exr", "png")]
            check(after == before[f], f"frame {f}, written before the kill, was written again")
        again = stats["farm"]["rendered_by_run"][-1]
        check(sorted(again) == [f for f in FRAMES if f not in written], f"--resume rendered {again}; missing were {[f for f in FRAMES if f not in written]}")
        check(not os.path.exists(os.path.join(out, "records-pass1.trc")), "the records file is left behind")
        # Another job's frames are not kept: --resume with other settings is refused, nothing changed.
        r = farm(out, [*options, "--seed", "3"], "--scheduler", cluster.address, "--trc", trc, "--resume")
        check(r.returncode == 2 and r.stderr.count("\n") == 1 and "--seed was 0, now 3" in r.stderr, f"--resume of another job: {r.returncode} {r.stderr!r}")
    finally:
        cluster.close()


def case_bad_input(trc, tmp):
    broken = os.path.join(tmp, "broken.json")
    with open(broken, "w") as f:
        f.write('{"frames": 8, "camera": ')
    cases = [
        ("an unreachable scheduler", [SCENE, *SMALL, *PT, "--scheduler", "tcp://127.0.0.1:9", "--connect-timeout", "2"], "--scheduler tcp://127.0.0.1:9: cannot connect"),
        ("a scene that does not parse", [broken, *SMALL, *PT, "--workers", "2"], "broken.json"),
        ("a bad trc option", [SCENE, *SMALL, *PT, "--bounces", "zero", "--workers", "2"], "--bounces"),
        ("a farm option given to trc", [SCENE, *SMALL, *PT, "--threads", "4"], "--threads: set by tools/farm itself"),
    ]
    for what, args, expect in cases:
        out = os.path.join(tmp, "out-" + what.replace(" ", "-"))
        t0 = time.monotonic()
        r = subprocess.run([*FARM, "render", *args, "--out", out, "--trc", trc], capture_output=True, text=True, timeout=60)
        check(r.returncode == 2, f"{what}: exit {r.returncode}, expected 2 ({r.stderr.strip()})")
        check(r.stderr.count("\n") == 1 and expect in r.stderr, f"{what}: expected one line naming {expect!r}, got {r.stderr!r}")
        check(not os.path.exists(out), f"{what}: {out} was created")
        print(f"{what}: {r.stderr.strip()} ({time.monotonic() - t0:.1f} s)")


CASES = {"same-pixels": case_same_pixels, "kill-worker": case_kill_worker, "kill-client": case_kill_client, "bad-input": case_bad_input}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--case", choices=sorted(CASES), required=True)
    parser.add_argument("--trc", required=True)
    parser.add_argument("--out", required=True, help="scratch folder (emptied first)")
    args = parser.parse_args()
    tmp = os.path.join(os.path.abspath(args.out), args.case)
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    t0 = time.monotonic()
    CASES[args.case](os.path.abspath(args.trc), tmp)
    print(f"{args.case}: {'FAILED ' + str(len(failures)) + ' check(s)' if failures else 'passed'} in {time.monotonic() - t0:.1f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

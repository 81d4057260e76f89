"""Renders a sequence on a Dask cluster: `tools/farm render SCENE.json --out DIR [--workers N | --scheduler ADDR] [trc render options]`.

The job is what `trc render --dry-run` says it is:
  two-pass     interpolated temporal caching: pass 1 (records over the whole sequence) in one task, whose records
               file (`trc render --records-out`) goes to every worker through the scheduler (scatter, broadcast),
               then tasks shade contiguous frame ranges from it (`--records-in --frames A:B`);
  independent  pt or per-frame caching: tasks render contiguous frame ranges directly;
  sequential   one-pass temporal modes (lifespan, extrapolated): each frame needs the one before, so one task.
No shared filesystem is assumed for the work: each task runs trc in a worker-local temporary folder and returns the
frames' files (EXR, PNG) and statistics as bytes; this client writes them atomically under OUT/ and merges
OUT/stats.json (trc's schema, plus "farm"). Workers need trc and the scene (with its meshes) at the same paths as
here. A task whose worker dies is retried on another (no frame lost, duplicated or half-written); --resume keeps
the frames of OUT/ whose stats.json says the same scene hash and settings and renders only the missing ones.
Pixels are the same, bit for bit, as those of one `trc render` of the whole sequence with the same settings.

Exit status: 0 success, 2 bad input (one line; nothing written under OUT/), 1 a task failed.
"""

import json
import logging
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

from tool_util import InputError, Parser

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_TRC = os.path.join(ROOT, "build", "release", "trc")
RECORDS_NAME = "records-pass1.trc"  # OUT/: pass 1's records file, kept until every frame is written (for --resume)
# trc render options the farm sets itself.
OWN_OPTIONS = {"--out", "--threads", "--records-in", "--records-out", "--dry-run", "--resume", "--quiet", "--debug-records"}


def frame_name(frame, ext):
    return f"frame_{frame:04d}.{ext}"


def trc_render(trc, scene, options, extra, cwd=None):
    """Runs `trc render SCENE OPTIONS EXTRA`; (exit status, stdout, stderr)."""
    p = subprocess.run([trc, "render", scene, *options, *extra], capture_output=True, text=True, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def first_line(text):
    lines = [l for l in text.strip().splitlines() if l.strip()]
    return lines[-1] if lines else "(no message)"


# ---- what a task runs on a worker (module-level: the workers unpickle them) -------------------------------------

def run_pass1(trc, scene, options, first, last, threads):
    """Pass 1 over frames first..last on `threads` threads (0: all cores): the records file's bytes and how long it took."""
    with tempfile.TemporaryDirectory(prefix="trc-farm-") as d:
        path = os.path.join(d, "records.trc")
        t0 = time.monotonic()
        rc, _, err = trc_render(trc, scene, options, ["--frames", f"{first}:{last}", "--threads", str(threads), "--quiet", "--records-out", path], cwd=d)
        if rc != 0:
            raise RuntimeError(f"pass 1: trc render exited {rc}: {first_line(err)}")
        with open(path, "rb") as f:
            return {"bytes": f.read(), "seconds": time.monotonic() - t0}


def run_range(trc, scene, options, records, first, last):
    """Shades frames first..last (from the records file's bytes, when there are any) in a worker-local folder;
    returns the frames' files and statistics."""
    from distributed import get_worker

    try:
        worker = get_worker().address
    except ValueError:
        worker = "local"
    with tempfile.TemporaryDirectory(prefix="trc-farm-") as d:
        out = os.path.join(d, "out")
        extra = ["--frames", f"{first}:{last}", "--threads", "1", "--quiet", "--out", out]
        if records is not None:
            path = os.path.join(d, "records.trc")
            with open(path, "wb") as f:
                f.write(records)
            extra += ["--records-in", path]
        t0 = time.monotonic()
        rc, _, err = trc_render(trc, scene, options, extra, cwd=d)
        if rc != 0:
            raise RuntimeError(f"frames {first}:{last}: trc render exited {rc}: {first_line(err)}")
        seconds = time.monotonic() - t0
        with open(os.path.join(out, "stats.json")) as f:
            stats = json.load(f)
        files = {}
        for frame in range(first, last + 1):
            for ext in ("exr", "png"):
                with open(os.path.join(out, frame_name(frame, ext)), "rb") as f:
                    files[frame_name(frame, ext)] = f.read()
        return {"first": first, "last": last, "stats": stats, "files": files, "worker": worker, "seconds": seconds}


# ---- the client -----------------------------------------------------------------------------------------------

def write_atomically(path, data):
    """Writes bytes to path through PATH.tmp-PID and a rename: a reader sees the old file or the new one, whole."""
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def dry_run(trc, scene, options):
    """The job as trc sees it (trc render --dry-run); InputError with trc's own line when trc refuses it."""
    if not os.path.isfile(scene):
        raise InputError(f"{scene}: no such scene file")
    rc, out, err = trc_render(trc, scene, options, ["--dry-run", "--out", os.devnull])
    if rc != 0:
        raise InputError(first_line(err))
    return json.loads(out)


def without_frames(options):
    """trc options without --frames (the farm sets each task's)."""
    out, skip = [], False
    for o in options:
        if skip:
            skip = False
        elif o == "--frames":
            skip = True
        elif not o.startswith("--frames="):
            out.append(o)
    return out


def comparable(settings):
    """The settings that must match to keep a frame: those that change the pixels, but the sequence's frames."""
    return {k: v for k, v in settings.items() if k != "frames"}


def kept_frames(out, job, resume):
    """--resume: the frames of OUT/ its stats.json vouches for (same scene hash and settings) and their entries."""
    path = os.path.join(out, "stats.json")
    if not resume or not os.path.exists(path):
        return None, {}
    try:
        with open(path) as f:
            old = json.load(f)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot resume: not a stats.json ({e})")
    diffs = []
    if old.get("scene_hash") != job["scene_hash"]:
        diffs.append(f"the scene changed (content hash {old.get('scene_hash')}, now {job['scene_hash']})")
    had = old.get("settings", {})
    for k, v in comparable(job["result_settings"]).items():
        if had.get(k) != v:
            diffs.append(f"--{k.replace('_', '-')} was {json.dumps(had.get(k))}, now {json.dumps(v)}")
    if diffs:
        raise InputError(f"{path}: cannot resume: {'; '.join(diffs)} (render without --resume to start again)")
    kept = {}
    for entry in old.get("frames", []):
        f = entry.get("frame")
        if isinstance(f, int) and job["first_frame"] <= f <= job["last_frame"] and all(
            os.path.exists(os.path.join(out, frame_name(f, e))) for e in ("exr", "png")
        ):
            kept[f] = entry
    return old, kept


def ranges(frames, per_task):
    """Contiguous runs of the sorted frames, cut into pieces of at most per_task frames."""
    out, run = [], []
    for f in sorted(frames):
        if run and (f != run[-1] + 1 or len(run) == per_task):
            out.append((run[0], run[-1]))
            run = []
        run.append(f)
    if run:
        out.append((run[0], run[-1]))
    return out


class Progress:
    """Frames done of total, ETA and per-worker throughput on stderr (one line, rewritten)."""

    def __init__(self, total, quiet):
        self.total, self.quiet, self.done, self.start = total, quiet, 0, time.monotonic()
        self.by_worker = {}  # address -> [frames, seconds]

    def say(self, text):
        if not self.quiet:
            print(f"tools/farm: {text}", file=sys.stderr, flush=True)

    def add(self, result):
        n = result["last"] - result["first"] + 1
        self.done += n
        w = self.by_worker.setdefault(result["worker"], [0, 0.0])
        w[0] += n
        w[1] += result["seconds"]
        if self.quiet:
            return
        elapsed = time.monotonic() - self.start
        eta = elapsed / self.done * (self.total - self.done)
        rates = ", ".join(f"{addr}: {fr / max(s, 1e-9):.2f} frames/s" for addr, (fr, s) in sorted(self.by_worker.items()))
        self.say(f"{self.done}/{self.total} frames, {elapsed:.1f} s, ETA {eta:.0f} s ({rates})")


def connect(args):
    """A client of the cluster: --scheduler's, else a LocalCluster of --workers single-threaded worker processes."""
    import dask
    from distributed import Client, LocalCluster

    dask.config.set({"distributed.scheduler.allowed-failures": args.retries})
    if args.scheduler:
        try:
            return Client(args.scheduler, timeout=args.connect_timeout), None
        except (OSError, TimeoutError, ValueError) as e:
            raise InputError(f"--scheduler {args.scheduler}: cannot connect ({type(e).__name__}: {first_line(str(e))})")
    try:
        import bokeh  # noqa: F401  the dashboard needs it

        dashboard = ":0"
    except ImportError:
        dashboard = None
    # --quiet: the workers' own log lines too (as a worker's heartbeat racing the scheduler's shutdown at the end, which
    # distributed logs as an ERROR); what fails in a task reaches this process as an exception and is reported.
    silence = logging.CRITICAL if args.quiet else logging.WARNING
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=dashboard, host="127.0.0.1",
                           silence_logs=silence)
    return Client(cluster), cluster


def render(args, options):
    trc = os.path.abspath(args.trc)
    scene = os.path.abspath(args.scene)
    if not os.access(trc, os.X_OK):
        raise InputError(f"--trc {args.trc}: not an executable")
    job = dry_run(trc, scene, options)
    out = os.path.abspath(args.out)
    old, kept = kept_frames(out, job, args.resume)
    records_path = os.path.join(out, RECORDS_NAME)
    if job["job"] == "two-pass" and args.resume and os.path.exists(records_path):
        # The records file of the interrupted run: trc checks it is this job's before it is used.
        rc, _, err = trc_render(trc, scene, options, ["--dry-run", "--out", os.devnull, "--records-in", records_path])
        if rc != 0:
            raise InputError(first_line(err))
    client, cluster = connect(args)  # bad input is all found by now: nothing is written before this line
    try:
        return run_job(args, client, trc, scene, options, job, out, old, kept, records_path)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_job(args, client, trc, scene, options, job, out, old, kept, records_path):
    from distributed import as_completed

    first, last = job["first_frame"], job["last_frame"]
    missing = [f for f in range(first, last + 1) if f not in kept]
    progress = Progress(len(missing), args.quiet)
    if client.dashboard_link and not args.quiet:
        progress.say(f"dashboard {client.dashboard_link}")
    os.makedirs(out, exist_ok=True)
    for name in os.listdir(out):
        if ".tmp-" in name:
            os.remove(os.path.join(out, name))
    workers = max(1, len(client.scheduler_info()["workers"]))
    t0 = time.monotonic()
    seq = without_frames(options)  # each task adds its --frames
    farm = {"workers": workers, "job": job["job"], "seconds_pass1": 0.0, "records_file_bytes": 0, "tasks": 0,
            "rendered_by_run": (old or {}).get("farm", {}).get("rendered_by_run", []) + [missing]}
    records = None
    if missing and job["job"] == "two-pass":
        if args.resume and os.path.exists(records_path):
            with open(records_path, "rb") as f:
                data = f.read()
            progress.say(f"pass 1: the records file of the interrupted run ({len(data)} bytes)")
        else:
            progress.say(f"pass 1 over frames {first}:{last} on one worker")
            p1 = client.submit(run_pass1, trc, scene, seq, first, last, args.pass1_threads, retries=args.retries, pure=False).result()
            data = p1["bytes"]
            farm["seconds_pass1"] = p1["seconds"]
            write_atomically(records_path, data)
        farm["records_file_bytes"] = len(data)
        records = client.scatter(data, broadcast=True)
    if job["job"] == "sequential":
        per_task = len(missing) or 1
    else:
        per_task = args.frames_per_task or max(1, math.ceil(len(missing) / (2 * workers)))
    todo = ranges(missing, per_task)
    farm["tasks"] = len(todo) + (1 if records is not None and farm["seconds_pass1"] else 0)
    futures = [client.submit(run_range, trc, scene, seq, records, a, b, retries=args.retries, pure=False, key=f"trc-frames-{a}-{b}-{os.getpid()}")
               for a, b in todo]
    entries = dict(kept)
    base = old if old and kept else None
    for future in as_completed(futures):
        result = future.result()
        for name, data in result["files"].items():
            write_atomically(os.path.join(out, name), data)
        for entry in result["stats"]["frames"]:
            entry["worker"] = result["worker"]
            entries[entry["frame"]] = entry
        base = base or result["stats"]
        progress.add(result)
        write_stats(out, base, entries, first, last, farm, time.monotonic() - t0)
    if base is None:  # nothing to render and no stats
        return 0
    write_stats(out, base, entries, first, last, farm, time.monotonic() - t0)
    if os.path.exists(records_path) and len(entries) == last - first + 1:
        os.remove(records_path)  # every frame is written: no resume needs the records
    progress.say(f"rendered {len(missing)} frame(s) of {scene} in {time.monotonic() - t0:.1f} s on {workers} worker(s) -> {out}")
    return 0


def write_stats(out, base, entries, first, last, farm, seconds):
    """OUT/stats.json: trc's schema for the whole sequence, frames in order, plus "farm"."""
    stats = {k: v for k, v in base.items() if k not in ("frames", "resumed_at_frames")}
    stats["settings"] = dict(stats["settings"], frames=[first, last], threads=1, out=out, quiet=False)
    stats["frames"] = [entries[f] for f in sorted(entries)]
    stats["total_seconds"] = seconds
    stats["farm"] = farm
    write_atomically(os.path.join(out, "stats.json"), (json.dumps(stats, indent=2) + "\n").encode())


def main(argv):
    parser = Parser(prog="tools/farm", description=__doc__.split("\n\n")[0], allow_abbrev=False)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("render", help="render SCENE.json's frames on a Dask cluster", allow_abbrev=False)
    p.error = parser.error
    p.add_argument("scene", metavar="SCENE.json")
    p.add_argument("--out", required=True, help="output folder (frames, stats.json)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="embedded LocalCluster: N single-threaded worker processes (default: the cores)")
    where.add_argument("--scheduler", help="join the cluster of this scheduler, tcp://HOST:PORT")
    p.add_argument("--resume", action="store_true", help="keep the frames of OUT/ that stats.json vouches for; render only the missing ones")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--frames-per-task", type=int, default=0, help="frames of one task (default: about two tasks per worker)")
    p.add_argument("--pass1-threads", type=int, default=0,
                   help="threads of pass 1, which runs alone on one worker while the others wait (default 0: all the worker machine's cores)")
    p.add_argument("--retries", type=int, default=3, help="times a task is retried when it fails or its worker dies (default 3)")
    p.add_argument("--connect-timeout", type=float, default=5.0, help="seconds to reach --scheduler (default 5)")
    p.add_argument("--trc", default=DEFAULT_TRC, help="the trc executable, at this path on every worker (default build/release/trc)")
    args, options = parser.parse_known_args(argv)
    try:
        for o in options:
            if o.split("=")[0] in OWN_OPTIONS:
                raise InputError(f"{o.split('=')[0]}: set by tools/farm itself (farm options: tools/farm render --help)")
        if args.workers < 1 or args.frames_per_task < 0 or args.retries < 0 or args.pass1_threads < 0:
            raise InputError("--workers must be >= 1, --frames-per-task, --retries and --pass1-threads >= 0")
        if args.scheduler and not args.scheduler.startswith(("tcp://", "tls://", "inproc://", "ucx://")):
            raise InputError(f"--scheduler {args.scheduler}: expected tcp://HOST:PORT")
        return render(args, options)
    except InputError as e:
        print(f"tools/farm: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("tools/farm: interrupted; tools/farm render ... --resume continues", file=sys.stderr)
        return 130
    except RuntimeError as e:
        print(f"tools/farm: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

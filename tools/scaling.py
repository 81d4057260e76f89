#!/usr/bin/env python3
"""How trc's time, peak memory and record count grow with resolution, scene size and SH order.

    tools/scaling [--quick] [--out DIR] [--trc PATH] [--spp N] [--sweeps LIST] [--repeat N] [--quiet]

(`tools/scaling` sets up the venv and the release build when they are missing, then runs this file
with the venv's Python; `.venv/bin/python tools/scaling.py ...` is the same without that.)

Every run is `trc render --mode radiance` with trc's default settings apart from --spp and the
resolution; one-frame runs use the default `--temporal` (auto: records that never expire), sequences
`--temporal interpolated`. Sweeps (full run; --quick in brackets):

  resolution  scenes/glossy-spheres.json at 64², 128², 256², 512², 1024² [64²–256²], one frame (0)
              and a sequence of 30 [10] frames (0:29 [0:9]): time, peak RSS, records created.
  triangles   the glossy-spheres room plus the Spot cow (scenes/meshes/spot.obj, 5,856 triangles)
              tessellated to 1k, 10k, 100k, 1M and 3M [1k–100k] triangles, at 128², one frame and
              10 frames (0:9): render time, load + BVH build time, peak RSS. Tessellation is flat
              midpoint subdivision (each triangle into 4 at its edge midpoints, shared between
              neighbours), repeated, then the largest triangles once more until the count is reached
              (so the surface and the image stay the same, only the triangles multiply); the 1k mesh,
              below the cow's own count, is made by vertex clustering. Meshes go to DIR/meshes/
              (with copies of the room's), scenes to DIR/scenes/ (relative mesh paths). The cow has
              one static placement key; the rolling sphere is animated, so trc builds one BVH per
              object and instances it (its animated-scene path) in every run of this sweep.
  sh_order    glossy-spheres at 128², one frame, `--sh-order n --sh-order-policy fixed` for
              n = 2, 4, 8, 12, 16, 20, 30 [2–20]: render time, shading-plan time (BRDF SH tables),
              peak RSS.
  records     from the resolution sweep: records created against the pixel count (should grow more
              slowly than pixels).

Measured per run: `seconds` = trc's total_seconds (the frames, image writing included),
`wall_seconds` = the trc process's wall time, `load_build_seconds` = wall − total_seconds −
seconds_shading_plan (process start, scene and OBJ loading, BVH build, exit), `peak_rss_mb` from
stats.json, `records` = records_created summed over the frames. trc is started through a forking
/bin/sh: its peak_rss_mb is getrusage's ru_maxrss, which on Linux also counts the memory of the
process it was exec'ed from, so started straight from this Python process (meshes, NumPy) it would
read tens to hundreds of MB too high. Each quantity y is fitted against x as log y = a + b log x
(least squares, numpy.polyfit); b is the exponent. The last-step slope (the exponent between the two
largest x) is given too, since fixed costs flatten the small end.

Outputs (each written under a temporary name, then renamed):
  DIR/scaling.csv      one row per run
  DIR/summary.md       settings, the fitted exponents with their x ranges, the raw table
  DIR/resolution.png, DIR/records.png, DIR/triangles.png, DIR/sh_order.png   log-log plots with fits
  DIR/runs/SWEEP/NAME/ each run's stats.json and last frame's PNG (the other frames are deleted)

Options and defaults:
  --quick          a reduced run (the bracketed values above; about 1 minute on 2 cores; the full
                   run is estimated at 7–8 minutes on 2 idle cores)
  --out DIR        output folder (default out/scaling, relative to the repository root)
  --trc PATH       trc executable (default build/release/trc, relative to the repository root)
  --spp N          samples per pixel of every run (default 2)
  --sweeps LIST    comma-separated subset of resolution,triangles,sh_order (default all three;
                   records come with resolution)
  --repeat N       runs of each configuration; each time is the smallest of the N, peak RSS the
                   largest (default 1; use 2 or 3 on a machine shared with other work)
  --quiet          no progress on stderr (run i/N, what, elapsed, ETA)

Exit status 0; 2 on bad input (one line `scaling: error: ...` naming the option or file, nothing
written); 1 when a trc run fails (the command and trc's last lines are shown).
"""

import csv
import hashlib
import io
import json
import os
import subprocess
import sys
import time

import numpy as np

from tool_util import InputError, Parser

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "scenes", "glossy-spheres.json")
COW = os.path.join(ROOT, "scenes", "meshes", "spot.obj")
SWEEPS = ("resolution", "triangles", "sh_order")
COW_KEY = {"frame": 0, "translate": [-0.42, 0.3316, -0.5], "rotate": [0, 1, 0, -70], "scale": 0.45}
CSV_FIELDS = ["sweep", "x", "frames", "resolution", "triangles", "sh_order", "seconds", "wall_seconds",
              "load_build_seconds", "shading_plan_seconds", "peak_rss_mb", "records", "records_alive_last"]

FULL = {"resolutions": [64, 128, 256, 512, 1024], "res_frames": 30,
        "triangles": [1000, 10000, 100000, 1000000, 3000000], "tri_frames": 10, "tri_resolution": 128,
        "sh_orders": [2, 4, 8, 12, 16, 20, 30], "sh_resolution": 128}
QUICK = {"resolutions": [64, 128, 256], "res_frames": 10,
         "triangles": [1000, 10000, 100000], "tri_frames": 10, "tri_resolution": 128,
         "sh_orders": [2, 4, 8, 12, 16, 20], "sh_resolution": 128}


class RunFailed(Exception):
    """A trc run failed: the message holds the command and trc's last lines."""


# ---------------------------------------------------------------- atomic files

def write_atomic(path, data):
    """Writes text or bytes to path under a temporary name, then renames it."""
    tmp = path + ".tmp"
    with open(tmp, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)
    os.replace(tmp, path)


def save_figure(fig, path):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    write_atomic(path, buf.getvalue())


# ---------------------------------------------------------------- meshes

def read_obj(path):
    """Positions (V×3) and fan-triangulated faces (F×3, 0-based) of an OBJ; other records ignored."""
    vs, fs = [], []
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                vs.append([float(c) for c in t[1:4]])
            elif t[0] == "f":
                idx = [int(c.split("/")[0]) for c in t[1:]]
                idx = [i - 1 if i > 0 else len(vs) + i for i in idx]
                fs.extend([idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1))
    return np.array(vs, dtype=np.float64), np.array(fs, dtype=np.int64)


def triangle_areas(V, F):
    return 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)


def split4(V, F, sel):
    """Splits the triangles F[sel] into 4 at their edge midpoints (shared between split neighbours);
    the surface does not change (flat subdivision), the orientation is kept."""
    T = F[sel]
    edges = np.sort(np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]]), axis=1)
    uniq, inv = np.unique(edges, axis=0, return_inverse=True)
    mid = inv.reshape(3, -1).T + len(V)
    a, b, c = T[:, 0], T[:, 1], T[:, 2]
    ab, bc, ca = mid[:, 0], mid[:, 1], mid[:, 2]
    new = np.concatenate([np.stack(s, 1) for s in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    keep = np.ones(len(F), bool)
    keep[sel] = False
    return np.concatenate([V, 0.5 * (V[uniq[:, 0]] + V[uniq[:, 1]])]), np.concatenate([F[keep], new])


def cluster(V, F, cells):
    """Vertex clustering on a grid of `cells` cells along the longest side: the mean vertex per cell,
    the triangles whose corners fall in three different cells (duplicates and slivers dropped)."""
    lo = V.min(0)
    h = (V.max(0) - lo).max() / cells
    _, inv = np.unique(np.floor((V - lo) / h).astype(np.int64), axis=0, return_inverse=True)
    inv = inv.ravel()
    n = int(inv.max()) + 1
    NV = np.stack([np.bincount(inv, V[:, k], n) for k in range(3)], 1) / np.bincount(inv, minlength=n)[:, None]
    NF = inv[F]
    NF = NF[(NF[:, 0] != NF[:, 1]) & (NF[:, 1] != NF[:, 2]) & (NF[:, 0] != NF[:, 2])]
    _, first = np.unique(np.sort(NF, 1), axis=0, return_index=True)
    NF = NF[np.sort(first)]
    NF = NF[triangle_areas(NV, NF) > 1e-12 * h * h]
    used, NF = np.unique(NF, return_inverse=True)
    return NV[used], NF.reshape(-1, 3)


def tessellate(V, F, target):
    """A mesh of about `target` triangles with the same surface: flat 4-splits (all, then the largest
    triangles) above the input's count, vertex clustering below it."""
    if target < len(F):
        best = None
        for cells in np.arange(2.0, 400.0, 0.25):
            r = cluster(V, F, cells)
            if best is None or abs(len(r[1]) - target) < abs(len(best[1]) - target):
                best = r
            if len(r[1]) >= target:
                break
        return best
    while 4 * len(F) <= target:
        V, F = split4(V, F, np.arange(len(F)))
    k = -(-(target - len(F)) // 3)  # ceil: at least `target`
    if k > 0:
        V, F = split4(V, F, np.argsort(triangle_areas(V, F), kind="stable")[len(F) - k:])
    return V, F


def mesh_header(source_hash, target):
    return "# trc tools/scaling.py: scenes/meshes/spot.obj (sha1 %s) tessellated to about %d triangles, v1" % (source_hash, target)


def make_mesh(path, V, F, target, source_hash):
    """Writes the tessellated cow to path (reused when an earlier run wrote the same one); returns its triangle count."""
    header = mesh_header(source_hash, target)
    if os.path.isfile(path):
        with open(path) as f:
            first, second = f.readline().rstrip("\n"), f.readline()
        if first == header and second.startswith("# triangles "):
            return int(second.split()[2])
    V2, F2 = tessellate(V, F, target)
    buf = io.StringIO()
    buf.write("%s\n# triangles %d vertices %d\n" % (header, len(F2), len(V2)))
    np.savetxt(buf, V2, fmt="v %.7g %.7g %.7g")
    np.savetxt(buf, F2 + 1, fmt="f %d %d %d")
    write_atomic(path, buf.getvalue())
    return len(F2)


def cow_scene(base, mesh_name):
    """The glossy-spheres scene (meshes under ../meshes/) with the cow added, as a dict."""
    scene = json.loads(json.dumps(base))
    for o in scene["objects"]:
        if "mesh" in o:
            o["mesh"] = "../meshes/" + os.path.basename(o["mesh"])
    at = next(i for i, o in enumerate(scene["objects"]) if o["name"] == "light")
    scene["objects"].insert(at, {"name": "cow", "mesh": "../meshes/" + mesh_name, "material": "floor", "keys": [COW_KEY]})
    return scene


# ---------------------------------------------------------------- runs

class Progress:
    """Run i/N, what, elapsed and ETA on stderr. The ETA scales the remaining runs' estimated costs by
    the measured time per estimated second so far."""

    def __init__(self, runs, quiet, repeat=1):
        self.quiet, self.start = quiet, time.monotonic()
        self.total = len(runs)
        self.left = sum(r["est"] for r in runs) * repeat
        self.done_est, self.done_time = 0.0, 0.0

    def elapsed(self):
        return time.monotonic() - self.start

    def say(self, text):
        if not self.quiet:
            print("scaling: " + text, file=sys.stderr, flush=True)

    def begin(self, i, run, rep, repeat):
        eta = ""
        if self.done_est > 0:
            eta = ", ETA %s" % clock(self.left * self.done_time / self.done_est)
        again = " (repeat %d/%d)" % (rep + 1, repeat) if repeat > 1 else ""
        self.say("run %d/%d: %s%s (elapsed %s%s)" % (i + 1, self.total, run["what"], again, clock(self.elapsed()), eta))

    def end(self, run, seconds, row):
        self.left -= run["est"]
        self.done_est += run["est"]
        self.done_time += seconds
        self.say("  %.2f s wall, %.2f s render, %.0f MB peak, %d records" % (
            row["wall_seconds"], row["seconds"], row["peak_rss_mb"], row["records"]))


def clock(s):
    s = int(round(s))
    return "%dm%02ds" % (s // 60, s % 60) if s >= 60 else "%ds" % s


def run_trc(trc, scene, out, extra):
    """Runs trc render; returns (wall seconds, stats.json). Leaves stats.json and the last frame's PNG."""
    os.makedirs(out, exist_ok=True)
    for name in os.listdir(out):
        if name.startswith("frame_") or name == "stats.json":
            os.remove(os.path.join(out, name))
    cmd = [trc, "render", scene, "--mode", "radiance", "--quiet", "--out", out] + extra
    t0 = time.monotonic()
    try:
        # Through a shell that forks: trc's peak_rss_mb is getrusage's ru_maxrss, which on Linux also
        # counts the memory of the process it was exec'ed from (this Python process with its meshes
        # and libraries, up to hundreds of MB) when started directly.
        r = subprocess.run(["/bin/sh", "-c", '"$@"; exit $?', "sh"] + cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    except OSError as e:
        raise RunFailed("cannot run %s (%s)" % (" ".join(cmd), e))
    wall = time.monotonic() - t0
    stats_path = os.path.join(out, "stats.json")
    if r.returncode != 0 or not os.path.isfile(stats_path):
        tail = "\n".join((r.stderr or r.stdout).strip().splitlines()[-5:])
        raise RunFailed("trc failed (exit status %d): %s%s" % (r.returncode, " ".join(cmd), "\n" + tail if tail else ""))
    with open(stats_path) as f:
        stats = json.load(f)
    frames = sorted(n for n in os.listdir(out) if n.startswith("frame_"))
    last_png = [n for n in frames if n.endswith(".png")][-1:]
    for n in frames:
        if n not in last_png:
            os.remove(os.path.join(out, n))
    return wall, stats


def row_from(run, wall, stats):
    frames = stats["frames"]
    total = stats["total_seconds"]
    plan = stats.get("seconds_shading_plan", 0.0)
    return {"sweep": run["sweep"], "x": run["x"], "frames": len(frames), "resolution": run["resolution"],
            "triangles": run.get("triangles", ""), "sh_order": run.get("sh_order", ""),
            "seconds": total, "wall_seconds": wall, "load_build_seconds": max(0.0, wall - total - plan),
            "shading_plan_seconds": plan, "peak_rss_mb": stats["peak_rss_mb"],
            "records": sum(f.get("records_created", 0) for f in frames),
            "records_alive_last": frames[-1].get("records_alive", 0) if frames else 0}


def combine(reps):
    """One row from the repeats of a run: the smallest of each time (interference only adds), the largest peak RSS."""
    row = dict(reps[0])
    for k in ("seconds", "wall_seconds", "load_build_seconds", "shading_plan_seconds"):
        row[k] = min(r[k] for r in reps)
    row["peak_rss_mb"] = max(r["peak_rss_mb"] for r in reps)
    return row


def plan_runs(cfg, sweeps, spp, triangle_counts):
    """The runs, each with its trc arguments and an estimated cost (seconds on 2 cores) for the ETA."""
    runs = []
    common = ["--spp", str(spp)]

    def cost(px, frames):  # seconds on 2 idle cores (measured), for the ETA only
        return 0.4 + (9 + 3 * spp) * (px / 1048576.0) ** 0.85 + (frames - 1) * (2 + 3 * spp) * (px / 1048576.0) ** 0.95

    if "resolution" in sweeps:
        for frames in (1, cfg["res_frames"]):
            for r in cfg["resolutions"]:
                px = r * r
                est = cost(px, frames)
                seq = ["--temporal", "interpolated"] if frames > 1 else []
                runs.append({"sweep": "resolution", "x": px, "resolution": "%dx%d" % (r, r),
                             "scene": SCENE, "name": "%s_%dx%d" % ("seq" if frames > 1 else "frame", r, r),
                             "args": common + ["--resolution", "%dx%d" % (r, r), "--frames", "0:%d" % (frames - 1) if frames > 1 else "0"] + seq,
                             "what": "resolution %dx%d, %d frame%s" % (r, r, frames, "s" if frames > 1 else ""), "est": est})
    if "triangles" in sweeps:
        res = cfg["tri_resolution"]
        for frames in (1, cfg["tri_frames"]):
            for target in cfg["triangles"]:
                n = triangle_counts[target]
                est = 0.2 + 3.5e-6 * n + cost(res * res, frames)
                seq = ["--temporal", "interpolated"] if frames > 1 else []
                runs.append({"sweep": "triangles", "x": n, "triangles": n, "resolution": "%dx%d" % (res, res),
                             "scene": triangle_counts["scenes"][target],
                             "name": "%s_%d" % ("seq" if frames > 1 else "frame", target),
                             "args": common + ["--resolution", "%dx%d" % (res, res), "--frames", "0:%d" % (frames - 1) if frames > 1 else "0"] + seq,
                             "what": "%d triangles, %d frame%s" % (n, frames, "s" if frames > 1 else ""), "est": est})
    if "sh_order" in sweeps:
        res = cfg["sh_resolution"]
        for n in cfg["sh_orders"]:
            runs.append({"sweep": "sh_order", "x": n, "sh_order": n, "resolution": "%dx%d" % (res, res),
                         "scene": SCENE, "name": "order_%d" % n,
                         "args": common + ["--resolution", "%dx%d" % (res, res), "--frames", "0", "--sh-order", str(n), "--sh-order-policy", "fixed"],
                         "what": "SH order %d (fixed), 1 frame" % n, "est": 1.5 + 1.2e-5 * n ** 4 + 0.004 * n * n})
    return runs


# ---------------------------------------------------------------- fits and outputs

def fit(xs, ys):
    """(b, a, last-step slope, points) of log y = a + b log x over the points with x, y > 0; NaNs when < 2 points."""
    pts = sorted((float(x), float(y)) for x, y in zip(xs, ys) if float(x) > 0 and float(y) > 0)
    if len(pts) < 2 or pts[0][0] == pts[-1][0]:
        return float("nan"), float("nan"), float("nan"), pts
    lx, ly = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    b, a = np.polyfit(lx, ly, 1)
    last = (ly[-1] - ly[-2]) / (lx[-1] - lx[-2]) if lx[-1] != lx[-2] else float("nan")
    return float(b), float(a), float(last), pts


# (sweep, frames selector, quantity column, label) for the fits; "one" = 1 frame, "seq" = the sequence
FITS = [
    ("resolution", "one", "seconds", "render time"),
    ("resolution", "one", "peak_rss_mb", "peak RSS"),
    ("resolution", "seq", "seconds", "render time"),
    ("resolution", "seq", "peak_rss_mb", "peak RSS"),
    ("records", "one", "records", "records created"),
    ("records", "seq", "records", "records created"),
    ("triangles", "one", "seconds", "render time"),
    ("triangles", "one", "load_build_seconds", "load + BVH build time"),
    ("triangles", "one", "wall_seconds", "process wall time"),
    ("triangles", "one", "peak_rss_mb", "peak RSS"),
    ("triangles", "seq", "seconds", "render time"),
    ("triangles", "seq", "peak_rss_mb", "peak RSS"),
    ("sh_order", "one", "seconds", "render time"),
    ("sh_order", "one", "shading_plan_seconds", "shading plan (BRDF tables) time"),
    ("sh_order", "one", "peak_rss_mb", "peak RSS"),
]
X_NAME = {"resolution": "pixels", "records": "pixels", "triangles": "cow triangles", "sh_order": "SH order"}
X_AXIS = {"resolution": "pixels (width × height)", "records": "pixels (width × height)", "triangles": "cow triangles", "sh_order": "SH order n (n² coefficients)"}


def series(rows, sweep, which):
    src = "resolution" if sweep == "records" else sweep
    rs = [r for r in rows if r["sweep"] == src]
    return [r for r in rs if (r["frames"] == 1) == (which == "one")]


def compute_fits(rows):
    out = []
    for sweep, which, col, label in FITS:
        rs = series(rows, sweep, which)
        if not rs:
            continue
        b, a, last, pts = fit([r["x"] for r in rs], [r[col] for r in rs])
        out.append({"sweep": sweep, "which": which, "frames": rs[0]["frames"], "col": col, "label": label,
                    "b": b, "a": a, "last": last, "pts": pts, "xmin": min(r["x"] for r in rs), "xmax": max(r["x"] for r in rs)})
    return out


def fmt_x(sweep, x, compact=False):
    if sweep in ("resolution", "records"):
        r = int(round(x ** 0.5))
        return "%d²" % r if r * r == x else "%d px" % x
    if sweep == "triangles":
        if compact and x >= 1e6:
            return "%.3gM" % (x / 1e6)
        if compact and x >= 1e4:
            return "%.3gk" % (x / 1e3)
        return "{:,}".format(int(x))
    return str(int(x))


def write_csv(path, rows):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_FIELDS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("%.4f" % v if isinstance(v, float) else v) for k, v in r.items() if k in CSV_FIELDS})
    write_atomic(path, buf.getvalue())


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def summary_text(a, cfg, rows, fits, wall, notes):
    L = ["# trc scaling%s" % (" (--quick)" if a.quick else ""), "",
         "%s, %d cores, %s; trc %s; `trc render --mode radiance --spp %d`, other settings trc's defaults; "
         "one frame: default `--temporal` (auto), sequences: `--temporal interpolated`%s. Tool wall time %s." % (
             time.strftime("%Y-%m-%d"), os.cpu_count() or 0, cpu_name(), a.trc, a.spp,
             "; each time the smallest of %d runs" % a.repeat if a.repeat > 1 else "", clock(wall)), ""]
    L += ["## Fitted exponents", "",
          "log y = a + b log x, least squares over the x range; the last-step slope is the exponent between the two largest x.", "",
          "| sweep | frames | y | x | x range | points | exponent b | last-step slope |",
          "|---|---:|---|---|---|---:|---:|---:|"]
    for f in fits:
        L.append("| %s | %d | %s | %s | %s – %s | %d | %.3f | %.3f |" % (
            f["sweep"], f["frames"], f["label"], X_NAME[f["sweep"]], fmt_x(f["sweep"], f["xmin"]), fmt_x(f["sweep"], f["xmax"]),
            len(f["pts"]), f["b"], f["last"]))
    rec = [f for f in fits if f["sweep"] == "records"]
    if rec:
        L += [""] + ["Records grow as pixels^%.2f over %d frame%s: %s than pixels." % (
            f["b"], f["frames"], "s" if f["frames"] > 1 else "", "more slowly" if f["b"] < 1 else "**not** more slowly") for f in rec]
    L += [""] + notes
    L += ["", "## Runs", "",
          "seconds: trc's total_seconds (the frames, image writing included); wall: the trc process; load + build: wall − "
          "total_seconds − shading plan (process start, scene and OBJ loading, BVH build, exit); records: created over the frames.", "",
          "| sweep | x | resolution | frames | triangles | SH order | seconds | wall s | load + build s | shading plan s | peak RSS MB | records | alive at end |",
          "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        L.append("| %s | %s | %s | %d | %s | %s | %.2f | %.2f | %.2f | %.2f | %.0f | %d | %d |" % (
            r["sweep"], fmt_x(r["sweep"], r["x"]), r["resolution"], r["frames"],
            "{:,}".format(r["triangles"]) if r["triangles"] != "" else "-", r["sh_order"] if r["sh_order"] != "" else "-",
            r["seconds"], r["wall_seconds"], r["load_build_seconds"], r["shading_plan_seconds"], r["peak_rss_mb"],
            r["records"], r["records_alive_last"]))
    return "\n".join(L) + "\n"


def plot_sweep(path, title, panels, fits, rows):
    """panels: list of (ylabel, [(sweep, which, col, series label)]); one log-log panel each."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.2), squeeze=False)
    from matplotlib.ticker import NullLocator
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (ylabel, items) in zip(axes[0], panels):
        xlabel, ticks = None, set()
        for k, (sweep, which, col, name) in enumerate(items):
            f = next((f for f in fits if f["sweep"] == sweep and f["which"] == which and f["col"] == col), None)
            if f is None or not f["pts"]:
                continue
            xlabel = X_AXIS[sweep]
            c = colours[k % len(colours)]
            xs, ys = [p[0] for p in f["pts"]], [p[1] for p in f["pts"]]
            ticks.update(xs)
            ax.plot(xs, ys, "o", color=c)
            if np.isfinite(f["b"]):
                gx = np.geomspace(xs[0], xs[-1], 50)
                ax.plot(gx, np.exp(f["a"]) * gx ** f["b"], "-", color=c,
                        label="%s (%d frame%s): b = %.2f" % (name, f["frames"], "s" if f["frames"] > 1 else "", f["b"]))
            if sweep == "records" and k == len(items) - 1 and len(xs) > 1:
                ax.plot(xs, [ys[0] * x / xs[0] for x in xs], ":", color="grey", label="∝ pixels (b = 1)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        if ticks:  # the measured x values as ticks, labelled as in the tables
            ax.xaxis.set_minor_locator(NullLocator())
            ax.set_xticks(sorted(ticks))
            ax.set_xticklabels([fmt_x(items[0][0], t, compact=True) for t in sorted(ticks)], fontsize=8)
        ax.set_xlabel(xlabel or "")
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def write_plots(out, fits, rows):
    have = {f["sweep"] for f in fits}
    written = []
    if "resolution" in have:
        plot_sweep(os.path.join(out, "resolution.png"), "glossy-spheres, radiance mode: against the pixel count", [
            ("seconds", [("resolution", "one", "seconds", "render"), ("resolution", "seq", "seconds", "render")]),
            ("peak RSS (MB)", [("resolution", "one", "peak_rss_mb", "peak RSS"), ("resolution", "seq", "peak_rss_mb", "peak RSS")])], fits, rows)
        plot_sweep(os.path.join(out, "records.png"), "records created against the pixel count", [
            ("records created", [("records", "one", "records", "records"), ("records", "seq", "records", "records")])], fits, rows)
        written += ["resolution.png", "records.png"]
    if "triangles" in have:
        plot_sweep(os.path.join(out, "triangles.png"), "glossy-spheres + tessellated cow: against the triangle count", [
            ("seconds", [("triangles", "one", "seconds", "render"), ("triangles", "seq", "seconds", "render"),
                         ("triangles", "one", "load_build_seconds", "load + build")]),
            ("peak RSS (MB)", [("triangles", "one", "peak_rss_mb", "peak RSS"), ("triangles", "seq", "peak_rss_mb", "peak RSS")])], fits, rows)
        written.append("triangles.png")
    if "sh_order" in have:
        plot_sweep(os.path.join(out, "sh_order.png"), "glossy-spheres, --sh-order-policy fixed: against the SH order", [
            ("seconds", [("sh_order", "one", "seconds", "render"), ("sh_order", "one", "shading_plan_seconds", "shading plan")]),
            ("peak RSS (MB)", [("sh_order", "one", "peak_rss_mb", "peak RSS")])], fits, rows)
        written.append("sh_order.png")
    return written


# ---------------------------------------------------------------- main

def parse_args(argv):
    p = Parser(prog="scaling", description="time, peak memory and records of trc against resolution, triangles and SH order")
    p.add_argument("--quick", action="store_true", help="reduced sweeps (about 1 minute)")
    p.add_argument("--out", default=os.path.join(ROOT, "out", "scaling"), help="output folder (default out/scaling)")
    p.add_argument("--trc", default=os.path.join(ROOT, "build", "release", "trc"), help="trc executable (default build/release/trc)")
    p.add_argument("--spp", default="2", help="samples per pixel of every run (default 2)")
    p.add_argument("--sweeps", default=",".join(SWEEPS), help="subset of resolution,triangles,sh_order (default all)")
    p.add_argument("--repeat", default="1", help="runs of each configuration; times are the smallest (default 1)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return p.parse_args(argv)


def positive_int(option, text):
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise InputError("%s: must be a positive integer (got '%s')" % (option, text))
    return value


def check_inputs(a):
    """Raises InputError for bad options or missing files, before anything is written."""
    a.spp = positive_int("--spp", a.spp)
    a.repeat = positive_int("--repeat", a.repeat)
    sweeps = [s.strip() for s in a.sweeps.split(",") if s.strip()]
    if not sweeps:
        raise InputError("--sweeps: empty (known: %s)" % ",".join(SWEEPS))
    for s in sweeps:
        if s not in SWEEPS:
            raise InputError("--sweeps: unknown sweep '%s' (known: %s)" % (s, ",".join(SWEEPS)))
    a.sweep_list = [s for s in SWEEPS if s in sweeps]
    if not (os.path.isfile(a.trc) and os.access(a.trc, os.X_OK)):
        raise InputError("--trc: %s: no such executable" % a.trc)
    a.trc = os.path.abspath(a.trc)
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        raise InputError("--out: %s: exists and is not a folder" % a.out)
    parent = os.path.abspath(a.out)
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent) or not os.access(parent, os.W_OK | os.X_OK):
        raise InputError("--out: %s: cannot create or write there (%s)" % (a.out, parent))
    needed = [SCENE]
    if "triangles" in a.sweep_list and os.path.isfile(SCENE):
        try:
            with open(SCENE) as f:
                base = json.load(f)
            needed += [COW] + [os.path.join(os.path.dirname(SCENE), o["mesh"]) for o in base["objects"] if "mesh" in o]
        except (ValueError, KeyError, TypeError) as e:
            raise InputError("%s: cannot read the scene (%s)" % (os.path.relpath(SCENE, ROOT), e))
    for path in needed:
        if not os.path.isfile(path):
            raise InputError("%s: no such file (the tool needs it)" % os.path.relpath(path, ROOT))


def prepare_triangles(a, cfg, progress):
    """Writes the tessellated cows, the room meshes and the scenes; returns {target: triangles, "scenes": {target: path}}."""
    mesh_dir, scene_dir = os.path.join(a.out, "meshes"), os.path.join(a.out, "scenes")
    os.makedirs(mesh_dir, exist_ok=True)
    os.makedirs(scene_dir, exist_ok=True)
    with open(SCENE) as f:
        base = json.load(f)
    for o in base["objects"]:
        if "mesh" in o:
            src = os.path.join(os.path.dirname(SCENE), o["mesh"])
            dst = os.path.join(mesh_dir, os.path.basename(o["mesh"]))
            with open(src, "rb") as f:
                write_atomic(dst, f.read())
    with open(COW, "rb") as f:
        source_hash = hashlib.sha1(f.read()).hexdigest()
    V, F = read_obj(COW)
    counts = {"scenes": {}}
    for target in cfg["triangles"]:
        t0 = time.monotonic()
        name = "spot_%d.obj" % target
        counts[target] = make_mesh(os.path.join(mesh_dir, name), V, F, target, source_hash)
        scene_path = os.path.join(scene_dir, "glossy-spheres-cow-%d.json" % target)
        write_atomic(scene_path, json.dumps(cow_scene(base, name), indent=1) + "\n")
        counts["scenes"][target] = scene_path
        progress.say("mesh %s: %d triangles (%.1f s)" % (name, counts[target], time.monotonic() - t0))
    return counts


def main(argv):
    a = parse_args(argv)
    try:
        check_inputs(a)
    except InputError as e:
        print("scaling: error: %s" % e, file=sys.stderr)
        return 2
    cfg = QUICK if a.quick else FULL
    t_start = time.monotonic()
    try:
        os.makedirs(a.out, exist_ok=True)
    except OSError as e:
        print("scaling: error: --out: %s: cannot create the folder (%s)" % (a.out, e.strerror), file=sys.stderr)
        return 2
    quiet_progress = Progress([], a.quiet)
    counts = prepare_triangles(a, cfg, quiet_progress) if "triangles" in a.sweep_list else {}
    runs = plan_runs(cfg, a.sweep_list, a.spp, counts)
    progress = Progress(runs, a.quiet, a.repeat)
    progress.start = t_start
    rows = []
    try:
        for i, run in enumerate(runs):
            reps = []
            for rep in range(a.repeat):
                progress.begin(i, run, rep, a.repeat)
                out = os.path.join(a.out, "runs", run["sweep"], run["name"])
                wall, stats = run_trc(a.trc, run["scene"], out, run["args"])
                reps.append(row_from(run, wall, stats))
                progress.end(run, wall, reps[-1])
            rows.append(combine(reps))
    except RunFailed as e:
        print("scaling: %s" % e, file=sys.stderr)
        return 1
    fits = compute_fits(rows)
    notes = []
    if "resolution" in a.sweep_list:
        notes.append("- resolution: scenes/glossy-spheres.json, frame 0 and frames 0:%d; x = width × height." % (cfg["res_frames"] - 1))
    if "triangles" in a.sweep_list:
        notes.append("- triangles: glossy-spheres + the Spot cow (floor's Phong material, one static key) tessellated to %s triangles "
                     "(x = the cow's triangles; the room adds 10 and two analytic spheres), %d², frame 0 and frames 0:%d. "
                     "The rolling sphere is animated, so every object is its own BVH, instanced. Meshes and scenes in %s/meshes and %s/scenes." % (
                         ", ".join("{:,}".format(counts[t]) for t in cfg["triangles"]), cfg["tri_resolution"], cfg["tri_frames"] - 1, a.out, a.out))
    if "sh_order" in a.sweep_list:
        notes.append("- sh_order: glossy-spheres, %d², frame 0, `--sh-order n --sh-order-policy fixed` (every glossy material on records of order n)." % cfg["sh_resolution"])
    write_csv(os.path.join(a.out, "scaling.csv"), rows)
    plots = write_plots(a.out, fits, rows)
    text = summary_text(a, cfg, rows, fits, time.monotonic() - t_start, notes)
    write_atomic(os.path.join(a.out, "summary.md"), text)
    print(text.split("\n## Runs")[0].rstrip())
    print("\nscaling: wrote %s" % ", ".join(os.path.join(a.out, n) for n in ["scaling.csv", "summary.md"] + plots))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

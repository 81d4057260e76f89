"""The plots of tools/study.py (matplotlib, Agg backend), one set per scene, and the Pareto front they share.

Every PNG is written under a temporary name and renamed. The functions take the scene's
result rows (dicts with the results.csv columns, numbers as numbers, None where not
applicable) and, for the records and lifespan plots, the runs' stats.json.
"""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TEMPORALS = ("off", "lifespan", "extrapolated", "interpolated", "auto")

# One colour per mode family: (mode, temporal); pt and Mitsuba (+ OIDN) have no temporal mode.
COLOURS = {
    ("pt", ""): "black",
    ("mitsuba", ""): "tab:brown",
    ("mitsuba-oidn", ""): "goldenrod",
    ("trc-oidn", "interpolated"): "magenta",
    ("diffuse", "off"): "tab:blue",
    ("diffuse", "lifespan"): "tab:cyan",
    ("diffuse", "extrapolated"): "tab:olive",
    ("diffuse", "interpolated"): "tab:green",
    ("radiance", "off"): "tab:red",
    ("radiance", "lifespan"): "tab:orange",
    ("radiance", "extrapolated"): "tab:pink",
    ("radiance", "interpolated"): "tab:purple",
    ("radiance", "auto"): "tab:gray",
    ("diffuse", "auto"): "darkseagreen",
}
MARKERS = {"pt": "o", "mitsuba": "D", "diffuse": "s", "radiance": "^", "mitsuba-oidn": "P", "trc-oidn": "*"}


def family(row):
    """(mode, temporal) of a row: the family its Pareto front is drawn for."""
    return row["mode"], row["temporal"] or ""


def family_label(fam):
    mode, temporal = fam
    if mode == "pt":
        return "trc pt"
    if mode == "mitsuba":
        return "Mitsuba 3 pt"
    if mode == "mitsuba-oidn":
        return "Mitsuba 3 + OIDN"
    if mode == "trc-oidn":
        return f"trc + OIDN ({temporal})"
    return f"{mode} {temporal}"


def pareto_front(points):
    """The Pareto front of (time, value) points, lower is better in both: sorted by time, each
    point's value strictly below every faster point's. Returns the points themselves (tuples)."""
    front = []
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        if p[0] > 0 and p[1] > 0 and (not front or p[1] < front[-1][1]):
            front.append(p)
    return front


def _save(fig, path):
    """savefig to a temporary name, then rename (atomic)."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    tmp = os.path.join(folder, "." + os.path.basename(path) + ".tmp")
    try:
        fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)


def _families(rows):
    order = list(COLOURS)
    fams = sorted({family(r) for r in rows}, key=lambda f: order.index(f) if f in order else len(order))
    return fams


def metric_vs_time(rows, key, ylabel, title, path):
    """Log-log scatter of `key` against seconds, one colour per family, its Pareto front as a step line.
    Sweep runs (group other than pt/grid/mitsuba) are drawn hollow; they count for their family's front."""
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    for fam in _families(rows):
        pts = [r for r in rows if family(r) == fam and r.get(key) and r[key] > 0 and r["seconds"] > 0]
        if not pts:
            continue
        colour, marker = COLOURS.get(fam, "tab:olive"), MARKERS.get(fam[0], "o")
        grid = [r for r in pts if not r["group"].startswith("sweep")]
        sweep = [r for r in pts if r["group"].startswith("sweep")]
        ax.scatter([r["seconds"] for r in grid], [r[key] for r in grid], color=colour, marker=marker, s=28, zorder=3)
        if sweep:
            ax.scatter([r["seconds"] for r in sweep], [r[key] for r in sweep], facecolors="none", edgecolors=colour,
                       marker=marker, s=28, zorder=3, linewidths=0.9)
        front = pareto_front([(r["seconds"], r[key]) for r in pts])
        ls = {"diffuse": "--", "mitsuba": ":", "mitsuba-oidn": "-."}.get(fam[0], "-")
        ax.step([p[0] for p in front], [p[1] for p in front], where="post", color=colour, linestyle=ls, linewidth=1.3,
                label=f"{family_label(fam)} ({len(pts)})", zorder=2)
        for r in grid:
            if fam[0] in ("pt", "mitsuba", "mitsuba-oidn", "trc-oidn") or fam == ("radiance", "interpolated"):
                ax.annotate(str(r["spp"]), (r["seconds"], r[key]), textcoords="offset points", xytext=(3, 3), fontsize=6,
                            color=colour)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("seconds for the sequence (wall time)")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7, loc="best", title="family (runs); hollow: sweeps; labels: spp", title_fontsize=7)
    _save(fig, path)


def records_per_frame(series, title, path):
    """series: {(mode, temporal): stats.json}; records created (solid) and alive (dashed) per frame."""
    modes = sorted({m for m, _ in series})
    fig, axes = plt.subplots(1, len(modes), figsize=(6.2 * len(modes), 4.4), squeeze=False)
    for ax, mode in zip(axes[0], modes):
        for t in TEMPORALS:
            st = series.get((mode, t))
            if not st:
                continue
            frames = [f["frame"] for f in st["frames"]]
            colour = COLOURS.get((mode, t), "tab:olive")
            ax.plot(frames, [f.get("records_created", 0) for f in st["frames"]], color=colour, label=f"{t}: created")
            if any("records_alive" in f for f in st["frames"]) and t != "off":
                ax.plot(frames, [f.get("records_alive", 0) for f in st["frames"]], color=colour, linestyle="--",
                        label=f"{t}: alive")
        ax.set_yscale("symlog", linthresh=10)
        ax.set_xlabel("frame")
        ax.set_ylabel("records")
        ax.set_title(f"{mode} mode", fontsize=9)
        ax.grid(True, alpha=0.25)
        ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    _save(fig, path)


def lifespan_histogram(stats, title, path):
    """Bars of stats.json frames[].lifespan_histogram summed over the frames (record-frames)."""
    hist, never = None, 0
    for f in stats["frames"]:
        h = f.get("lifespan_histogram")
        if h is None:
            continue
        hist = list(h) if hist is None else [a + b for a, b in zip(hist, h)]
        never += f.get("records_never_expiring", 0)
    fig, ax = plt.subplots(figsize=(7, 4))
    if hist:
        ax.bar(range(1, len(hist) + 1), hist, color="tab:purple")
        ax.set_xlim(0.3, len(hist) + 0.7)
        ax.set_xticks(range(1, len(hist) + 1, 1 if len(hist) <= 20 else 2))
        if max(hist) > 0:
            ax.set_yscale("log")
    if never:
        ax.text(0.98, 0.95, f"never expiring: {never} record-frames", transform=ax.transAxes, ha="right", va="top",
                fontsize=8)
    ax.set_xlabel("lifespan n (frames)")
    ax.set_ylabel("alive records, summed over the frames")
    ax.set_title(title, fontsize=10)
    ax.grid(True, axis="y", alpha=0.25)
    _save(fig, path)


def sweeps(panels, title, path):
    """panels: [(setting label, default value, log x?, {series label: [(value, relmse, seconds), ...]})];
    relMSE (log, solid) and seconds (right axis, dotted) against each setting."""
    n = len(panels)
    if n == 0:
        return
    cols = min(3, n)
    rows_n = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows_n, cols, figsize=(4.6 * cols, 3.6 * rows_n), squeeze=False)
    colours = ["tab:purple", "tab:green", "tab:red"]
    for i, (label, default, logx, series) in enumerate(panels):
        ax = axes[i // cols][i % cols]
        ax2 = ax.twinx()
        for j, (name, pts) in enumerate(series.items()):
            pts = sorted(pts)
            c = colours[j % len(colours)]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", color=c, label=f"{name}: relMSE")
            ax2.plot([p[0] for p in pts], [p[2] for p in pts], marker=".", linestyle=":", color=c, alpha=0.7,
                     label=f"{name}: seconds")
        if default is not None:
            ax.axvline(default, color="grey", linestyle="--", linewidth=0.8)
        if logx:
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label + " (dashed: trc default)")
        ax.set_ylabel("relMSE (solid)")
        ax2.set_ylabel("seconds (dotted)")
        ax.grid(True, which="both", alpha=0.25)
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=6, loc="best")
    for k in range(n, rows_n * cols):
        axes[k // cols][k % cols].axis("off")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path)

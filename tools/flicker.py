#!/usr/bin/env python3
"""Temporal error (flicker) of a rendered sequence against a reference sequence.

    tools/flicker.py TEST_DIR REF_DIR [--plot OUT.png] [--json]

Both folders hold frame_NNNN.exr files as trc render writes them, with the same
frame numbers. For test frames I_t and reference frames R_t (t = 0 .. T-1, N
pixels each), the same metric as `trc diff TEST_DIR REF_DIR`:

    e_t     = sqrt( 1/(3N) sum_{p,c} ((I_t - I_{t-1}) - (R_t - R_{t-1}))^2 ),  t = 1 .. T-1
    flicker = 1/(T-1) sum_t e_t                  (0 for T < 2)
    max jump of a sequence X = max_t sqrt( 1/(3N) sum_{p,c} (X_t - X_{t-1})^2 )

It sees only frame-to-frame changes: a constant bias costs nothing, flicker and
lag do. Prints the per-frame e_t, flicker and both max jumps (JSON with --json:
frames, flicker, flicker_per_frame, max_jump_test, max_jump_reference, the keys
of trc diff --json); --plot writes a plot of e_t over the frames (matplotlib).

Exit status 0, or 2 on bad input (one line, nothing written).
"""

import json
import os
import re
import sys

import numpy as np
import OpenEXR

from tool_util import InputError, Parser

PROG = "flicker.py"
FRAME = re.compile(r"frame_([0-9]{4,9})\.exr")


def frame_path(folder, frame):
    return os.path.join(folder, "frame_%04d.exr" % frame)


def frame_numbers(folder):
    """The sorted frames of a folder's frame_NNNN.exr files (exactly the names trc render writes)."""
    if not os.path.isdir(folder):
        raise InputError(f"{folder}: not a directory")
    frames = sorted(int(m.group(1)) for m in map(FRAME.fullmatch, os.listdir(folder))
                    if m and os.path.basename(frame_path(folder, int(m.group(1)))) == m.group(0))
    if not frames:
        raise InputError(f"{folder} holds no frame_NNNN.exr files")
    return frames


def paired_frames(test_dir, ref_dir):
    """The frame numbers both folders hold; InputError naming the first file one of them lacks."""
    test, ref = frame_numbers(test_dir), frame_numbers(ref_dir)
    for frames, others, have, lack in ((test, ref, test_dir, ref_dir), (ref, test, ref_dir, test_dir)):
        missing = sorted(set(frames) - set(others))
        if missing:
            raise InputError(f"{frame_path(lack, missing[0])} is missing ({frame_path(have, missing[0])} has no counterpart)")
    return test


def read_exr(path):
    """(h, w, 3) float64 RGB of an EXR."""
    try:
        with OpenEXR.File(path) as f:
            ch = f.channels()
            if "RGB" in ch:
                return np.asarray(ch["RGB"].pixels, np.float64)[:, :, :3]
            return np.stack([np.asarray(ch[c].pixels, np.float64) for c in "RGB"], axis=-1)
    except Exception as e:  # OpenEXR raises plain exceptions for unreadable files
        raise InputError(f"{path}: cannot read EXR ({e})")


def rms(x):
    """sqrt of the mean over pixels and RGB channels of x^2."""
    return float(np.sqrt(np.mean(x * x))) if x.size else 0.0


def require_same_size(a, path_a, b, path_b):
    if a.shape != b.shape:
        raise InputError(f"{path_a} is {a.shape[1]}x{a.shape[0]} but {path_b} is {b.shape[1]}x{b.shape[0]}")


def sequence_metrics(test_dir, ref_dir, frames):
    """Per-step e_t and the max jumps, reading one pair of frames at a time."""
    per_frame, jump_test, jump_ref = [], 0.0, 0.0
    prev = None
    for t, frame in enumerate(frames):
        tp, rp = frame_path(test_dir, frame), frame_path(ref_dir, frame)
        test, ref = read_exr(tp), read_exr(rp)
        require_same_size(test, tp, ref, rp)
        if prev is not None:
            test_prev, ref_prev = prev
            require_same_size(test, tp, test_prev, frame_path(test_dir, frames[t - 1]))
            per_frame.append(rms((test - test_prev) - (ref - ref_prev)))
            jump_test = max(jump_test, rms(test - test_prev))
            jump_ref = max(jump_ref, rms(ref - ref_prev))
        prev = (test, ref)
    return {"frames": frames, "flicker": float(np.mean(per_frame)) if per_frame else 0.0, "flicker_per_frame": per_frame,
            "max_jump_test": jump_test, "max_jump_reference": jump_ref}


def write_plot(path, m, test_dir, ref_dir):
    """e_t against the frame number, written atomically."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(m["frames"][1:], m["flicker_per_frame"], marker=".", label="e_t")
    ax.axhline(m["flicker"], color="grey", linestyle="--", label="mean %.3g" % m["flicker"])
    ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.set_xlabel("frame")
    ax.set_ylabel("RMS of (I_t - I_t-1) - (R_t - R_t-1)")
    ax.set_title(f"flicker of {test_dir} against {ref_dir}", fontsize=9)
    ax.set_ylim(bottom=0)
    ax.legend()
    fig.tight_layout()
    tmp = path + ".tmp.png"
    try:
        fig.savefig(tmp, dpi=120)
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)


def print_text(m, test_dir, ref_dir):
    print("%6s %13s" % ("frame", "flicker"))
    for frame, e in zip(m["frames"][1:], m["flicker_per_frame"]):
        print("%6d %13.6g" % (frame, e))
    print("\nflicker (temporal error)  %.6g" % m["flicker"])
    print("max frame jump, test      %.6g (%s)" % (m["max_jump_test"], test_dir))
    print("max frame jump, reference %.6g (%s)" % (m["max_jump_reference"], ref_dir))


def main(argv=None):
    p = Parser(prog=PROG, description="Temporal error (flicker) of TEST_DIR's frames against REF_DIR's.")
    p.add_argument("test_dir", help="folder of frame_NNNN.exr files to judge")
    p.add_argument("ref_dir", help="folder of the reference frame_NNNN.exr files")
    p.add_argument("--plot", metavar="OUT.png", help="write a plot of the per-frame flicker (default: none)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    a = p.parse_args(argv)
    try:
        if a.plot is not None and not a.plot.lower().endswith(".png"):
            raise InputError(f"--plot: must end in .png (got {a.plot!r})")
        m = sequence_metrics(a.test_dir, a.ref_dir, paired_frames(a.test_dir, a.ref_dir))
        if a.plot is not None and not m["flicker_per_frame"]:
            raise InputError("--plot: needs at least 2 frames")
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    if a.plot is not None:
        write_plot(a.plot, m, a.test_dir, a.ref_dir)
    if a.json:
        print(json.dumps(m))
    else:
        print_text(m, a.test_dir, a.ref_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())

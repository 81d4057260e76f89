#!/usr/bin/env python3
"""Turns a rendered sequence's PNG previews into an H.264 MP4 with ffmpeg.

    tools/video.py FRAMES_DIR [--out OUT.mp4] [--fps 30]

FRAMES_DIR holds frame_NNNN.png files as trc render writes them; they are taken in
frame order (a range that does not start at 0, or has gaps, plays back to back).
The video is H.264 (libx264, -crf 18) in yuv420p so that every player shows it;
yuv420p needs even dimensions, so an odd width or height is scaled up by one pixel.

Options and defaults:
  --out OUT.mp4  output file (default FRAMES_DIR/video.mp4); its folder must exist
  --fps F        frames per second (default 30)

Needs `ffmpeg` on PATH (on Debian 12: apt-get install ffmpeg). The video is written
under a temporary name and renamed. Exit status 0, 2 on bad input or a missing
ffmpeg (one line, nothing written), 1 when ffmpeg fails.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

from tool_util import InputError, Parser

PROG = "video.py"
FRAME = re.compile(r"frame_([0-9]{4,9})\.png")


def positive_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}")
    if not 0 < v < 1000:
        raise argparse.ArgumentTypeError(f"must be in (0, 1000), got {text!r}")
    return v


def frame_pngs(folder):
    """The paths of a folder's frame_NNNN.png files, in frame order."""
    if not os.path.isdir(folder):
        raise InputError(f"{folder}: not a directory")
    frames = sorted((int(m.group(1)), m.group(0)) for m in map(FRAME.fullmatch, os.listdir(folder)) if m)
    if not frames:
        raise InputError(f"{folder} holds no frame_NNNN.png files")
    return [os.path.join(folder, name) for _, name in frames]


def output_path(out, folder):
    """--out, or FRAMES_DIR/video.mp4; InputError unless it ends in .mp4 in an existing folder."""
    out = out or os.path.join(folder, "video.mp4")
    if not out.lower().endswith(".mp4"):
        raise InputError(f"--out: must end in .mp4 (got {out!r})")
    parent = os.path.dirname(out) or "."
    if not os.path.isdir(parent):
        raise InputError(f"--out: folder {parent} does not exist")
    return out


def encode(ffmpeg, pngs, fps, out):
    """Runs ffmpeg on links 000000.png, 000001.png, ... to the frames (consecutive numbers,
    whatever the frame range), into out + '.tmp', renamed to out on success."""
    tmp = out + ".tmp"
    try:
        with tempfile.TemporaryDirectory() as links:
            for i, png in enumerate(pngs):
                os.symlink(os.path.abspath(png), os.path.join(links, "%06d.png" % i))
            cmd = [ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-framerate", "%g" % fps,
                   "-i", os.path.join(links, "%06d.png"), "-vf", "scale=ceil(iw/2)*2:ceil(ih/2)*2",
                   "-c:v", "libx264", "-crf", "18", "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", tmp]
            r = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True)
        if r.returncode != 0:
            lines = r.stderr.strip().splitlines()
            return lines[-1] if lines else f"exit status {r.returncode}"
        os.replace(tmp, out)
        return None
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def main(argv=None):
    p = Parser(prog=PROG, description="Turn FRAMES_DIR/frame_NNNN.png into an H.264 MP4 with ffmpeg.")
    p.add_argument("frames_dir", help="folder of frame_NNNN.png files (trc render --out)")
    p.add_argument("--out", help="output MP4 (default: FRAMES_DIR/video.mp4)")
    p.add_argument("--fps", type=positive_float, default=30.0, help="frames per second (default: 30)")
    a = p.parse_args(argv)
    try:
        pngs = frame_pngs(a.frames_dir)
        out = output_path(a.out, a.frames_dir)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        print(f"{PROG}: error: ffmpeg is not on PATH; on Debian 12 install it with: apt-get install ffmpeg", file=sys.stderr)
        return 2
    failure = encode(ffmpeg, pngs, a.fps, out)
    if failure is not None:
        print(f"{PROG}: error: ffmpeg failed: {failure}", file=sys.stderr)
        return 1
    print(f"{out}: {len(pngs)} frames at {a.fps:g} fps")
    return 0


if __name__ == "__main__":
    sys.exit(main())

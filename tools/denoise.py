#!/usr/bin/env python3
"""Denoises a rendered sequence with Intel Open Image Denoise (OIDN), using trc's AOV layers.

    tools/denoise.py OUT [--out DIR] [--no-aux] [--clean-aux] [--quality high|balanced|fast] [--exposure STOPS]

OUT is a folder trc render wrote: every OUT/frame_NNNN.exr is denoised with OIDN's RT filter (hdr on, CPU
device, through the pyoidn package pinned in tools/requirements.txt), given the frame's albedo and normal layers
(channels albedo.R/G/B and normal.X/Y/Z, docs/usage.md) as its auxiliary images; --no-aux gives OIDN the colour
alone. --clean-aux tells OIDN the layers are noise-free (high-spp frames); by default OIDN prefilters them.

Writes DIR/frame_NNNN.exr (the denoised colour in R, G, B, the input's layers copied through) and
DIR/frame_NNNN.png (sRGB preview at --exposure, as trc render's), each atomically (a temporary name in DIR, then a
rename); DIR defaults to OUT_denoised beside OUT. Prints the seconds each frame took and their mean.

Exit status 0, or 2 on bad input (one line naming the folder or file; nothing written): no such folder, no
frame_NNNN.exr in it, an EXR that cannot be read, or an EXR without the albedo and normal layers when they are
asked for.
"""

import os
import re
import sys
import tempfile
import time

import numpy as np
import OpenEXR
from PIL import Image

from tool_util import InputError, Parser

PROG = "denoise.py"
FRAME = re.compile(r"frame_([0-9]{4,9})\.exr")
COLOUR = ("R", "G", "B")
ALBEDO = ("albedo.R", "albedo.G", "albedo.B")
NORMAL = ("normal.X", "normal.Y", "normal.Z")


def frames(folder):
    """The folder's frame_NNNN.exr paths, by frame number."""
    if not os.path.isdir(folder):
        raise InputError(f"{folder}: not a directory")
    names = sorted((int(m.group(1)), m.group(0)) for m in map(FRAME.fullmatch, os.listdir(folder)) if m)
    if not names:
        raise InputError(f"{folder} holds no frame_NNNN.exr files")
    return [os.path.join(folder, name) for _, name in names]


def read_channels(path):
    """{name: (h, w) float32} of every channel of an EXR."""
    try:
        with OpenEXR.File(path, separate_channels=True) as f:
            return {name: np.asarray(c.pixels, np.float32) for name, c in f.channels().items()}
    except Exception as e:  # OpenEXR raises plain exceptions for unreadable files
        raise InputError(f"{path}: cannot read EXR ({e})")


def check_channels(path, aux):
    """InputError naming the file when it lacks the colour, or the layers when aux."""
    try:
        with OpenEXR.File(path, separate_channels=True, header_only=True) as f:
            have = {c.name for c in f.header()["channels"]}
    except Exception as e:
        raise InputError(f"{path}: cannot read EXR ({e})")
    need = COLOUR + (ALBEDO + NORMAL if aux else ())
    missing = [c for c in need if c not in have]
    if missing:
        what = "the colour" if any(c in COLOUR for c in missing) else "the albedo and normal layers (render it with this trc, or pass --no-aux)"
        raise InputError(f"{path}: has no {' '.join(missing)} channels: {what}")


def stack(channels, names):
    return np.ascontiguousarray(np.stack([channels[n] for n in names], axis=-1), dtype=np.float32)


def srgb_preview(rgb, exposure):
    """8-bit sRGB of linear rgb at 2^exposure, clamped (trc's writePng)."""
    v = np.clip(np.nan_to_num(rgb * np.float32(2.0 ** exposure), nan=0.0), 0.0, 1.0)
    s = np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1.0 / 2.4) - 0.055)
    return np.rint(255.0 * s).astype(np.uint8)


def write_atomic_with(path, write):
    """write(tmp) to a temporary name beside path (keeping its extension), then renames it to path."""
    folder, base = os.path.split(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + base + ".", suffix=os.path.splitext(base)[1])
    os.close(fd)
    try:
        write(tmp)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_exr(path, channels):
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    write_atomic_with(path, lambda tmp: OpenEXR.File(header, channels).write(tmp))


def denoise_image(colour, albedo=None, normal=None, clean_aux=False, quality="high"):
    """(denoised float32 (h, w, 3), seconds) of one linear HDR image with OIDN's RT filter (CPU device), given the
    albedo and normal (h, w, 3) as its auxiliary images, or the colour alone when they are None. The seconds are those
    of the call (pyoidn makes the device and the filter, runs it); the study and this tool time the same thing."""
    import pyoidn  # only when denoising: bad input fails fast and without the library
    f32 = lambda a: None if a is None else np.ascontiguousarray(a, dtype=np.float32)
    t0 = time.perf_counter()
    result = pyoidn.denoise(f32(colour), f32(albedo), f32(normal), hdr=True, clean_aux=clean_aux, quality=quality)
    return np.asarray(result, np.float32), time.perf_counter() - t0


def denoise_frames(paths, out, aux=True, clean_aux=False, quality="high", exposure=0.0, png=True, report=None):
    """Denoises the frame EXRs `paths` (checked with check_channels) into out/frame_NNNN.exr (and .png when png);
    returns the seconds of each frame (stacking the channels and OIDN; not reading or writing). report(name, s) is
    called after each frame. InputError for an EXR that cannot be read."""
    os.makedirs(out, exist_ok=True)
    seconds = []
    for path in paths:
        ch = read_channels(path)
        t0 = time.perf_counter()
        colour = stack(ch, COLOUR)
        albedo, normal = (stack(ch, ALBEDO), stack(ch, NORMAL)) if aux else (None, None)
        result, _ = denoise_image(colour, albedo, normal, clean_aux, quality)
        seconds.append(time.perf_counter() - t0)
        name = os.path.splitext(os.path.basename(path))[0]
        written = {c: np.ascontiguousarray(result[:, :, i]) for i, c in enumerate(COLOUR)}
        written.update({c: v for c, v in ch.items() if c not in COLOUR})  # the layers, copied through
        write_exr(os.path.join(out, name + ".exr"), written)
        if png:
            preview = srgb_preview(result, exposure)
            write_atomic_with(os.path.join(out, name + ".png"),
                              lambda tmp: Image.fromarray(preview, "RGB").save(tmp, format="PNG"))
        if report:
            report(name, seconds[-1])
    return seconds


def main(argv):
    p = Parser(prog=PROG, description="Denoises trc render's frames with OIDN, using the albedo and normal layers.")
    p.add_argument("input", metavar="OUT", help="a folder of frame_NNNN.exr written by trc render")
    p.add_argument("--out", help="output folder (default: OUT_denoised)")
    p.add_argument("--no-aux", action="store_true", help="denoise the colour alone, without the albedo and normal layers")
    p.add_argument("--clean-aux", action="store_true", help="the layers are noise-free: OIDN does not prefilter them")
    p.add_argument("--quality", choices=("high", "balanced", "fast"), default="high", help="OIDN's filter quality (default: high)")
    p.add_argument("--exposure", type=float, default=0.0, help="exposure of the PNG previews in stops (default: 0)")
    args = p.parse_args(argv)
    if args.no_aux and args.clean_aux:
        p.error("--clean-aux needs the layers, which --no-aux leaves out")
    aux = not args.no_aux
    try:
        paths = frames(args.input)
        for path in paths:
            check_channels(path, aux)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    out = args.out or os.path.normpath(args.input) + "_denoised"
    try:
        seconds = denoise_frames(paths, out, aux, args.clean_aux, args.quality, args.exposure,
                                 report=lambda name, s: print(f"{name}: {s:.3f} s"))
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    print(f"{PROG}: denoised {len(paths)} frame(s) of {args.input} ({'colour only' if not aux else 'colour + albedo + normal'}) "
          f"in {sum(seconds):.3f} s, {sum(seconds) / len(seconds):.3f} s per frame -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

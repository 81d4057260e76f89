#!/usr/bin/env python3
"""Validate trc's path tracer (`--mode pt`) against Mitsuba 3.

    tools/validate_reference.py [--quick] [--scenes A.json,B.json] [--frames 0,15]
        [--spp N] [--resolution WxH] [--bounces B] [--seed S] [--out DIR]
        [--table FILE.md] [--trc PATH] [--variant V] [--export]

Every (scene, frame) is rendered by trc (`trc render --mode pt`) and by Mitsuba 3
(tools/mitsuba_scene.py) at the same resolution, spp and bounces. Mitsuba 3 reads no glTF and
tools/mitsuba_scene.py reads trc JSON scenes only: for a glTF scene (.gltf, .glb), a JSON scene
with a glTF object ({"gltf": FILE}), or any scene with --export, `trc export SCENE --frame F` writes the frame as a static trc JSON scene
(OUT/export/NAME_fNNNN/scene.json) and Mitsuba renders that, while trc renders the original. Each renderer
renders two independent halves of spp/2 samples (seeds S and S+1); their mean is
the compared image and their difference measures the noise.

Options and defaults:
  --quick           64x64, 128 spp, noise-aware block tolerance (see below); this is
                    the ctest test (default: off = full run, 128x128, 1024 spp)
  --scenes LIST     comma-separated scene files (default: every scenes/*.json, Phong through
                    the trcphong plugin (tools/mitsuba_phong.py), every scenes/gltf/*.gltf
                    (through trc export), plus tests/scenes/*.json:
                    GGX variants of the glossy scenes that add point lights, moving emitters
                    and diffuse+GGX blends, a box lit by spot lights, and a Phong-only box)
  --frames LIST     comma-separated frames for every scene (default: 0 for a static
                    scene; first, middle and last for an animated one; --quick: first
                    and last)
  --spp N           samples per pixel, even (default: 1024; --quick 128)
  --resolution WxH  (default: 128x128; --quick 64x64)
  --bounces B       indirect bounces, Mitsuba max_depth = B + 2 (default: 3)
  --seed S          seeds S and S+1 for the two halves (default: 1)
  --out DIR         renders and results.json (default: out/validate-reference)
  --table FILE      the table as markdown (default: DIR/table.md)
  --trc PATH        trc executable (default: build/release/trc)
  --variant V       Mitsuba variant (default: llvm_ad_rgb)
  --export          hand every scene to Mitsuba through `trc export` (default: glTF scenes and
                    JSON scenes with glTF objects only)

Measures, per compared frame (luminance Y = 0.212671 R + 0.715160 G + 0.072169 B):
  blocks     share of 8x8 pixel blocks whose mean Y agrees, |Yt - Ym| <= tol_b * Ym
  mean ratio global mean Y of trc / Mitsuba
  relMSE     mean over pixels of (Ya - Yb)^2 / (Yb^2 + 0.01) (trc diff's), both ways
  times      seconds of each renderer (both halves together)

Noise. For pixel p with half images x1, x2 (spp/2 each) the full-image pixel is
(x1 + x2)/2 and Var[(x1 + x2)/2] is estimated by (x1 - x2)^2 / 4. Pixels are
independent, so the standard error of an 8x8 block mean is
    SE_b = sqrt(sum_p (x1_p - x2_p)^2 / 4) / 64,
and of the trc - Mitsuba block difference SE_diff,b = sqrt(SE_trc,b^2 + SE_mi,b^2).
The global mean's SE is the same sum over all pixels divided by their count.

Pass criteria, on every compared frame:
  full run:  >= 95% of blocks with tol_b = 3% and |mean ratio - 1| <= 1.5%.
  --quick:   >= 95% of blocks with tol_b = max(3%, 3 SE_diff,b / Ym_b) and
             |mean ratio - 1| <= max(1.5%, 3 SE_diff,global / Ym_global): the
             tolerance widens only as far as the measured noise of that block
             (3 standard errors: 0.3% of agreeing blocks fall outside).
The table also shows, for every run, the share of blocks within 3 SE_diff,b alone
("noise" column) and the median relative block SE, so disagreement beyond noise is
visible at any spp.

Exit status: 0 all frames pass, 1 some frame fails, 2 bad input or usage.
"""

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mitsuba_scene as ms  # noqa: E402

PROG = "validate_reference.py"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BLOCK = 8
BLOCK_TOL = 0.03
MEAN_TOL = 0.015
BLOCK_SHARE = 0.95
Z = 3.0
LUM = np.array([0.212671, 0.715160, 0.072169])


# ---------------------------------------------------------------- statistics

def luminance(img):
    return img.astype(np.float64) @ LUM


def block_sums(y):
    """Sum of each BLOCK x BLOCK block of a 2-D array (the ragged edge is dropped)."""
    h, w = (y.shape[0] // BLOCK) * BLOCK, (y.shape[1] // BLOCK) * BLOCK
    return y[:h, :w].reshape(h // BLOCK, BLOCK, w // BLOCK, BLOCK).sum(axis=(1, 3))


def noise_stats(y1, y2):
    """(block means, block SEs, global mean, global SE) of the mean of two half renders."""
    y, var = 0.5 * (y1 + y2), 0.25 * (y1 - y2) ** 2
    n = BLOCK * BLOCK
    h, w = (y.shape[0] // BLOCK) * BLOCK, (y.shape[1] // BLOCK) * BLOCK
    return (block_sums(y) / n, np.sqrt(block_sums(var)) / n,
            y[:h, :w].mean(), np.sqrt(var[:h, :w].sum()) / (h * w))


def relmse(a, b):
    """trc diff's relMSE of luminance a against b."""
    return float(np.mean((a - b) ** 2 / (b ** 2 + 0.01)))


def compare(trc_halves, mi_halves, quick):
    """The measures and the verdict for one frame (dict)."""
    yt = [luminance(x) for x in trc_halves]
    ym = [luminance(x) for x in mi_halves]
    bt, set_, gt, gset = noise_stats(*yt)
    bm, sem, gm, gsem = noise_stats(*ym)
    se_diff = np.sqrt(set_ ** 2 + sem ** 2)
    floor = 1e-6 * max(gm, 1e-12)  # blocks that are black in both agree
    ref = np.maximum(bm, floor)
    rel_diff = np.abs(bt - bm) / ref
    noise_tol = Z * se_diff / ref
    tol = np.maximum(BLOCK_TOL, noise_tol) if quick else np.full_like(ref, BLOCK_TOL)
    mean_tol = max(MEAN_TOL, Z * np.sqrt(gset ** 2 + gsem ** 2) / gm) if quick else MEAN_TOL
    ratio = gt / gm
    r = {"blocks": float(np.mean(rel_diff <= tol)),
         "blocks_noise": float(np.mean(rel_diff <= noise_tol)),
         "block_tol_median": float(np.median(tol)),
         "block_se_median": float(np.median(se_diff / ref)),
         "mean_ratio": float(ratio), "mean_tol": float(mean_tol),
         "relmse_trc_vs_mi": relmse(0.5 * (yt[0] + yt[1]), 0.5 * (ym[0] + ym[1])),
         "relmse_mi_vs_trc": relmse(0.5 * (ym[0] + ym[1]), 0.5 * (yt[0] + yt[1])),
         "worst_blocks": worst_blocks(bt, bm, se_diff, ref)}
    r["pass"] = bool(r["blocks"] >= BLOCK_SHARE and abs(ratio - 1.0) <= mean_tol)
    return r


def worst_blocks(bt, bm, se_diff, ref, count=3):
    """The blocks that disagree most in standard errors: (row, col, trc/mi ratio, z)."""
    z = (bt - bm) / np.maximum(se_diff, 1e-12 * ref)
    order = np.argsort(-np.abs(z), axis=None)[:count]
    return [{"block_row": int(i // bt.shape[1]), "block_col": int(i % bt.shape[1]),
             "ratio": float(bt.flat[i] / ref.flat[i]), "z": float(z.flat[i])} for i in order]


# ---------------------------------------------------------------- renderers

def render_trc(trc, scene, frame, spp, bounces, res, seed, out_dir):
    """trc pt render of one frame: (image, seconds from stats.json)."""
    os.makedirs(out_dir, exist_ok=True)
    cmd = [trc, "render", scene, "--mode", "pt", "--spp", str(spp), "--bounces", str(bounces),
           "--frames", str(frame), "--resolution", f"{res[0]}x{res[1]}", "--out", out_dir,
           "--quiet", "--seed", str(seed)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}): {proc.stderr.strip()}")
    with open(os.path.join(out_dir, "stats.json")) as f:
        seconds = float(json.load(f)["total_seconds"])
    return ms.read_exr(os.path.join(out_dir, f"frame_{frame:04d}.exr")), seconds


GLTF_SUFFIXES = (".gltf", ".glb")


def is_gltf(scene):
    return scene.lower().endswith(GLTF_SUFFIXES)


def has_gltf_objects(scene):
    """A JSON scene with an object {"gltf": FILE}: the converter cannot read it, trc export can."""
    return any("gltf" in obj for obj in scene.get("objects", []) if isinstance(obj, dict))


def needs_export(path):
    """Whether Mitsuba gets the scene through `trc export` whatever --export says."""
    return is_gltf(path) or has_gltf_objects(ms.load_scene(path))


def run_trc_tool(trc, args):
    """stdout of `trc ARGS`; RuntimeError naming the command on failure."""
    cmd = [trc] + args
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}): {proc.stderr.strip()}")
    return proc.stdout


def trc_frame_count(trc, scene):
    """The scene's frame count as trc reads it (`trc info --json`: glTF animations sampled at 24 fps)."""
    try:
        return int(json.loads(run_trc_tool(trc, ["info", scene, "--json"]))["frames"])
    except RuntimeError as e:
        raise ms.InputError(str(e))


def export_frame(trc, scene, frame, out_root):
    """`trc export` of one frame: the path of its static trc JSON scene."""
    name = os.path.splitext(os.path.basename(scene))[0]
    out_dir = os.path.join(out_root, "export", f"{name}_f{frame:04d}")
    run_trc_tool(trc, ["export", scene, "--frame", str(frame), "--out", out_dir])
    return os.path.join(out_dir, "scene.json")


def render_mitsuba(scene, frame, spp, bounces, res, seed, variant, out_path):
    """Mitsuba render of one frame, written to out_path: (image, seconds)."""
    start = time.perf_counter()
    mi, mi_scene, spp = ms.load_frame(scene, frame, spp, bounces, res, seed, variant)
    image, _ = ms.render_loaded(mi, mi_scene, spp, seed)
    seconds = time.perf_counter() - start
    ms.write_exr(out_path, image)
    return image, seconds


def run_frame(args, scene, frame):
    """Render both halves in both renderers and compare one frame (dict)."""
    name = os.path.splitext(os.path.basename(scene))[0]
    half = args.spp // 2
    trc_imgs, mi_imgs, t_trc, t_mi = [], [], 0.0, 0.0
    # Mitsuba's half: the scene itself, or its frame exported as a static trc JSON scene (frame 0 of it).
    mi_scene, mi_frame = scene, frame
    if args.export or needs_export(scene):
        mi_scene, mi_frame = export_frame(args.trc, scene, frame, args.out), 0
        try:
            ms.check_supported(ms.load_scene(mi_scene), mi_scene)
        except ms.InputError as e:
            raise RuntimeError(str(e))
    for k in range(2):
        seed = args.seed + k
        img, sec = render_trc(args.trc, scene, frame, half, args.bounces, args.resolution, seed,
                              os.path.join(args.out, "trc", f"{name}_f{frame:04d}_s{seed}"))
        trc_imgs.append(img)
        t_trc += sec
        img, sec = render_mitsuba(mi_scene, mi_frame, half, args.bounces, args.resolution, seed, args.variant,
                                  os.path.join(args.out, "mitsuba", f"{name}_frame_{frame:04d}_s{seed}.exr"))
        mi_imgs.append(img)
        t_mi += sec
    r = compare(trc_imgs, mi_imgs, args.quick)
    r.update({"scene": os.path.relpath(scene, ROOT) if scene.startswith(ROOT) else scene, "frame": frame,
              "trc_seconds": t_trc, "mitsuba_seconds": t_mi, "mitsuba_scene": mi_scene})
    return r


# ---------------------------------------------------------------- table

def table_markdown(rows, args):
    """The results as a markdown table with a settings line."""
    mode = "quick" if args.quick else "full"
    tol = "max(3%, 3 SE)" if args.quick else "3%"
    lines = [f"{mode} run: {args.resolution[0]}x{args.resolution[1]}, {args.spp} spp, {args.bounces} bounces "
             f"(Mitsuba max_depth {args.bounces + 2}), seeds {args.seed},{args.seed + 1}; "
             f"block tolerance {tol}, pass: blocks >= 95% and global mean within "
             f"{'max(1.5%, 3 SE)' if args.quick else '1.5%'}",
             "",
             "| scene | frame | blocks agree | noise (3 SE) | median block SE | mean ratio trc/mi "
             "| relMSE trc vs mi | relMSE mi vs trc | trc s | mitsuba s | pass |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['frame']} | {100 * r['blocks']:.1f}% | {100 * r['blocks_noise']:.1f}% "
                     f"| {100 * r['block_se_median']:.2f}% | {r['mean_ratio']:.4f} | {r['relmse_trc_vs_mi']:.2e} "
                     f"| {r['relmse_mi_vs_trc']:.2e} | {r['trc_seconds']:.2f} | {r['mitsuba_seconds']:.2f} "
                     f"| {'yes' if r['pass'] else 'NO'} |")
    return "\n".join(lines) + "\n"


def write_atomic(path, text):
    """Write text to path via a temporary file and a rename."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".", suffix=".partial")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


# ---------------------------------------------------------------- command line

def default_scenes():
    """Every shipped scene (JSON, then glTF), then the validation scenes (check_args refuses any the converter cannot take)."""
    return sorted(glob.glob(os.path.join(ROOT, "scenes", "*.json"))) + \
        sorted(glob.glob(os.path.join(ROOT, "scenes", "gltf", "*.gltf"))) + \
        sorted(glob.glob(os.path.join(ROOT, "tests", "scenes", "*.json")))


def scene_frames(scene_path, frames, quick, count):
    """The frames to compare for one scene (checked against its frame count)."""
    if frames is None:
        picks = [0, count - 1] if quick else [0, (count - 1) // 2, count - 1]
        return sorted(set(picks))
    for f in frames:
        if not 0 <= f < count:
            raise ms.InputError(f"{scene_path}: --frames: frame {f} out of range (frames 0..{count - 1})")
    return frames


def int_list(text):
    try:
        values = [int(x) for x in text.split(",") if x != ""]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got {text!r}")
    if not values:
        raise argparse.ArgumentTypeError("empty list")
    return values


def build_parser():
    p = ms._Parser(prog=PROG, description="Validate trc pt against Mitsuba 3 (see the module docstring).")
    p.add_argument("--quick", action="store_true", help="64x64, 128 spp, noise-aware tolerance (default: off)")
    p.add_argument("--scenes", type=lambda s: [x for x in s.split(",") if x],
                   help="comma-separated scenes (default: every shipped and test scene)")
    p.add_argument("--frames", type=int_list, help="comma-separated frames (default: 0 if static, else first, middle and last; --quick first and last)")
    p.add_argument("--spp", type=ms.positive_int, help="even samples per pixel (default: 1024; --quick 128)")
    p.add_argument("--resolution", type=ms.parse_resolution, help="WxH (default: 128x128; --quick 64x64)")
    p.add_argument("--bounces", type=ms.non_negative_int, default=3, help="indirect bounces (default: 3)")
    p.add_argument("--seed", type=ms.non_negative_int, default=1, help="seed of the first half (default: 1)")
    p.add_argument("--out", default=os.path.join("out", "validate-reference"),
                   help="output folder (default: out/validate-reference)")
    p.add_argument("--table", help="markdown table file (default: OUT/table.md)")
    p.add_argument("--trc", default=os.path.join(ROOT, "build", "release", "trc"),
                   help="trc executable (default: build/release/trc)")
    p.add_argument("--variant", default=ms.DEFAULT_VARIANT, help=f"Mitsuba variant (default: {ms.DEFAULT_VARIANT})")
    p.add_argument("--export", action="store_true",
                   help="hand every scene to Mitsuba through trc export (default: glTF scenes only)")
    return p


def check_args(args):
    """Fill in the defaults that depend on --quick and check the rest (InputError)."""
    args.spp = args.spp or (128 if args.quick else 1024)
    args.resolution = args.resolution or ((64, 64) if args.quick else (128, 128))
    if args.spp % 2:
        raise ms.InputError(f"--spp: must be even (two halves of spp/2), got {args.spp}")
    if not (os.path.isfile(args.trc) and os.access(args.trc, os.X_OK)):
        raise ms.InputError(f"--trc: {args.trc}: not an executable file")
    args.table = args.table or os.path.join(args.out, "table.md")
    ms._mitsuba(args.variant)  # an unknown variant is bad input, found before any render
    scenes = args.scenes or default_scenes()
    plan = []
    for s in scenes:
        if is_gltf(s):  # trc reads it; the converter checks each frame's export (run_frame)
            count = trc_frame_count(args.trc, s)
        else:
            scene = ms.load_scene(s)
            if not has_gltf_objects(scene):  # with them, each frame's export is checked (run_frame)
                ms.check_supported(scene, s)
            count = int(scene.get("frames", 1))
        plan += [(s, f) for f in scene_frames(s, args.frames, args.quick, count)]
    return plan


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        plan = check_args(args)
    except ms.InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    rows = []
    for scene, frame in plan:
        try:
            rows.append(run_frame(args, scene, frame))
        except RuntimeError as e:
            print(f"{PROG}: error: {e}", file=sys.stderr)
            return 1
        r = rows[-1]
        print(f"{r['scene']} frame {frame}: blocks {100 * r['blocks']:.1f}%, mean ratio {r['mean_ratio']:.4f}, "
              f"{'pass' if r['pass'] else 'FAIL'}", file=sys.stderr, flush=True)
    table = table_markdown(rows, args)
    write_atomic(args.table, table)
    write_atomic(os.path.join(args.out, "results.json"), json.dumps(rows, indent=2) + "\n")
    print(table, end="")
    failed = [r for r in rows if not r["pass"]]
    print(f"{len(rows) - len(failed)}/{len(rows)} frames pass" + (": FAIL" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

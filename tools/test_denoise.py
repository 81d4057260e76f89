#!/usr/bin/env python3
"""tools/denoise.py on a tiny render: OIDN with trc's albedo and normal layers (and with the colour alone) brings a
2-spp frame closer to a 256-spp render of it (trc diff's relMSE) than the noisy frame is, writes its EXR and PNG
atomically, and bad input (no such folder, an EXR without the layers) is one error line naming it, exit status 2,
nothing written.

    tools/test_denoise.py --trc PATH --out DIR
"""

import argparse
import os
import shutil
import subprocess
import sys

import numpy as np
import OpenEXR

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.path.join(ROOT, "tools", "denoise.py")
SCENE = os.path.join(ROOT, "scenes", "cornell-box.json")
LUM = np.array([0.212671, 0.715160, 0.072169])  # trc's luminance weights (core/util/math.h)


def render(trc, out, spp):
    subprocess.run([trc, "render", SCENE, "--mode", "pt", "--resolution", "64x64", "--spp", str(spp), "--quiet", "--out", out], check=True)


def colour(path):
    with OpenEXR.File(path, separate_channels=True) as f:
        ch = f.channels()
        return np.stack([np.asarray(ch[c].pixels, np.float64) for c in "RGB"], axis=-1)


def rel_mse(test, ref):
    """trc diff's relMSE: mean over pixels of (lum(test) - lum(ref))^2 / (lum(ref)^2 + 0.01)."""
    x, y = test @ LUM, ref @ LUM
    return float(np.mean((x - y) ** 2 / (y * y + 0.01)))


def denoise(*args):
    return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--trc", required=True)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    failures, checks = [], 0
    noisy, ref = os.path.join(args.out, "noisy"), os.path.join(args.out, "ref")
    render(args.trc, noisy, 2)
    render(args.trc, ref, 256)
    reference = colour(os.path.join(ref, "frame_0000.exr"))
    before = rel_mse(colour(os.path.join(noisy, "frame_0000.exr")), reference)
    for label, extra in (("with the layers", []), ("colour only", ["--no-aux"])):
        out = os.path.join(args.out, "denoised-" + ("aux" if not extra else "no-aux"))
        r = denoise(noisy, "--out", out, *extra)
        checks += 1
        if r.returncode != 0:
            failures.append(f"{label}: exit {r.returncode}: {r.stderr.strip()[-300:]}")
            continue
        after = rel_mse(colour(os.path.join(out, "frame_0000.exr")), reference)
        print(f"{label}: relMSE to 256 spp {before:.4f} noisy -> {after:.4f} denoised; {r.stdout.strip().splitlines()[-1]}")
        if not after < 0.5 * before:
            failures.append(f"{label}: relMSE {after:.4f} denoised, {before:.4f} noisy: expected at most half")
        left = sorted(os.listdir(out))
        if left != ["frame_0000.exr", "frame_0000.png"]:
            failures.append(f"{label}: {out} holds {left}, expected frame_0000.exr and frame_0000.png alone")
        if "s per frame" not in r.stdout:
            failures.append(f"{label}: no seconds per frame in {r.stdout!r}")
    # The default output folder is OUT_denoised, beside OUT.
    r = denoise(noisy)
    checks += 1
    if r.returncode != 0 or not os.path.isfile(os.path.join(args.out, "noisy_denoised", "frame_0000.exr")):
        failures.append(f"default --out: exit {r.returncode}, {os.listdir(args.out)}")
    # Bad input: one line naming what is wrong, exit 2, nothing written.
    missing = os.path.join(args.out, "no-such-folder")
    plain = os.path.join(args.out, "plain")
    os.makedirs(plain)
    rgb = colour(os.path.join(noisy, "frame_0000.exr")).astype(np.float32)
    OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage},
                 {c: np.ascontiguousarray(rgb[:, :, i]) for i, c in enumerate("RGB")}).write(os.path.join(plain, "frame_0000.exr"))
    for label, folder, names in (("a missing folder", missing, missing), ("an EXR without the layers", plain, os.path.join(plain, "frame_0000.exr"))):
        out = os.path.join(args.out, "bad-out")
        r = denoise(folder, "--out", out)
        checks += 1
        lines = r.stderr.strip().splitlines()
        if r.returncode != 2 or len(lines) != 1 or names not in lines[0] or os.path.exists(out):
            failures.append(f"{label}: exit {r.returncode}, stderr {r.stderr!r}: expected exit 2, one line naming {names}, nothing written")
    # The colour alone needs no layers.
    r = denoise(plain, "--no-aux", "--out", os.path.join(args.out, "plain-denoised"))
    checks += 1
    if r.returncode != 0:
        failures.append(f"--no-aux of a colour-only EXR: exit {r.returncode}: {r.stderr.strip()[-300:]}")
    for f in failures:
        print("FAILED:", f)
    print(f"{checks - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

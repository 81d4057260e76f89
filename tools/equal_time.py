#!/usr/bin/env python3
"""A cache mode against pt at equal time: diffuse mode on diffuse pixels, radiance mode on the whole image.

    tools/equal_time.py [--mode diffuse|radiance] [--pixels diffuse|all] [--scenes A.json,B.json]
        [--frame F] [--resolution WxH] [--bounces B] [--ref-spp N] [--cache-spp N] [--out DIR] [--trc PATH]

For each scene:
  1. a converged pt reference at --ref-spp (default 4096) samples per pixel;
  2. the cache mode at --cache-spp samples per pixel (its direct light needs them; the
     cache itself is per frame): its wall time T_d and relMSE e_d;
  3. pt at the spp whose wall time matches T_d (from a timed 8-spp run): e_pt;
  4. the pt spp (and time) that would reach e_d, from relMSE ~ 1/spp.
relMSE is trc diff's, mean over pixels of (a - b)^2 / (b^2 + 0.01) on luminance,
taken over diffuse pixels only (--pixels diffuse) or every pixel (--pixels all): a mask render (the scene with black diffuse
materials, its glossy materials turned into red emitters and its emitters into blue
ones, 4 spp) keeps the pixels that show neither.

Options and defaults:
  --mode M          diffuse or radiance (default diffuse)
  --pixels P        diffuse or all (default: diffuse for diffuse mode, all for radiance mode)
  --scenes LIST     comma-separated scenes (default: scenes/cornell-box.json,scenes/diffuse-room.json)
  --frame F         frame (default 0)
  --resolution WxH  image size (default 128x128)
  --bounces B       indirect bounces (default 3)
  --ref-spp N       reference samples per pixel (default 4096)
  --cache-spp N     the cache mode's samples per pixel (default 128)
  --out DIR         renders and table.md (default out/equal-time)
  --trc PATH        trc executable (default build/release/trc)

Exit status 0, or 2 on bad input (one line).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import OpenEXR

from tool_util import write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LUM = np.array([0.212671, 0.715160, 0.072169])


def load(path):
    """Luminance of an EXR."""
    return OpenEXR.File(path).channels()["RGB"].pixels @ LUM


def render(trc, scene, out, args):
    """Runs trc render; returns (luminance image, seconds)."""
    subprocess.run([trc, "render", scene, "--quiet", "--out", out] + args, check=True)
    stats = json.load(open(os.path.join(out, "stats.json")))
    frame = stats["frames"][0]
    return load(os.path.join(out, "frame_%04d.exr" % frame["frame"])), stats["total_seconds"]


def is_glossy(m):
    """As trc: phong or ggx with a non-zero specular (defaults 0.2 and 1)."""
    default = [1, 1, 1] if m["type"] == "ggx" else [0.2, 0.2, 0.2]
    return m["type"] in ("phong", "ggx") and any(v > 0 for v in m.get("specular", default))


def mask_scene(scene_path, tmpdir):
    """A copy of the scene with black diffuse surfaces, glossy materials as red emitters and lights as blue ones."""
    scene = json.load(open(scene_path))
    base = os.path.dirname(os.path.abspath(scene_path))
    mats = {}
    for name, m in scene.get("materials", {}).items():
        if m["type"] == "emitter" or is_glossy(m):
            mats[name] = {"type": "emitter", "radiance": [0, 0, 1] if m["type"] == "emitter" else [1, 0, 0]}
        else:
            mats[name] = {"type": "diffuse", "albedo": [0, 0, 0]}  # black: only what the camera sees directly shows
    scene["materials"] = mats
    for o in scene["objects"]:
        if "mesh" in o:
            o["mesh"] = os.path.join(base, o["mesh"])
    scene.pop("lights", None)
    scene.pop("render", None)
    path = os.path.join(tmpdir, "mask.json")
    json.dump(scene, open(path, "w"))
    return path


def diffuse_mask(trc, scene, frame, res, tmpdir):
    """Pixels with no glossy surface or emitter in them (black in the mask render; misses count as diffuse)."""
    out = os.path.join(tmpdir, "mask")
    subprocess.run([trc, "render", mask_scene(scene, tmpdir), "--quiet", "--out", out, "--frames", str(frame), "--resolution", res,
                    "--spp", "4", "--bounces", "0"], check=True)
    rgb = OpenEXR.File(os.path.join(out, "frame_%04d.exr" % frame)).channels()["RGB"].pixels
    return (rgb[..., 0] < 1e-3) & (rgb[..., 2] < 1e-3)


def relmse(a, b, mask):
    e = (a - b) ** 2 / (b * b + 0.01)
    return float(e[mask].mean())


def main():
    p = argparse.ArgumentParser(description="a cache mode against pt at equal time")
    p.add_argument("--mode", choices=["diffuse", "radiance"], default="diffuse")
    p.add_argument("--pixels", choices=["diffuse", "all"])
    p.add_argument("--scenes", default="scenes/cornell-box.json,scenes/diffuse-room.json")
    p.add_argument("--frame", type=int, default=0)
    p.add_argument("--resolution", default="128x128")
    p.add_argument("--bounces", type=int, default=3)
    p.add_argument("--ref-spp", type=int, default=4096)
    p.add_argument("--cache-spp", type=int, default=128)
    p.add_argument("--out", default="out/equal-time")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"))
    a = p.parse_args()
    pixels = a.pixels or ("diffuse" if a.mode == "diffuse" else "all")
    for s in a.scenes.split(","):
        if not os.path.isfile(s):
            print("equal_time.py: error: %s: no such scene file" % s, file=sys.stderr)
            return 2
    common = ["--frames", str(a.frame), "--resolution", a.resolution, "--bounces", str(a.bounces)]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for s in a.scenes.split(","):
            name = os.path.splitext(os.path.basename(s))[0]
            out = os.path.join(a.out, name)
            mask = diffuse_mask(a.trc, s, a.frame, a.resolution, tmp) if pixels == "diffuse" else None
            ref, _ = render(a.trc, s, os.path.join(out, "reference"), common + ["--mode", "pt", "--spp", str(a.ref_spp), "--seed", "77"])
            cache, t_d = render(a.trc, s, os.path.join(out, a.mode), common + ["--mode", a.mode, "--spp", str(a.cache_spp)])
            if mask is None:
                mask = np.ones(ref.shape, dtype=bool)
            _, t8 = render(a.trc, s, os.path.join(out, "pt8"), common + ["--mode", "pt", "--spp", "8"])
            spp_eq = max(1, int(round(8 * t_d / t8)))
            pt, t_pt = render(a.trc, s, os.path.join(out, "pt-equal"), common + ["--mode", "pt", "--spp", str(spp_eq)])
            e_d, e_pt = relmse(cache, ref, mask), relmse(pt, ref, mask)
            spp_same_error = spp_eq * e_pt / e_d
            rows.append((name, int(mask.sum()), t_d, e_d, spp_eq, t_pt, e_pt, e_d / e_pt, spp_same_error, t8 / 8 * spp_same_error / t_d))
    lines = ["| scene | %s px | %s mode s | relMSE | pt spp at equal time | pt s | pt relMSE | error ratio (cache/pt) | pt spp for cache's error | speed-up at equal error |" % (pixels, a.mode),
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %d | %.2f | %.3g | %d | %.2f | %.3g | %.2f | %.0f | %.1fx |" % r)
    write_table(a.out, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())

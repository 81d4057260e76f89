#!/usr/bin/env python3
"""Tests of tools/mitsuba_scene.py: orientation, handedness, emitter sides, keys, errors.

    tools/test_mitsuba_scene.py [--trc PATH] [--out DIR]

Options and defaults:
  --trc PATH  trc executable (default: build/release/trc)
  --out DIR   scratch folder for the renders (default: out/test-mitsuba-scene)

Checks, each with trc and with Mitsuba (tiny renders, a few seconds in all):
  cornell     scenes/cornell-box.json at 32x32: the left third is red-dominant and the
              right third green-dominant in both, and the thirds' luminances agree.
  corner      a generated scene seen by an oblique camera on a non-square 48x32 film
              with emitters only (direct view, black background):
                - an animated emitter sphere (translation + rotation about an offset
                  pivot, keys at frames 0 and 10, rendered at frame 3) placed, by trc's
                  camera model, at the top-left pixel (10.5, 7.5): its centroid must land
                  there within 1 pixel in both;
                - a green quad facing the camera at the bottom right: visible in both;
                - a blue quad facing away at the bottom left: black in both;
                - a red OBJ triangle, counter-clockwise toward the camera, top right:
                  visible in both; its clockwise twin beside it: black in both.
  keys        eval_transform / eval_camera against hand-computed values (slerp,
              nearest key holds).
  spot        a keyed spot light's to_world (position and axis, by direction and by
              target), its angles and trc's defaults; an unknown light type refused.
  errors      unknown material type, a Phong exponent of 0, missing scene and bad option:
              exit status 2, one line, nothing written.
  phong       the converter maps phong to twosided trcphong with trc's defaults (the
              plugin itself: tools/test_mitsuba_phong.py).

Exit status: 0 all checks pass, 1 otherwise.
"""

import json
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mitsuba_scene as ms  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.path.join(ROOT, "tools", "mitsuba_scene.py")
FAILURES = []


def check(ok, what):
    """Record one check; print it."""
    print(f"{'ok  ' if ok else 'FAIL'} {what}")
    if not ok:
        FAILURES.append(what)


def render_both(trc, scene, out, spp, bounces, res, frame=0):
    """(trc image, Mitsuba image) of one frame."""
    tdir = os.path.join(out, "trc-" + os.path.splitext(os.path.basename(scene))[0])
    subprocess.run([trc, "render", scene, "--mode", "pt", "--spp", str(spp), "--bounces", str(bounces),
                    "--frames", str(frame), "--resolution", f"{res[0]}x{res[1]}", "--out", tdir,
                    "--quiet", "--seed", "3"], check=True)
    t = ms.read_exr(os.path.join(tdir, f"frame_{frame:04d}.exr"))
    m, _ = ms.render_frame(scene, frame, spp, bounces, res, seed=3)
    return t, m


# ---------------------------------------------------------------- cornell box

def check_cornell(trc, out):
    t, m = render_both(trc, os.path.join(ROOT, "scenes", "cornell-box.json"), out, 64, 1, (32, 32))
    for name, img in (("trc", t), ("mitsuba", m)):
        left, right = img[:, :10].mean(axis=(0, 1)), img[:, -10:].mean(axis=(0, 1))
        check(left[0] > 2 * left[1] and left[0] > 2 * left[2], f"cornell {name}: left third red-dominant {left.round(4)}")
        check(right[1] > right[0] and right[1] > right[2], f"cornell {name}: right third green-dominant {right.round(4)}")
    for name, sl in (("left", np.s_[:, :10]), ("middle", np.s_[:, 11:21]), ("right", np.s_[:, -10:])):
        ratio = t[sl].mean() / m[sl].mean()
        check(abs(ratio - 1) < 0.05, f"cornell {name} third trc/mitsuba = {ratio:.4f} (within 5%)")


# ---------------------------------------------------------------- corner scene

W, H, FOV = 48, 32, 50.0
EYE, TARGET, UP = np.array([1.5, 1.2, 2.5]), np.array([0.2, 0.4, 0.0]), np.array([0.0, 1.0, 0.0])


def camera_basis():
    """trc's camera frame: forward, right = normalize(forward x up), up' = right x forward."""
    f = (TARGET - EYE) / np.linalg.norm(TARGET - EYE)
    r = np.cross(f, UP)
    r /= np.linalg.norm(r)
    return f, r, np.cross(r, f)


def unproject(px, py, dist):
    """World point at distance dist along trc's camera ray through pixel position (px, py)."""
    f, r, u = camera_basis()
    tx = math.tan(math.radians(FOV) / 2)
    x = (2 * px / W - 1) * tx
    y = (1 - 2 * py / H) * tx * H / W
    d = f + x * r + y * u
    return EYE + dist * d / np.linalg.norm(d)


def corner_scene(folder):
    """Write the corner scene (JSON + one OBJ); returns its path and the sphere's pixel."""
    f, r, u = camera_basis()
    sphere_px = (10.5, 7.5)
    centre = unproject(*sphere_px, 2.5)
    # Keys: at frame 3 of 0..10 the object is T(3/10) R(slerp 3/10 of 0..80 deg about y) applied to
    # a model-space centre offset from the pivot; solve the frame-0 translation so it lands on `centre`.
    offset = np.array([0.3, 0.0, 0.0])
    rot = ms.quat_matrix(ms.axis_angle_quat([0, 1, 0, 24.0]))
    t_end_minus_start = np.array([0.2, -0.1, 0.1])
    t0 = centre - rot @ offset - 0.3 * t_end_minus_start
    quad_c, away_c = unproject(38, 25, 3.0), unproject(10, 25, 3.0)
    s = 0.25
    tri_a, tri_b = unproject(33, 12, 3.0), unproject(41, 12, 3.0)
    with open(os.path.join(folder, "tri.obj"), "w") as fobj:
        for a in (tri_a, tri_b):
            for p in (a, a + r * s, a + u * s):
                fobj.write(f"v {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}\n")
        fobj.write("f 1 2 3\nf 4 6 5\n")  # counter-clockwise toward the camera, then clockwise
    scene = {
        "frames": 11,
        "camera": {"resolution": [W, H], "fov": FOV,
                   "keys": [{"frame": 0, "eye": EYE.tolist(), "target": TARGET.tolist(), "up": UP.tolist()}]},
        "materials": {"white": {"type": "emitter", "radiance": [4, 4, 4]},
                      "green": {"type": "emitter", "radiance": [0, 3, 0]},
                      "blue": {"type": "emitter", "radiance": [0, 0, 3]},
                      "red": {"type": "emitter", "radiance": [3, 0, 0]}},
        "objects": [
            {"name": "ball", "sphere": {"center": offset.tolist(), "radius": 0.08}, "material": "white",
             "keys": [{"frame": 0, "translate": t0.tolist(), "rotate": [0, 1, 0, 0]},
                      {"frame": 10, "translate": (t0 + t_end_minus_start).tolist(), "rotate": [0, 1, 0, 80]}]},
            {"name": "front", "quad": {"origin": (quad_c - (r + u) * s / 2).tolist(),
                                       "edge_u": (r * s).tolist(), "edge_v": (u * s).tolist()}, "material": "green"},
            {"name": "away", "quad": {"origin": (away_c - (r + u) * s / 2).tolist(),
                                      "edge_u": (u * s).tolist(), "edge_v": (r * s).tolist()}, "material": "blue"},
            {"name": "tris", "mesh": "tri.obj", "material": "red"}],
        "render": {"spp": 16, "bounces": 0}}
    path = os.path.join(folder, "corner.json")
    with open(path, "w") as fj:
        json.dump(scene, fj, indent=1)
    return path, sphere_px


def centroid(weights):
    """(x, y) pixel-position centroid of a 2-D weight image (pixel centres at +0.5)."""
    ys, xs = np.mgrid[0:weights.shape[0], 0:weights.shape[1]]
    total = weights.sum()
    return (float((weights * (xs + 0.5)).sum() / total), float((weights * (ys + 0.5)).sum() / total)) if total > 0 else (-1, -1)


def check_corner(trc, out):
    path, (sx, sy) = corner_scene(out)
    t, m = render_both(trc, path, out, 16, 0, (W, H), frame=3)
    for name, img in (("trc", t), ("mitsuba", m)):
        white = np.minimum(img[:, :, 0], np.minimum(img[:, :, 1], img[:, :, 2]))
        cx, cy = centroid(white)
        check(abs(cx - sx) <= 1 and abs(cy - sy) <= 1,
              f"corner {name}: animated sphere at ({cx:.2f}, {cy:.2f}), expected ({sx}, {sy})")
        green = img[H // 2:, W // 2:, 1].sum()
        check(green > 1, f"corner {name}: front-facing green quad visible at bottom right (sum {green:.2f})")
        blue = img[H // 2:, :W // 2, 2].sum()
        check(blue < 1e-6, f"corner {name}: back-facing blue quad at bottom left is black (sum {blue:.2g})")
        red_ccw, red_cw = img[:H // 2, 30:39, 0].sum(), img[:H // 2, 40:, 0].sum()
        check(red_ccw > 1, f"corner {name}: counter-clockwise red triangle visible (sum {red_ccw:.2f})")
        check(red_cw < 1e-6, f"corner {name}: clockwise red triangle black (sum {red_cw:.2g})")
    for ch, label in ((0, "red"), (1, "green")):
        ratio = t[:, :, ch].sum() / max(m[:, :, ch].sum(), 1e-12)
        check(abs(ratio - 1) < 0.1, f"corner: {label} emitter power trc/mitsuba = {ratio:.3f} (within 10%)")


# ---------------------------------------------------------------- keys

def check_keys():
    keys = [{"frame": 0, "translate": [0, 0, 0], "rotate": [0, 1, 0, 0]},
            {"frame": 10, "translate": [1, 2, 3], "rotate": [0, 1, 0, 90], "scale": 3}]
    t, rot, s = ms.eval_transform(keys, 5)
    expect = ms.quat_matrix(ms.axis_angle_quat([0, 1, 0, 45]))
    check(np.allclose(t, [0.5, 1, 1.5]) and np.allclose(rot, expect) and abs(s - 2) < 1e-12,
          "keys: halfway = lerp translate/scale, slerp 45 deg")
    t, rot, s = ms.eval_transform(keys, 20)
    check(np.allclose(t, [1, 2, 3]) and s == 3, "keys: the last key holds after it")
    p = ms.apply_transform(ms.eval_transform(keys, -1), [1, 0, 0])
    check(np.allclose(p, [1, 0, 0]), "keys: the first key holds before it")
    eye, target, up = ms.eval_camera([{"frame": 0, "eye": [0, 0, 1], "target": [0, 0, 0]},
                                      {"frame": 4, "eye": [4, 0, 1], "target": [0, 0, 0], "up": [0, 0, 1]}], 1)
    check(np.allclose(eye, [1, 0, 1]) and np.allclose(up, [0, 0.75, 0.25]), "keys: camera lerps eye and up")


# ---------------------------------------------------------------- spot lights

def check_spot():
    """The converter's spot: to_world takes the origin to the keyed position and +Z to the keyed axis, target = direction."""
    mi = ms._mitsuba(ms.DEFAULT_VARIANT)
    keys = [{"frame": 0}, {"frame": 10, "translate": [1, 0, 0], "rotate": [0, 1, 0, 90]}]
    by_dir = ms.light_dict(mi, {"type": "spot", "position": [0, 2, 0], "intensity": [1, 2, 3], "direction": [1, -1, 0],
                                "beam_width": 5, "cutoff_angle": 30, "keys": keys}, 5)
    by_target = ms.light_dict(mi, {"type": "spot", "position": [0, 2, 0], "intensity": [1, 2, 3], "target": [2, 0, 0],
                                   "keys": keys}, 5)
    for name, d in (("direction", by_dir), ("target", by_target)):
        m = np.array(d["to_world"].matrix)
        # frame 5: translate (0.5, 0, 0), 45 degrees about y: (0, 2, 0) -> (0.5, 2, 0), (1, -1, 0)/sqrt 2 -> (0.5, -0.707, -0.5)
        check(d["type"] == "spot" and np.allclose(m[:3, 3], [0.5, 2, 0], atol=1e-6)
              and np.allclose(m[:3, 2], [0.5, -math.sqrt(0.5), -0.5], atol=1e-6),
              f"spot by {name}: to_world places the origin and turns +Z onto the keyed axis")
    check(by_dir["cutoff_angle"] == 30 and by_dir["beam_width"] == 5, "spot: the angles in degrees, as given")
    check(by_target["cutoff_angle"] == 20 and by_target["beam_width"] == 15, "spot: trc's defaults, Mitsuba's (20, 3/4 of it)")
    try:
        ms.check_supported({"lights": [{"type": "area"}]}, "x.json")
        check(False, "spot: an unknown light type is refused")
    except ms.InputError as e:
        check("lights[0].type" in str(e), f"spot: an unknown light type is refused ({e})")


# ---------------------------------------------------------------- errors

def run_tool(*args):
    return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True)


def check_errors(out):
    with open(os.path.join(ROOT, "scenes", "cornell-box.json")) as f:
        scene = json.load(f)
    scene["materials"]["red"] = {"type": "velvet"}
    bad = os.path.join(out, "unknown-material.json")
    with open(bad, "w") as f:
        json.dump(scene, f)
    p = run_tool(bad, "--out", os.path.join(out, "x.exr"))
    lines = p.stderr.strip().splitlines()
    check(p.returncode == 2 and len(lines) == 1 and bad in lines[0] and "materials.red" in lines[0]
          and "velvet" in lines[0], f"errors: unknown material type refused, exit 2, one line ({p.stderr.strip()!r})")
    check(not os.path.exists(os.path.join(out, "x.exr")), "errors: nothing written for a refused scene")
    scene["materials"]["red"] = {"type": "phong", "exponent": 0}
    with open(bad, "w") as f:
        json.dump(scene, f)
    p = run_tool(bad, "--out", os.path.join(out, "x.exr"))
    lines = p.stderr.strip().splitlines()
    check(p.returncode == 2 and len(lines) == 1 and "materials.red" in lines[0] and "exponent" in lines[0]
          and not os.path.exists(os.path.join(out, "x.exr")),
          f"errors: a Phong exponent of 0 refused, exit 2, one line, nothing written ({p.stderr.strip()!r})")
    phong = ms.material_bsdf({"type": "phong", "specular": [0.1, 0.2, 0.3]})
    check(phong == {"type": "twosided", "bsdf": {"type": "trcphong", "diffuse": [0.5, 0.5, 0.5],
                                                 "specular": [0.1, 0.2, 0.3], "exponent": 30.0}},
          f"phong: twosided trcphong with trc's defaults ({phong})")
    p = run_tool(os.path.join(out, "missing.json"))
    check(p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, f"errors: missing scene ({p.stderr.strip()!r})")
    p = run_tool(os.path.join(ROOT, "scenes", "cornell-box.json"), "--spp", "x")
    check(p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, f"errors: bad option ({p.stderr.strip()!r})")


def main():
    ap = ms._Parser(prog="test_mitsuba_scene.py")
    ap.add_argument("--trc", default=os.path.join(ROOT, "build", "release", "trc"),
                    help="trc executable (default: build/release/trc)")
    ap.add_argument("--out", default=os.path.join("out", "test-mitsuba-scene"),
                    help="scratch folder (default: out/test-mitsuba-scene)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    check_keys()
    check_spot()
    check_errors(args.out)
    check_cornell(args.trc, args.out)
    check_corner(args.trc, args.out)
    print(f"{len(FAILURES)} check(s) failed" if FAILURES else "all checks passed")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())

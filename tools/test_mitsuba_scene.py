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
  textures    the converter's bitmap textures against trc's lookup written again in NumPy
              (docs/algorithms.md §7.7) at 407 uv in and outside [0, 1], every wrap mode
              and filter, colour and scalar, sRGB and linear PNG decoding, a one-texel-high
              texture; a direct-lit render of textured quads (JSON quad, OBJ with vt) and a
              turned textured Phong sphere: the top-left quadrant red in both, trc and Mitsuba
              within 5% on 95% of 4x4 blocks (128 spp); bad texture entries (wrap [s, t] with s != t, a uv_transform,
              a missing or corrupt file): exit 2, one line; --xml writes the textures as
              EXR files and renders the same.
  emitters    textured emitters seen directly (a quad red at its uv origin in both, a turned
              sphere), trc and Mitsuba within 5% on 95% of 4x4 blocks at 1024 spp.
  emitters    an emitter mesh with vertex normals gets face_normals (trc emits by the
              geometric normal), a reflecting one keeps its normals.

Exit status: 0 all checks pass, 1 otherwise.
"""

import json
import math
import os
import shutil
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


# ---------------------------------------------------------------- textures

def trc_lookup(values, u, v, wrap, filt):
    """trc's texture lookup (docs/algorithms.md §7.7, core/image/texture.cpp), written again in NumPy: values
    (h, w, c) row 0 at the top, uv (0, 0) the top-left corner, wrap per axis, bilinear between texel centres."""
    h, w = values.shape[:2]

    def reduce(x):  # one period of the wrap mode, as trc's reduceCoordinate
        return {"repeat": x - np.floor(x), "mirror": x - 2 * np.floor(0.5 * x), "clamp": np.clip(x, 0, 1)}[wrap]

    def index(i, n):  # OpenGL 4.6 core, Coordinate Wrapping and Texel Selection; docs/algorithms.md §7.7
        if wrap == "repeat":
            return np.mod(i, n)
        if wrap == "mirror":
            m = np.mod(i, 2 * n)
            return np.where(m < n, m, 2 * n - 1 - m)
        return np.clip(i, 0, n - 1)

    x, y = reduce(u) * w, reduce(v) * h
    if filt == "nearest":
        return values[index(np.floor(y).astype(int), h), index(np.floor(x).astype(int), w)]
    x, y = x - 0.5, y - 0.5
    i, j = np.floor(x).astype(int), np.floor(y).astype(int)
    a, b = (x - i)[:, None], (y - j)[:, None]
    i0, i1, j0, j1 = index(i, w), index(i + 1, w), index(j, h), index(j + 1, h)
    top = values[j0, i0] + a * (values[j0, i1] - values[j0, i0])
    bottom = values[j1, i0] + a * (values[j1, i1] - values[j1, i0])
    return top + b * (bottom - top)


def mitsuba_lookup(mi, texture_dict, u, v, channels):
    """The Mitsuba texture's values (n, channels) at uv."""
    import drjit as dr
    tex = mi.load_dict(texture_dict)
    si = dr.zeros(mi.SurfaceInteraction3f, len(u))
    si.uv = mi.Point2f(u.astype(np.float32), v.astype(np.float32))
    out = tex.eval(si) if channels == 3 else tex.eval_1(si)
    return np.array(out).reshape(channels, -1).T


def write_png(path, pixels):
    """An 8-bit PNG of uint8 pixels (h, w, c), through Mitsuba's own writer."""
    import mitsuba as mi
    mi.Bitmap(np.ascontiguousarray(pixels, dtype=np.uint8)).write(path)


def check_texture_lookups(out):
    """The converter's bitmap textures read what trc reads at every uv, for each wrap mode and filter."""
    mi = ms._mitsuba(ms.DEFAULT_VARIANT)
    rng = np.random.default_rng(7)
    pixels = rng.integers(0, 256, size=(3, 5, 3), dtype=np.uint8)  # 5 wide, 3 high: rows and columns differ
    png = os.path.join(out, "lookup.png")
    write_png(png, pixels)
    srgb = ms.texture_values(png, "srgb")
    expect = np.where(pixels / 255.0 <= 0.04045, pixels / 255.0 / 12.92, ((pixels / 255.0 + 0.055) / 1.055) ** 2.4)
    check(np.allclose(srgb, expect, rtol=1e-12) and np.allclose(ms.texture_values(png, "linear"), pixels / 255.0),
          "textures: an 8-bit PNG decodes as trc's value / 255, sRGB-decoded or linear, row 0 on top")
    u = np.concatenate([rng.uniform(-2.3, 3.1, 400), (np.arange(5) + 0.5) / 5, [0.0, 1.0]])
    v = np.concatenate([rng.uniform(-2.3, 3.1, 400), (np.arange(5) % 3 + 0.5) / 3, [0.0, 1.0]])
    reader = ms.TextureReader(mi, out, "lookup")
    for wrap in ms.WRAPS:
        for filt in ms.FILTERS:
            entry = {"texture": "lookup.png", "wrap": wrap, "filter": filt, "scale": [0.5, 1.0, 2.0]}
            colour = reader.read("albedo", entry, True)
            got = mitsuba_lookup(mi, colour.scaled(1.0), u, v, 3)
            want = trc_lookup(srgb * [0.5, 1.0, 2.0], u, v, wrap, filt)
            err = float(np.max(np.abs(got - want)))
            check(err < 2e-5, f"textures: {wrap}/{filt} colour lookups equal trc's at 407 uv (max difference {err:.2g})")
            scalar = reader.read("alpha", dict(entry, scale=0.5), False)
            got = mitsuba_lookup(mi, scalar.scaled(1.0, minimum=1e-4), u, v, 1)
            want = np.maximum(trc_lookup(ms.texture_values(png, "linear")[:, :, :1] * 0.5, u, v, wrap, filt), 1e-4)
            err = float(np.max(np.abs(got - want)))
            check(err < 2e-5, f"textures: {wrap}/{filt} scalar (red channel) lookups equal trc's (max difference {err:.2g})")
    # A texture one texel wide or high, which Mitsuba would pad, reads its texel everywhere.
    write_png(os.path.join(out, "thin.png"), pixels[:1])
    thin = reader.read("albedo", {"texture": "thin.png", "encoding": "linear"}, True)
    got = mitsuba_lookup(mi, thin.scaled(1.0), u, v, 3)
    err = float(np.max(np.abs(got - trc_lookup(pixels[:1] / 255.0, u, v, "repeat", "bilinear"))))
    check(err < 2e-5, f"textures: a 5x1 texture reads as trc's (max difference {err:.2g})")


def orientation_scene(folder):
    """A direct-lit scene of textured diffuse surfaces whose texture has a different colour in each quadrant: a
    quad facing the camera, an OBJ quad with texture coordinates (GGX) beside it, and a turned Phong sphere whose
    colours and exponent are textures."""
    quadrants = np.zeros((8, 8, 3), np.uint8)
    quadrants[:4, :4], quadrants[:4, 4:], quadrants[4:, :4], quadrants[4:, 4:] = (230, 30, 30), (30, 230, 30), (30, 30, 230), (230, 230, 230)
    write_png(os.path.join(folder, "quadrants.png"), quadrants)
    with open(os.path.join(folder, "uvquad.obj"), "w") as f:  # OBJ's v up: (0, 1) at the top-left corner
        f.write("v -0.4 -0.4 0\nv 0.4 -0.4 0\nv 0.4 0.4 0\nv -0.4 0.4 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n")
    tex = {"texture": "quadrants.png", "filter": "nearest"}
    scene = {"camera": {"resolution": [48, 32], "fov": 60, "keys": [{"eye": [0, 0, 2.2], "target": [0, 0, 0]}]},
             "materials": {"q": {"type": "diffuse", "albedo": tex},
                           "p": {"type": "phong", "diffuse": dict(tex, scale=[0.6, 0.6, 0.6]), "specular": dict(tex, encoding="linear", scale=0.4),
                                 "exponent": {"texture": "quadrants.png", "scale": 60, "filter": "nearest"}},
                           "g": {"type": "ggx", "diffuse": dict(tex, wrap="mirror"), "specular": [0.2, 0.2, 0.2],
                                 "alpha": {"texture": "quadrants.png", "scale": 0.5, "wrap": "clamp"}}},
             "objects": [{"name": "quad", "quad": {"origin": [-1.25, 0.4, 0], "edge_u": [0.8, 0, 0], "edge_v": [0, -0.8, 0]},
                          "material": "q"},
                         {"name": "obj", "mesh": "uvquad.obj", "material": "g"},
                         {"name": "ball", "sphere": {"radius": 0.35}, "material": "p",
                          "keys": [{"frame": 0, "translate": [0.85, 0, 0], "rotate": [1, 0.3, 0, 100]}]}],
             "lights": [{"type": "point", "position": [0, 0, 2.0], "intensity": [3, 3, 3]}],
             "render": {"spp": 16, "bounces": 0}}
    path = os.path.join(folder, "orientation.json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    return path


def check_texture_orientation(trc, out):
    """Textures land where trc puts them in both renderers: the quads' top-left quadrant red, and trc and Mitsuba
    agree block by block, the turned sphere included."""
    # 128 spp: at 16 the blocks on the nearest-filtered quadrant edges and silhouettes differ by the pixel jitter alone
    # (87.9% within 5%); at 128, 100%.
    t, m = render_both(trc, orientation_scene(out), out, 128, 0, (48, 32))
    for name, img in (("trc", t), ("mitsuba", m)):
        for label, (y, x) in (("quad", (12, 4)), ("OBJ quad", (12, 20))):
            px = img[y, x]
            check(px[0] > 3 * px[1] and px[0] > 3 * px[2], f"textures {name}: the {label}'s top-left quadrant is red {px.round(3)}")
    bt, bm = t.reshape(8, 4, 12, 4, 3).mean(axis=(1, 3)), m.reshape(8, 4, 12, 4, 3).mean(axis=(1, 3))
    lit = bt > 0.02
    rel = np.abs(bt - bm)[lit] / bt[lit]
    check(float(np.mean(rel < 0.05)) >= 0.95,
          f"textures: {100 * np.mean(rel < 0.05):.1f}% of 4x4 block channels within 5% (trc vs Mitsuba, target 95%)")
    # The sphere's blocks (pixels 8..23 down, 32..47 across) above 0.005: every one within 5% (measured: 2.4% at most;
    # with the plugin's exponent texture replaced by its constant 30, 12.3%).
    ball = np.zeros_like(lit)
    ball[2:6, 8:] = True
    seen = ball & (bt > 0.005)
    worst = float(np.max(np.abs(bt - bm)[seen] / bt[seen]))
    check(worst <= 0.05, f"textures: the turned Phong sphere's blocks within {100 * worst:.1f}% (target 5%)")


def check_texture_xml(out):
    """--xml writes the in-memory bitmaps as EXR files beside the XML, which renders the same image."""
    mi = ms._mitsuba(ms.DEFAULT_VARIANT)
    xml = os.path.join(out, "orientation.xml")
    shutil.rmtree(os.path.join(out, "orientation-meshes"), ignore_errors=True)  # count only this run's textures
    _, scene, _ = ms.load_frame(orientation_scene(out), spp=4, resolution=(48, 32), xml=xml)
    a = ms.render_loaded(mi, scene, 4, 1)[0]
    b = ms.render_loaded(mi, mi.load_file(xml), 4, 1)[0]
    err = float(np.max(np.abs(a - b) / (np.abs(a) + 1e-3)))
    files = sorted(f for f in os.listdir(os.path.join(out, "orientation-meshes")) if f.endswith(".exr"))
    check(err < 1e-3 and len(files) == 6, f"textures: --xml writes {len(files)} EXR textures and renders the same (max difference {err:.2g})")


def check_emitter_normals(out):
    """An emitter mesh with vertex normals goes to Mitsuba with face normals: trc emits by the geometric normal, Mitsuba's
    area emitter would use the vertex normals (a smooth tessellated sphere lamp was 0.3% dimmer there, 15 standard errors
    in textured-orbit.gltf's mean); a reflecting mesh keeps its normals."""
    mi = ms._mitsuba(ms.DEFAULT_VARIANT)
    path = os.path.join(out, "smooth.obj")
    with open(path, "w") as f:
        f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0.1 0 1\nvn 0 0.1 1\nvn 0 0 1\nf 1//1 2//2 3//3\n")
    obj, xf = {"name": "lamp", "mesh": "smooth.obj"}, ms.eval_transform([], 0)
    lamp = ms.object_shape(mi, obj, {"type": "emitter", "radiance": [1, 1, 1]}, xf, out, out, 0, None)
    wall = ms.object_shape(mi, obj, {"type": "diffuse"}, xf, out, out, 1, None)
    check(lamp["face_normals"] and not wall["face_normals"],
          f"emitters: an emitter mesh gets face_normals, a diffuse one keeps its vertex normals ({lamp['face_normals']}, {wall['face_normals']})")


def check_texture_emitters(trc, out):
    """Textured emitters seen directly (nothing else in the scene, so no light-selection noise): a quad whose uv origin
    quadrant is red in both, and a turned sphere; trc and Mitsuba within 5% on 95% of 4x4 block channels."""
    orientation_scene(out)  # writes quadrants.png
    lamp = {"type": "emitter", "radiance": {"texture": "quadrants.png", "filter": "nearest", "scale": [2, 2, 2]}}
    scene = {"camera": {"resolution": [48, 32], "fov": 60, "keys": [{"eye": [0, 0, 2.2], "target": [0, 0, 0]}]},
             "materials": {"lamp": lamp},
             "objects": [{"name": "quad", "quad": {"origin": [-1.0, -0.4, 0], "edge_u": [0.8, 0, 0], "edge_v": [0, 0.8, 0]},
                          "material": "lamp"},
                         {"name": "ball", "sphere": {"radius": 0.4}, "material": "lamp",
                          "keys": [{"frame": 0, "translate": [0.6, 0, 0], "rotate": [1, 0.3, 0, 100]}]}],
             "render": {"spp": 16, "bounces": 0}}
    path = os.path.join(out, "emitters.json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    # 1024 spp: the blocks on the emitters' silhouettes and texel edges differ by the pixel jitter alone (64 spp: 73.8%
    # within 5%, 256: 95.1%, 1024: 100%).
    t, m = render_both(trc, path, out, 1024, 0, (48, 32))
    for name, img in (("trc", t), ("mitsuba", m)):
        px = img[20, 10]  # the quad's bottom-left quadrant: its uv origin (0, 0), the image's red top-left
        check(px[0] > 3 * px[1] and px[0] > 3 * px[2], f"textures {name}: a textured emitter quad is red at its uv origin {px.round(3)}")
    bt, bm = t.reshape(8, 4, 12, 4, 3).mean(axis=(1, 3)), m.reshape(8, 4, 12, 4, 3).mean(axis=(1, 3))
    lit = bt > 0.05
    near = np.abs(bt - bm)[lit] / bt[lit] < 0.05
    check(float(np.mean(near)) >= 0.95, f"textures: textured emitters, {100 * np.mean(near):.1f}% of 4x4 block channels within 5% (target 95%)")


def check_texture_errors(out):
    """Bad texture entries: exit status 2, one line naming the scene, key and file, nothing written."""
    scene = json.load(open(orientation_scene(out)))
    with open(os.path.join(out, "corrupt.png"), "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\nnot really")
    cases = {"wrap [repeat, clamp]": (dict(scene["materials"]["q"]["albedo"], wrap=["repeat", "clamp"]), "materials.q.albedo.wrap"),
             "uv_transform": (dict(scene["materials"]["q"]["albedo"], uv_transform=[[0, 1, 0], [-1, 0, 1]]), "materials.q.albedo.uv_transform"),
             "missing file": ({"texture": "nope.png"}, "nope.png"),
             "corrupt file": ({"texture": "corrupt.png"}, "corrupt.png")}
    for label, (entry, needle) in cases.items():
        bad = dict(scene, materials=dict(scene["materials"], q={"type": "diffuse", "albedo": entry}))
        path = os.path.join(out, "bad-texture.json")
        with open(path, "w") as f:
            json.dump(bad, f)
        p = run_tool(path, "--out", os.path.join(out, "x.exr"), "--spp", "1")
        lines = p.stderr.strip().splitlines()
        check(p.returncode == 2 and len(lines) == 1 and needle in lines[0] and "materials.q.albedo" in lines[0]
              and not os.path.exists(os.path.join(out, "x.exr")), f"errors: texture {label}: exit 2, one line ({p.stderr.strip()!r})")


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
    check_texture_lookups(args.out)
    check_texture_orientation(args.trc, args.out)
    check_texture_emitters(args.trc, args.out)
    check_texture_errors(args.out)
    check_texture_xml(args.out)
    check_emitter_normals(args.out)
    print(f"{len(FAILURES)} check(s) failed" if FAILURES else "all checks passed")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Convert one frame of a trc scene to a Mitsuba 3 scene and render it.

    tools/mitsuba_scene.py SCENE.json [--frame F] [--spp N] [--bounces B]
        [--resolution WxH] [--out FILE.exr] [--seed S] [--variant V] [--xml FILE.xml]

Options and defaults:
  --frame F         frame to convert (default: 0); object, light and camera keys
                    are evaluated there exactly as trc does (lerp, slerp along the
                    shortest arc, nearest key holds outside the keys)
  --spp N           samples per pixel (default: the scene's render.spp, else 16)
  --bounces B       indirect bounces, trc's meaning; Mitsuba max_depth = B + 2
                    (default: the scene's render.bounces, else 3)
  --resolution WxH  image size (default: the scene's camera.resolution, else 256x256)
  --out FILE.exr    float32 RGB EXR to write (default: out/mitsuba/<scene>_frame_NNNN.exr)
  --seed S          Mitsuba sampler seed (default: 0)
  --variant V       Mitsuba variant (default: llvm_ad_rgb)
  --xml FILE.xml    also write the scene as Mitsuba XML (meshes as PLY files and textures
                    as float EXR files in FILE-meshes/ next to it; Phong is <bsdf
                    type="trcphong">, so loading it needs tools/mitsuba_phong.py's
                    register() first) (default: none)

The mapping (see tools/README.md):
  diffuse  -> twosided diffuse(albedo)
  ggx      -> twosided blendbsdf(weight w) of diffuse(diffuse/(1-w)) and
              roughconductor(ggx, alpha, material none = Fresnel 1,
              specular_reflectance specular/w), w = lum(specular)/(lum(diffuse)+lum(specular)),
              so (1-w)*diffuse/(1-w)/pi + w*specular/w*GGX is exactly trc's BRDF
              (a single diffuse or roughconductor when one part is zero)
  emitter  -> area emitter with a black BSDF (trc emitters reflect nothing); Mitsuba
              emits on the side of the shape normal, as trc does; an emitter mesh gets
              face_normals (trc emits by the geometric normal, Mitsuba would use vertex normals)
  phong    -> twosided trcphong(diffuse, specular, exponent): trc's modified Phong as a
              Python BSDF plugin (tools/mitsuba_phong.py; Mitsuba 3 has no Phong); any of
              the three may be a texture
  textures -> a texture entry {"texture": FILE, "scale", "encoding", "wrap", "filter"}
              (docs/scene-format.md, "Textures") becomes an in-memory bitmap with raw
              true: the file's values made linear here as trc makes them (PNG/JPEG
              value / (2^n - 1), sRGB-decoded unless "encoding" is linear; EXR as
              stored), times "scale" and the blend's 1/(1-w) or 1/w, filter_type
              bilinear/nearest, wrap_mode repeat/clamp/mirror (one mode for both axes in
              Mitsuba: "wrap" [s, t] with s != t is refused); GGX's alpha and a scalar
              parameter read the red channel as one-channel bitmaps. Mitsuba's bitmap has
              trc's conventions: uv (0, 0) at the image's top-left, texel centres at
              ((x + 0.5)/w, (y + 0.5)/h), OpenGL's mirrored repeat; PLY texture
              coordinates are taken as they are, so trc's (v down) go in unchanged
              (tools/README.md, "Textures"); textured phong parameters go to the
              trcphong plugin as such bitmaps, evaluated per point
  normal_map -> Mitsuba's normalmap around the BSDF, its texels (2c - 1)(scale, scale, 1) re-encoded
              (Mitsuba frames the texel's normal by dp/du, as trc does)
  cutout   -> Mitsuba's mask around the BSDF, opacity 1 where factor x alpha reaches the cutoff
              (nearest texels: exact against trc's nearest filter); refused on an emitter
  spheres  -> analytic sphere (world centre and radius; with a rotation, to_world, so
              that its uv turn with it as trc's do); quads and OBJ meshes ->
              world-space triangle meshes (PLY) with trc's fan triangulation, trc's
              zero-area skipping, OBJ normals or trc's area-weighted smooth normals,
              texture coordinates (OBJ's v flipped to trc's 1 - v, a quad's (0,0) to (1,1))
  point    -> point emitter with the same intensity
  spot     -> spot emitter with the same intensity, cutoff_angle and beam_width (degrees),
              to_world = look_at(position, position + direction): the same falloff
  camera   -> perspective, fov_axis x, look_at(eye, target, up); box rfilter,
              float32 RGB hdrfilm; path integrator with max_depth = B + 2

Exit status: 0 success, 2 bad input or usage (one error line), 1 internal error.
"""

import argparse
import json
import math
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mitsuba_phong  # noqa: E402

PROG = "mitsuba_scene.py"
DEFAULT_VARIANT = "llvm_ad_rgb"


class InputError(Exception):
    """Bad input: reported as one error line with exit status 2."""


# ---------------------------------------------------------------- scene file

def load_scene(path):
    """Read and parse a trc scene JSON file, raising InputError on failure."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: cannot open scene file")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: invalid JSON at line {e.lineno} column {e.colno}: {e.msg}")
    except OSError as e:
        raise InputError(f"{path}: cannot read scene file: {e.strerror}")


def scene_defaults(scene):
    """(spp, bounces, (width, height)) from the scene's render and camera blocks."""
    render = scene.get("render", {})
    res = scene.get("camera", {}).get("resolution", [256, 256])
    return int(render.get("spp", 16)), int(render.get("bounces", 3)), (int(res[0]), int(res[1]))


def check_supported(scene, path):
    """Refuse what has no exact Mitsuba 3 twin (MTL-material meshes, unknown types)."""
    for name, mat in scene.get("materials", {}).items():
        kind = mat.get("type")
        if kind not in ("diffuse", "ggx", "phong", "emitter"):
            raise InputError(f"{path}: materials.{name}.type: unknown material type {kind!r}")
        textured = [key for key, v in mat.items() if isinstance(v, dict)]
        for key in textured:
            check_texture_entry(mat[key], f"{path}: materials.{name}.{key}", extra=("cutoff",) if key == "cutout" else ())
        if "cutout" in mat and kind == "emitter":  # Mitsuba's mask hides a surface, not its area emitter
            raise InputError(f"{path}: materials.{name}.cutout: a cut-out emitter has no Mitsuba 3 twin")
        if kind == "phong":  # a textured parameter's values are checked as they are read (texture_values)
            constant = {k: v for k, v in (("diffuse", [0.5] * 3), ("specular", [0.2] * 3), ("exponent", 30.0))}
            constant.update({k: mat[k] for k in constant if k in mat and k not in textured})
            problem = mitsuba_phong.parameter_problem(constant["diffuse"], constant["specular"], constant["exponent"])
            if problem:
                raise InputError(f"{path}: materials.{name}: {problem}")
    for i, obj in enumerate(scene.get("objects", [])):
        if "material" not in obj:
            raise InputError(f"{path}: objects[{i}]: a mesh without \"material\" (MTL materials) "
                             "is not supported by the converter")
        if obj["material"] not in scene.get("materials", {}):
            raise InputError(f"{path}: objects[{i}].material: undefined material {obj['material']!r}")
    for i, light in enumerate(scene.get("lights", [])):
        if light.get("type") not in ("point", "spot"):
            raise InputError(f"{path}: lights[{i}].type: unknown light type {light.get('type')!r}")


# ---------------------------------------------------------------- animation

def axis_angle_quat(rotate):
    """Unit quaternion (w, x, y, z) for [ax, ay, az, degrees]."""
    axis = np.asarray(rotate[:3], dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    half = 0.5 * math.radians(rotate[3])
    return np.concatenate([[math.cos(half)], math.sin(half) * axis])


def slerp(a, b, t):
    """Eigen's Quaternion::slerp: shortest arc, linear when nearly equal."""
    d = float(np.dot(a, b))
    abs_d = abs(d)
    if abs_d >= 1.0 - 1e-7:
        s0, s1 = 1.0 - t, t
    else:
        theta = math.acos(abs_d)
        sin_theta = math.sin(theta)
        s0 = math.sin((1.0 - t) * theta) / sin_theta
        s1 = math.sin(t * theta) / sin_theta
    if d < 0.0:
        s1 = -s1
    q = s0 * a + s1 * b
    return q / np.linalg.norm(q)


def quat_matrix(q):
    """3x3 rotation matrix of the unit quaternion (w, x, y, z)."""
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def key_span(frames, t):
    """(i0, i1, alpha) of trc's findSpan: nearest key holds outside the keys."""
    if t <= frames[0]:
        return 0, 0, 0.0
    if t >= frames[-1]:
        return len(frames) - 1, len(frames) - 1, 0.0
    i1 = next(i for i, f in enumerate(frames) if f > t)
    return i1 - 1, i1, (t - frames[i1 - 1]) / (frames[i1] - frames[i1 - 1])


def eval_transform(keys, t):
    """(translate, rotation matrix, scale) of transform keys at frame t."""
    if not keys:
        return np.zeros(3), np.eye(3), 1.0
    keys = sorted(keys, key=lambda k: k["frame"])
    i0, i1, alpha = key_span([k["frame"] for k in keys], t)

    def parts(k):
        q = axis_angle_quat(k["rotate"]) if "rotate" in k else np.array([1.0, 0, 0, 0])
        return np.asarray(k.get("translate", [0, 0, 0]), np.float64), q, float(k.get("scale", 1.0))

    ta, qa, sa = parts(keys[i0])
    if alpha == 0.0:
        return ta, quat_matrix(qa), sa
    tb, qb, sb = parts(keys[i1])
    return ta + alpha * (tb - ta), quat_matrix(slerp(qa, qb, alpha)), sa + alpha * (sb - sa)


def apply_transform(xf, points):
    """World = T * R * S * model for an (n, 3) array (or one point)."""
    translate, rot, scale = xf
    return (scale * np.asarray(points, np.float64)) @ rot.T + translate


def eval_camera(keys, t):
    """(eye, target, up) of camera keys at frame t (linear, nearest key holds)."""
    keys = sorted(keys, key=lambda k: k.get("frame", 0))
    i0, i1, alpha = key_span([k.get("frame", 0) for k in keys], t)

    def vec(k, name):
        return np.asarray(k.get(name, [0, 1, 0]), np.float64)

    a, b = keys[i0], keys[i1]
    return tuple(vec(a, n) + alpha * (vec(b, n) - vec(a, n)) for n in ("eye", "target", "up"))


# ---------------------------------------------------------------- geometry

def parse_obj(path):
    """(positions (n,3), normals (m,3), texcoords (k,2), faces [[(vi, ti, ni), ...]]) of an OBJ, 0-based, -1 if none."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: cannot open OBJ file")
    positions, normals, texcoords, faces = [], [], [], []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                positions.append([float(x) for x in parts[1:4]])
            elif parts[0] == "vn":
                normals.append([float(x) for x in parts[1:4]])
            elif parts[0] == "vt":
                texcoords.append([float(x) for x in (parts[1:3] + ["0"])[:2]])
            elif parts[0] == "f":
                faces.append([_obj_index(tok, len(positions), len(texcoords), len(normals)) for tok in parts[1:]])
    return (np.asarray(positions, np.float64).reshape(-1, 3), np.asarray(normals, np.float64).reshape(-1, 3),
            np.asarray(texcoords, np.float64).reshape(-1, 2), faces)


def _obj_index(token, nv, nt, nn):
    """(vertex, texture coordinate, normal index) of one OBJ face token, 0-based, -1 if absent; negative = relative."""
    fields = token.split("/") + ["", ""]

    def index(text, n):
        if not text:
            return -1
        i = int(text)
        return i - 1 if i > 0 else n + i

    return index(fields[0], nv), index(fields[1], nt), index(fields[2], nn)


def obj_mesh(path, smooth):
    """Model-space (positions, normals or None, uvs or None, triangles) exactly as trc builds them; uvs in trc's
    convention (v down: OBJ's 1 - v, core/scene/obj_loader.cpp)."""
    pos, nrm, tex, faces = parse_obj(path)
    vertex_of, out_pos, out_nrm, out_uv, tris = {}, [], [], [], []

    def vertex(idx):
        if idx not in vertex_of:
            vertex_of[idx] = len(out_pos)
            out_pos.append(pos[idx[0]])
            out_nrm.append(nrm[idx[2]] if idx[2] >= 0 else np.zeros(3))
            out_uv.append([tex[idx[1]][0], 1.0 - tex[idx[1]][1]] if idx[1] >= 0 else [0.0, 0.0])
        return vertex_of[idx]

    any_normal = any(ni >= 0 for face in faces for _, _, ni in face)
    all_normal = all(ni >= 0 for face in faces for _, _, ni in face)
    if any_normal and not all_normal:
        raise InputError(f"{path}: OBJ with normals on only some faces is not supported by the converter")
    any_uv = any(ti >= 0 for face in faces for _, ti, _ in face)
    for face in faces:
        v = [vertex(idx) for idx in face]
        for k in range(1, len(v) - 1):
            tri = (v[0], v[k], v[k + 1])
            p0, p1, p2 = (out_pos[i] for i in tri)
            area = 0.5 * np.linalg.norm(np.cross(p1 - p0, p2 - p0))
            if area > 0.0 and math.isfinite(area):
                tris.append(tri)
    if not tris:
        raise InputError(f"{path}: OBJ has no triangles")
    positions, triangles = np.asarray(out_pos), np.asarray(tris, np.int64)
    normals = np.asarray(out_nrm) if any_normal else None
    if normals is None and smooth:
        normals = smooth_normals(positions, triangles)
    return positions, normals, (np.asarray(out_uv) if any_uv else None), triangles


def smooth_normals(positions, triangles):
    """trc's area-weighted vertex normals: sum of unnormalized face cross products."""
    p0, p1, p2 = (positions[triangles[:, k]] for k in range(3))
    face = np.cross(p1 - p0, p2 - p0)
    acc = np.zeros_like(positions)
    for k in range(3):
        np.add.at(acc, triangles[:, k], face)
    length = np.linalg.norm(acc, axis=1, keepdims=True)
    return np.where(length > 0, acc / np.where(length > 0, length, 1), 0.0)


def quad_mesh(quad):
    """(positions, None, uvs, triangles) of trc's quad: (o, o+u, o+u+v), (o, o+u+v, o+v), uv (0,0) at o, (1,1) at
    o+u+v (docs/algorithms.md §7.8)."""
    o = np.asarray(quad.get("origin", [0, 0, 0]), np.float64)
    u = np.asarray(quad["edge_u"], np.float64)
    v = np.asarray(quad["edge_v"], np.float64)
    return (np.array([o, o + u, o + u + v, o + v]), None, np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]),
            np.array([[0, 1, 2], [0, 2, 3]]))


def write_ply(path, positions, normals, triangles, uvs=None):
    """Binary little-endian PLY with float32 positions (normals, texture coordinates u, v) and int32 faces. Mitsuba's
    PLY loader takes u, v as they are (its flip_tex_coords defaults to false there, true only for OBJ files)."""
    columns = [positions] + [a for a in (normals, uvs) if a is not None]
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {len(positions)}",
              "property float x", "property float y", "property float z"]
    if normals is not None:
        header += ["property float nx", "property float ny", "property float nz"]
    if uvs is not None:
        header += ["property float u", "property float v"]
    header += [f"element face {len(triangles)}", "property list uchar int vertex_indices", "end_header"]
    verts = np.hstack(columns)
    faces = np.empty(len(triangles), dtype=[("n", "u1"), ("i", "<i4", 3)])
    faces["n"], faces["i"] = 3, triangles
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode("ascii"))
        f.write(np.ascontiguousarray(verts, dtype="<f4").tobytes())
        f.write(faces.tobytes())


# ---------------------------------------------------------------- materials

def luminance(c):
    """Rec. 709 luminance, the weights trc uses."""
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]


def srgb(color):
    """An unbounded linear RGB texture (Mitsuba rejects reflectances > 1 otherwise)."""
    return {"type": "srgb", "color": [float(x) for x in color], "unbounded": True}


def diffuse_bsdf(albedo):
    return {"type": "diffuse", "reflectance": albedo if isinstance(albedo, dict) else srgb(albedo)}


def ggx_bsdf(alpha, specular):
    return {"type": "roughconductor", "distribution": "ggx", "alpha": alpha if isinstance(alpha, dict) else float(alpha),
            "material": "none", "specular_reflectance": specular if isinstance(specular, dict) else srgb(specular)}


class _Constant:
    """A parameter without a texture: its value (a colour, or a scalar's one number) everywhere."""

    def __init__(self, value):
        self.value = np.asarray(value, np.float64)

    def mean(self):
        return self.value

    def peak(self):
        return float(np.max(self.value))

    def scaled(self, k):
        return self.value * k


def material_bsdf(mat, textures=None):
    """Mitsuba BSDF dict equal to trc's BRDF (two-sided; emitters are black); textures (a TextureReader) reads the
    material's texture entries."""
    kind = mat["type"]

    def param(key, default, colour=True):
        v = mat.get(key, default)
        if isinstance(v, dict):
            return textures.read(key, v, colour)
        return _Constant(v if colour or not isinstance(v, (int, float)) else [v])

    if kind == "emitter":
        return diffuse_bsdf([0.0, 0.0, 0.0])
    if kind == "diffuse":
        return {"type": "twosided", "bsdf": diffuse_bsdf(param("albedo", [0.5] * 3).scaled(1.0))}
    if kind == "phong":  # trc's defaults (brdf/material_table.cpp); textures as bitmaps the plugin evaluates per point
        def colour(key, default):
            p = param(key, default)
            return [float(x) for x in p.value] if isinstance(p, _Constant) else p.scaled(1.0)

        e = param("exponent", 30.0, colour=False)
        return {"type": "twosided", "bsdf": {"type": mitsuba_phong.NAME, "diffuse": colour("diffuse", [0.5] * 3),
                                             "specular": colour("specular", [0.2] * 3),
                                             "exponent": float(e.value[0]) if isinstance(e, _Constant) else e.scaled(1.0, minimum=1e-4)}}
    d, s = param("diffuse", [0.0] * 3), param("specular", [1.0] * 3)
    alpha = param("alpha", 0.1, colour=False)
    alpha = float(alpha.value[0]) if isinstance(alpha, _Constant) else alpha.scaled(1.0, minimum=1e-4)
    # The lobe weight from the mean colours: any w in (0, 1) gives the same BSDF (only the lobe sampling changes).
    ld, ls = luminance(d.mean()), luminance(s.mean())
    if s.peak() <= 0.0:
        inner = diffuse_bsdf(d.scaled(1.0))
    elif d.peak() <= 0.0:
        inner = ggx_bsdf(alpha, s.scaled(1.0))
    else:
        w = ls / (ld + ls)  # blendbsdf: (1 - w) * bsdf_0 + w * bsdf_1
        inner = {"type": "blendbsdf", "weight": w,
                 "bsdf_0": diffuse_bsdf(d.scaled(1.0 / (1.0 - w))), "bsdf_1": ggx_bsdf(alpha, s.scaled(1.0 / w))}
    return {"type": "twosided", "bsdf": inner}


# ---------------------------------------------------------------- textures

WRAPS = ("repeat", "clamp", "mirror")  # trc's names (core/scene/texture_library.cpp) are Mitsuba's wrap_mode names
FILTERS = {"bilinear": "bilinear", "nearest": "nearest"}  # trc's filter -> Mitsuba's filter_type


def check_texture_entry(entry, where, extra=()):
    """Refuse a texture entry trc would refuse or Mitsuba's bitmap cannot hold (one wrap mode for both axes)."""
    if "uv_transform" in entry:
        raise InputError(f"{where}.uv_transform: a texture transform of its own has no Mitsuba twin here (trc export writes one that every "
                         "texture of a material shares into its meshes' vt instead)")
    unknown = sorted(set(entry) - {"texture", "scale", "encoding", "wrap", "filter", *extra})
    if unknown:
        raise InputError(f"{where}.{unknown[0]}: unknown key")
    if not isinstance(entry.get("texture"), str) or not entry["texture"]:
        raise InputError(f"{where}.texture: expected a file name")
    if entry["texture"].startswith("#"):
        raise InputError(f"{where}.texture: {entry['texture']!r} is a loader's key, not a file (export the scene with trc export)")
    wrap = entry.get("wrap", "repeat")
    modes = wrap if isinstance(wrap, list) else [wrap, wrap]
    if len(modes) != 2 or any(m not in WRAPS for m in modes):
        raise InputError(f"{where}.wrap: expected one of {', '.join(WRAPS)} or two of them [s, t] (got {wrap!r})")
    if modes[0] != modes[1]:
        raise InputError(f"{where}.wrap: [{modes[0]}, {modes[1]}]: Mitsuba 3's bitmap has one wrap mode for both axes, "
                         "so a texture wrapped differently along u and v has no Mitsuba twin")
    if entry.get("filter", "bilinear") not in FILTERS:
        raise InputError(f"{where}.filter: expected bilinear or nearest (got {entry.get('filter')!r})")
    encoding = entry.get("encoding")
    if encoding not in (None, "srgb", "linear"):
        raise InputError(f"{where}.encoding: expected srgb or linear (got {encoding!r})")
    if encoding == "srgb" and entry["texture"].lower().endswith(".exr"):
        raise InputError(f"{where}.encoding: an OpenEXR texture holds linear values: \"srgb\" does not apply")


def srgb_to_linear(c):
    """IEC 61966-2-1 sRGB decoding, as trc's srgbToLinear (core/image/texture.cpp, docs/algorithms.md §7.7)."""
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def texture_values(path, encoding, alpha=False):
    """float64 (h, w, 3) linear values of an image file as trc's loadTexture makes them (core/image/texture.cpp):
    PNG/JPEG stored value / (2^n - 1), sRGB-decoded unless encoding is linear, grey as r = g = b, alpha dropped;
    OpenEXR's floats as they are. Row 0 is the image's top row. InputError (one line) when it cannot be read."""
    import mitsuba as mi
    if not os.path.isfile(path):
        raise InputError(f"{path}: cannot open image file (missing or not a file)")
    try:
        bitmap = mi.Bitmap(path)
    except Exception as e:  # Mitsuba's loaders raise RuntimeError with their own (possibly multi-line) text
        raise InputError(f"{path}: cannot read image ({' '.join(str(e).split())})")
    raw = np.array(bitmap, copy=True)
    if raw.ndim == 2:
        raw = raw[:, :, None]
    channels = {"Y": 1, "YA": 1, "RGB": 3, "RGBA": 3}.get(str(bitmap.pixel_format()).split(".")[-1])
    if channels is None:
        raise InputError(f"{path}: image of pixel format {bitmap.pixel_format()} is not one trc reads")
    if alpha:  # the coverage a cut-out reads: the alpha channel, linear, 1 where the image has none
        fmt = str(bitmap.pixel_format()).split(".")[-1]
        a = raw[:, :, -1:] if fmt in ("YA", "RGBA") else np.ones(raw.shape[:2] + (1,), raw.dtype)
        scale = float(np.iinfo(raw.dtype).max) if np.issubdtype(raw.dtype, np.integer) else 1.0
        return np.repeat(a.astype(np.float64) / scale, 3, axis=2)
    raw = raw[:, :, :channels]
    if np.issubdtype(raw.dtype, np.integer):
        values = raw.astype(np.float64) / float(np.iinfo(raw.dtype).max)
        if encoding != "linear":
            values = srgb_to_linear(values)
    else:  # OpenEXR: linear floats, encoding does not apply
        values = raw.astype(np.float64)
        if not np.all(np.isfinite(values)) or np.any(values < 0):
            raise InputError(f"{path}: a texel is negative or not finite (trc's textures hold values >= 0)")
    return np.repeat(values, 3, axis=2) if channels == 1 else values


class TextureReader:
    """Reads a material's texture entries (paths relative to the scene file) as Mitsuba bitmap textures."""

    def __init__(self, mi, scene_dir, where):
        self.mi, self.scene_dir, self.where = mi, scene_dir, where

    def read(self, key, entry, colour, alpha=False):
        check_texture_entry(entry, f"{self.where}.{key}", extra=("cutoff",) if alpha else ())
        path = entry["texture"] if os.path.isabs(entry["texture"]) else os.path.join(self.scene_dir, entry["texture"])
        try:
            values = texture_values(path, entry.get("encoding", "srgb" if colour else "linear"), alpha)
        except InputError as e:
            raise InputError(f"{self.where}.{key}.texture: {e}")
        scale = np.asarray(entry.get("scale", 1.0), np.float64).reshape(-1)
        values = values * scale if colour else values[:, :, :1] * scale[0]  # a scalar reads the red channel
        return _Texture(self.mi, values, entry)


class _Texture:
    """A texture entry's linear values (factor applied) and sampler; scaled() gives the Mitsuba bitmap texture."""

    def __init__(self, mi, values, entry):
        self.mi, self.values = mi, values
        wrap = entry.get("wrap", "repeat")
        self.wrap = wrap[0] if isinstance(wrap, list) else wrap
        self.filter = FILTERS[entry.get("filter", "bilinear")]

    def mean(self):
        return self.values.reshape(-1, self.values.shape[2]).mean(axis=0) * np.ones(3)

    def peak(self):
        return float(self.values.max())

    def scaled(self, k, minimum=None):
        """{"type": "bitmap"} of the values times k (clamped below to `minimum`, trc's smallest lobe parameter): raw
        float texels, no sRGB or spectral conversion by Mitsuba."""
        v = self.values * k
        if minimum is not None:
            v = np.maximum(v, minimum)
        # Mitsuba pads an image narrower than 2 texels (textures/bitmap.cpp prepare_bitmap); a repeated texel reads the
        # same under every wrap mode and filter, padding need not.
        v = np.repeat(v, 2, axis=0) if v.shape[0] == 1 else v
        v = np.repeat(v, 2, axis=1) if v.shape[1] == 1 else v
        return {"type": "bitmap", "bitmap": self.mi.Bitmap(np.ascontiguousarray(v, dtype=np.float32)), "raw": True,
                "filter_type": self.filter, "wrap_mode": self.wrap}


# ---------------------------------------------------------------- conversion

def object_shape(mi, obj, mat, xf, scene_dir, mesh_dir, index, textures):
    """Mitsuba shape dict of one trc object at the evaluated transform xf; textures reads its material's textures."""
    if "sphere" in obj:
        sph = obj["sphere"]
        center, radius = np.asarray(sph.get("center", [0, 0, 0]), np.float64), float(sph["radius"])
        if np.array_equal(xf[1], np.eye(3)):
            shape = {"type": "sphere", "center": apply_transform(xf, center).tolist(), "radius": radius * xf[2]}
        else:  # uv of the model-space normal, as trc's (core/render/accel.cpp) and Mitsuba's sphere (its to_object)
            m = np.eye(4)
            m[:3, :3] = xf[2] * xf[1] * radius
            m[:3, 3] = apply_transform(xf, center)
            shape = {"type": "sphere", "to_world": mi.ScalarTransform4f(m.tolist())}
    else:
        if "quad" in obj:
            pos, nrm, uvs, tris = quad_mesh(obj["quad"])
        else:
            pos, nrm, uvs, tris = obj_mesh(os.path.join(scene_dir, obj["mesh"]), bool(obj.get("smooth", False)))
        pos = apply_transform(xf, pos)
        if nrm is not None:  # uniform scale: rotating the normals is enough
            nrm = nrm @ xf[1].T
        ply = os.path.join(mesh_dir, f"{index:03d}_{_safe(obj['name'])}.ply")
        write_ply(ply, pos, nrm, tris, uvs)
        # An emitter's front side and its area measure are its geometric normal's in trc (core/render/shading.cpp
        # emitted, emitters.cpp); Mitsuba's area emitter would take a mesh's vertex normals for both (render/mesh.cpp
        # sample_position, emitters/area.cpp), which on a smooth-shaded tessellated sphere lamp made it 0.3% dimmer.
        shape = {"type": "ply", "filename": ply, "face_normals": nrm is None or mat["type"] == "emitter"}
    shape["bsdf"] = surface_bsdf(mat, material_bsdf(mat, textures), textures)
    if mat["type"] == "emitter":
        radiance = mat["radiance"]
        shape["emitter"] = {"type": "area", "radiance": textures.read("radiance", radiance, True).scaled(1.0) if isinstance(radiance, dict)
                            else {"type": "rgb", "value": [float(x) for x in radiance]}}
    return shape


def surface_bsdf(mat, bsdf, textures):
    """bsdf under the material's normal map (Mitsuba's normalmap, which frames the texel's normal by dp/du as trc does,
    docs/algorithms.md §7.8) and cut-out (Mitsuba's mask with opacity 1 where the coverage reaches the cutoff, 0 else:
    exact with trc's nearest filter; with bilinear the hole's edge follows the texels instead of trc's contour)."""
    n = mat.get("normal_map")
    if n is not None:
        t = textures.read("normal_map", {k: v for k, v in n.items() if k != "scale"} | {"encoding": "linear"}, True)
        s = float(n.get("scale", 1.0))
        c = 2.0 * t.values - 1.0  # Mitsuba reads n = 2 c - 1 from raw texels: give it trc's (x s, y s, z)
        c[:, :, :2] *= s
        t.values = (c + 1.0) * 0.5
        bsdf = {"type": "normalmap", "normalmap": t.scaled(1.0), "bsdf": bsdf}
    c = mat.get("cutout")
    if c is not None:
        if isinstance(c, dict):
            t = textures.read("cutout", {k: v for k, v in c.items() if k != "cutoff"}, False, alpha=True)
            t.values = (t.values >= float(c.get("cutoff", 0.5))).astype(np.float64)
            t.filter = "nearest"
            opacity = t.scaled(1.0)
        else:
            opacity = {"type": "rgb", "value": [1.0 if float(c) >= 0.5 else 0.0] * 3}
        bsdf = {"type": "mask", "opacity": opacity, "bsdf": bsdf}
    return bsdf


def _safe(name):
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)


def sensor_dict(mi, scene, frame, spp, width, height, seed):
    """Perspective sensor (fov_axis x) at the camera key of the frame."""
    cam = scene["camera"]
    eye, target, up = eval_camera(cam["keys"], frame)
    return {"type": "perspective", "fov": float(cam.get("fov", 40.0)), "fov_axis": "x",
            "to_world": mi.ScalarTransform4f().look_at(origin=eye.tolist(), target=target.tolist(), up=up.tolist()),
            "sampler": {"type": "independent", "sample_count": int(spp), "seed": int(seed)},
            "film": {"type": "hdrfilm", "width": int(width), "height": int(height), "pixel_format": "rgb",
                     "component_format": "float32", "rfilter": {"type": "box"}}}


def convert(mi, scene, scene_path, frame, spp, bounces, width, height, seed, mesh_dir):
    """Mitsuba scene dict of one frame of a (checked) trc scene; meshes go to mesh_dir as PLY."""
    scene_dir = os.path.dirname(os.path.abspath(scene_path))
    # Mitsuba's path integrator tests shadow rays against a mask's hidden parts too (its ray_test sees every surface);
    # volpath traces them through null interactions, as trc's cut-outs let light through (docs/algorithms.md §7.8).
    cut = any("cutout" in m for m in scene.get("materials", {}).values())
    out = {"type": "scene",
           "integrator": {"type": "volpath" if cut else "path", "max_depth": int(bounces) + 2},
           "sensor": sensor_dict(mi, scene, frame, spp, width, height, seed)}
    materials = scene.get("materials", {})
    for i, obj in enumerate(scene.get("objects", [])):
        xf = eval_transform(obj.get("keys", []), frame)
        textures = TextureReader(mi, scene_dir, f"{scene_path}: materials.{obj['material']}")
        out[f"shape_{i:03d}_{_safe(obj['name'])}"] = object_shape(mi, obj, materials[obj["material"]], xf,
                                                                 scene_dir, mesh_dir, i, textures)
    for i, light in enumerate(scene.get("lights", [])):
        out[f"light_{i:03d}"] = light_dict(mi, light, frame)
    return out


def light_dict(mi, light, frame):
    """Mitsuba point or spot emitter of a trc light at the frame (a spot: trc's falloff is Mitsuba's, docs/algorithms.md §8.5)."""
    xf = eval_transform(light.get("keys", []), frame)
    position = np.asarray(light.get("position", [0, 0, 0]), np.float64)
    intensity = {"type": "rgb", "value": [float(x) for x in light["intensity"]]}
    world = apply_transform(xf, position)
    if light["type"] == "point":
        return {"type": "point", "position": world.tolist(), "intensity": intensity}
    axis = np.asarray(light["direction"], np.float64) if "direction" in light else \
        np.asarray(light["target"], np.float64) - position
    axis = xf[1] @ axis
    axis /= np.linalg.norm(axis)
    up = [0.0, 1.0, 0.0] if abs(axis[1]) < 0.9 else [1.0, 0.0, 0.0]  # any up not along the axis: the cone is round
    cutoff = float(light.get("cutoff_angle", 20.0))
    return {"type": "spot", "intensity": intensity, "cutoff_angle": cutoff,
            "beam_width": float(light.get("beam_width", 0.75 * cutoff)),
            "to_world": mi.ScalarTransform4f().look_at(origin=world.tolist(), target=(world + axis).tolist(), up=up)}


def resolve_settings(scene, scene_path, frame, spp, bounces, resolution):
    """(spp, bounces, (w, h)) with the scene's defaults filled in; checks the frame."""
    d_spp, d_bounces, d_res = scene_defaults(scene)
    frames = int(scene.get("frames", 1))
    if not (0 <= frame < frames):
        raise InputError(f"{scene_path}: frame {frame} out of range (the scene has frames 0..{frames - 1})")
    return spp or d_spp, d_bounces if bounces is None else bounces, resolution or d_res


def load_frame(scene_path, frame=0, spp=None, bounces=None, resolution=None, seed=0,
               variant=DEFAULT_VARIANT, xml=None):
    """Load one frame of a trc scene into Mitsuba: returns (mi module, mi.Scene, spp).

    spp, bounces and resolution default to the scene's; xml, if given, is a path for
    the scene as Mitsuba XML (its PLY meshes then stay in <xml stem>-meshes/)."""
    scene = load_scene(scene_path)
    check_supported(scene, scene_path)
    spp, bounces, (width, height) = resolve_settings(scene, scene_path, frame, spp, bounces, resolution)
    mi = _mitsuba(variant)
    with tempfile.TemporaryDirectory(prefix="trc-mitsuba-") as tmp:
        mesh_dir = tmp
        if xml:
            mesh_dir = os.path.splitext(os.path.abspath(xml))[0] + "-meshes"
            os.makedirs(mesh_dir, exist_ok=True)
        try:
            d = convert(mi, scene, scene_path, frame, spp, bounces, width, height, seed, mesh_dir)
        except (KeyError, TypeError, ValueError, IndexError) as e:
            raise InputError(f"{scene_path}: malformed scene ({type(e).__name__}: {e}); "
                             "`trc info` names the problem")
        if xml:
            write_xml(mi, d, xml, mesh_dir)
        return mi, mi.load_dict(d), spp  # the PLY files are read here, so tmp may go


def render_loaded(mi, mi_scene, spp, seed):
    """Render a loaded scene: (float32 (h, w, 3) image, seconds)."""
    start = time.perf_counter()
    image = np.array(mi.render(mi_scene, spp=spp, seed=seed), dtype=np.float32)[:, :, :3]
    return image, time.perf_counter() - start


# The AOVs a denoiser takes (OIDN's albedo and normal), from Mitsuba's aov integrator: at the first hit of the camera
# rays, the BSDF's eval_diffuse_reflectance and the world-space shading normal (not turned toward the camera; 0 where
# the ray leaves the scene).
DENOISER_AOVS = "albedo:albedo,nn:sh_normal"
_aov_integrators = {}


def render_loaded_aovs(mi, mi_scene, spp, seed):
    """Render a loaded scene and its denoiser AOVs: (colour, albedo, normal, seconds), each float32 (h, w, 3).

    Two renders at the same spp and seed: the scene's path integrator, then the aov integrator alone (primary rays
    only). On 2 cores this takes about the plain render's time plus 10-20%; the aov integrator wrapped around the path
    integrator, one render, took twice the plain render's time (glossy-spheres, 128x128, 16 spp)."""
    start = time.perf_counter()
    colour = np.array(mi.render(mi_scene, spp=spp, seed=seed), dtype=np.float32)[:, :, :3]
    integrator = _aov_integrators.get(mi.variant())
    if integrator is None:
        integrator = _aov_integrators[mi.variant()] = mi.load_dict({"type": "aov", "aovs": DENOISER_AOVS})
    aovs = np.array(mi.render(mi_scene, integrator=integrator, spp=spp, seed=seed), dtype=np.float32)
    seconds = time.perf_counter() - start
    if aovs.shape[2] != 6:
        raise InputError(f"the aov integrator gave {aovs.shape[2]} channels, not 6 (albedo, normal)")
    return colour, aovs[:, :, 0:3], aovs[:, :, 3:6], seconds


def render_frame(scene_path, frame=0, spp=None, bounces=None, resolution=None, seed=0,
                 variant=DEFAULT_VARIANT, xml=None):
    """Render one frame with Mitsuba 3: (float32 (h, w, 3) image, render seconds incl. loading)."""
    start = time.perf_counter()
    mi, mi_scene, spp = load_frame(scene_path, frame, spp, bounces, resolution, seed, variant, xml)
    image, _ = render_loaded(mi, mi_scene, spp, seed)
    return image, time.perf_counter() - start


def _mitsuba(variant):
    """Import mitsuba and set the variant (InputError for an unknown one)."""
    import mitsuba as mi
    if variant not in mi.variants():
        raise InputError(f"--variant: unknown Mitsuba variant {variant!r} (available: {', '.join(mi.variants())})")
    mi.set_variant(variant)
    mitsuba_phong.register()
    return mi


def _bitmaps_to_files(node, folder, count=None):
    """A copy of a scene dict whose in-memory bitmap textures are float EXR files in folder (XML holds no Bitmap)."""
    count = count if count is not None else [0]
    if isinstance(node, dict):
        out = {k: _bitmaps_to_files(v, folder, count) for k, v in node.items()}
        if out.get("type") == "bitmap" and "bitmap" in out:
            path = os.path.join(folder, f"texture_{count[0]:03d}.exr")
            count[0] += 1
            out.pop("bitmap").write(path)
            out["filename"] = path
        return out
    return node


def write_xml(mi, scene_dict, path, texture_dir):
    """Write the scene dict as Mitsuba XML, atomically; its textures go to texture_dir as EXR files."""
    tmp = _temp_name(path)
    try:
        state = mi.parser.parse_dict(mi.parser.ParserConfig(mi.variant()), _bitmaps_to_files(scene_dict, texture_dir))
        for i in range(len(state.nodes)):  # the parser knows no Python plugin's object type
            if state.nodes[i].props.plugin_name() == mitsuba_phong.NAME:
                state.nodes[i].type = mi.ObjectType.BSDF
        mi.parser.write_file(state, tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _temp_name(path):
    """A temporary name next to path keeping its extension (Mitsuba picks formats by extension)."""
    folder, name = os.path.split(os.path.abspath(path))
    stem, ext = os.path.splitext(name)
    return os.path.join(folder, f".{stem}.{os.getpid()}.partial{ext}")


def write_exr(path, image):
    """Write a float32 RGB EXR atomically (temp file + rename)."""
    import OpenEXR
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    tmp = _temp_name(path)
    try:
        header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
        with OpenEXR.File(header, {"RGB": np.ascontiguousarray(image, dtype=np.float32)}) as f:
            f.write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def read_exr(path):
    """Float32 (h, w, 3) RGB image of an EXR written by trc or write_exr."""
    import OpenEXR
    with OpenEXR.File(path) as f:
        ch = f.channels()
        if "RGB" in ch:
            return np.asarray(ch["RGB"].pixels, np.float32)[:, :, :3]
        return np.stack([np.asarray(ch[c].pixels, np.float32) for c in "RGB"], axis=-1)


# ---------------------------------------------------------------- command line

class _Parser(argparse.ArgumentParser):
    """argparse with one error line and exit status 2."""

    def error(self, message):
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(2)


def parse_resolution(text):
    """'WxH' -> (W, H), both >= 1."""
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH, got {text!r}")
    if w < 1 or h < 1:
        raise argparse.ArgumentTypeError(f"width and height must be >= 1, got {text!r}")
    return w, h


def positive_int(text):
    v = _int(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text!r}")
    return v


def non_negative_int(text):
    v = _int(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text!r}")
    return v


def _int(text):
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}")


def build_parser():
    p = _Parser(prog=PROG, description="Render one frame of a trc scene with Mitsuba 3.")
    p.add_argument("scene", help="trc scene JSON")
    p.add_argument("--frame", type=non_negative_int, default=0, help="frame (default: 0)")
    p.add_argument("--spp", type=positive_int, help="samples per pixel (default: the scene's render.spp, else 16)")
    p.add_argument("--bounces", type=non_negative_int,
                   help="indirect bounces, max_depth = B + 2 (default: the scene's render.bounces, else 3)")
    p.add_argument("--resolution", type=parse_resolution, help="WxH (default: the scene's)")
    p.add_argument("--out", help="output EXR (default: out/mitsuba/<scene>_frame_NNNN.exr)")
    p.add_argument("--seed", type=non_negative_int, default=0, help="sampler seed (default: 0)")
    p.add_argument("--variant", default=DEFAULT_VARIANT, help=f"Mitsuba variant (default: {DEFAULT_VARIANT})")
    p.add_argument("--xml", help="also write the Mitsuba scene as XML (default: none)")
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    stem = os.path.splitext(os.path.basename(args.scene))[0]
    out = args.out or os.path.join("out", "mitsuba", f"{stem}_frame_{args.frame:04d}.exr")
    if not out.lower().endswith(".exr"):
        print(f"{PROG}: error: --out: must end in .exr (got {out!r})", file=sys.stderr)
        return 2
    try:
        image, seconds = render_frame(args.scene, args.frame, args.spp, args.bounces, args.resolution,
                                      args.seed, args.variant, args.xml)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    write_exr(out, image)
    print(f"{out}: rendered in {seconds:.2f} s ({image.shape[1]}x{image.shape[0]})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

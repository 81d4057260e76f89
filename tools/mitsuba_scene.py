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
  --xml FILE.xml    also write the scene as Mitsuba XML (meshes as PLY files in
                    FILE-meshes/ next to it; Phong is <bsdf type="trcphong">, so loading
                    it needs tools/mitsuba_phong.py's register() first) (default: none)

The mapping (see tools/README.md):
  diffuse  -> twosided diffuse(albedo)
  ggx      -> twosided blendbsdf(weight w) of diffuse(diffuse/(1-w)) and
              roughconductor(ggx, alpha, material none = Fresnel 1,
              specular_reflectance specular/w), w = lum(specular)/(lum(diffuse)+lum(specular)),
              so (1-w)*diffuse/(1-w)/pi + w*specular/w*GGX is exactly trc's BRDF
              (a single diffuse or roughconductor when one part is zero)
  emitter  -> area emitter with a black BSDF (trc emitters reflect nothing); Mitsuba
              emits on the side of the shape normal, as trc does
  phong    -> twosided trcphong(diffuse, specular, exponent): trc's modified Phong as a
              Python BSDF plugin (tools/mitsuba_phong.py; Mitsuba 3 has no Phong)
  spheres  -> analytic sphere (world centre and radius); quads and OBJ meshes ->
              world-space triangle meshes (PLY) with trc's fan triangulation, trc's
              zero-area skipping, OBJ normals or trc's area-weighted smooth normals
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
        if kind == "phong":
            problem = mitsuba_phong.parameter_problem(mat.get("diffuse", [0.5] * 3), mat.get("specular", [0.2] * 3),
                                                      mat.get("exponent", 30.0))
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
    """(positions (n,3), normals (m,3), faces [[(vi, ni), ...]]) of an OBJ, 0-based, ni -1 if none."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: cannot open OBJ file")
    positions, normals, faces = [], [], []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                positions.append([float(x) for x in parts[1:4]])
            elif parts[0] == "vn":
                normals.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                faces.append([_obj_index(tok, len(positions), len(normals)) for tok in parts[1:]])
    return np.asarray(positions, np.float64).reshape(-1, 3), np.asarray(normals, np.float64).reshape(-1, 3), faces


def _obj_index(token, nv, nn):
    """(vertex index, normal index) of one OBJ face token, 0-based; negative = relative."""
    fields = token.split("/")
    vi = int(fields[0])
    vi = vi - 1 if vi > 0 else nv + vi
    ni = -1
    if len(fields) >= 3 and fields[2]:
        ni = int(fields[2])
        ni = ni - 1 if ni > 0 else nn + ni
    return vi, ni


def obj_mesh(path, smooth):
    """Model-space (positions, normals or None, triangles) exactly as trc builds them."""
    pos, nrm, faces = parse_obj(path)
    vertex_of, out_pos, out_nrm, tris = {}, [], [], []

    def vertex(idx):
        if idx not in vertex_of:
            vertex_of[idx] = len(out_pos)
            out_pos.append(pos[idx[0]])
            out_nrm.append(nrm[idx[1]] if idx[1] >= 0 else np.zeros(3))
        return vertex_of[idx]

    any_normal = any(ni >= 0 for face in faces for _, ni in face)
    all_normal = all(ni >= 0 for face in faces for _, ni in face)
    if any_normal and not all_normal:
        raise InputError(f"{path}: OBJ with normals on only some faces is not supported by the converter")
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
    return positions, normals, triangles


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
    """(positions, None, triangles) of trc's quad: (o, o+u, o+u+v), (o, o+u+v, o+v)."""
    o = np.asarray(quad.get("origin", [0, 0, 0]), np.float64)
    u = np.asarray(quad["edge_u"], np.float64)
    v = np.asarray(quad["edge_v"], np.float64)
    return np.array([o, o + u, o + u + v, o + v]), None, np.array([[0, 1, 2], [0, 2, 3]])


def write_ply(path, positions, normals, triangles):
    """Binary little-endian PLY with float32 positions (and normals) and int32 faces."""
    has_n = normals is not None
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {len(positions)}",
              "property float x", "property float y", "property float z"]
    if has_n:
        header += ["property float nx", "property float ny", "property float nz"]
    header += [f"element face {len(triangles)}", "property list uchar int vertex_indices", "end_header"]
    verts = np.hstack([positions, normals]) if has_n else positions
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
    return {"type": "diffuse", "reflectance": srgb(albedo)}


def ggx_bsdf(alpha, specular):
    return {"type": "roughconductor", "distribution": "ggx", "alpha": float(alpha),
            "material": "none", "specular_reflectance": srgb(specular)}


def material_bsdf(mat):
    """Mitsuba BSDF dict equal to trc's BRDF (two-sided; emitters are black)."""
    kind = mat["type"]
    if kind == "emitter":
        return diffuse_bsdf([0.0, 0.0, 0.0])
    if kind == "diffuse":
        return {"type": "twosided", "bsdf": diffuse_bsdf(mat.get("albedo", [0.5] * 3))}
    if kind == "phong":  # trc's defaults (brdf/material_table.cpp)
        return {"type": "twosided", "bsdf": {"type": mitsuba_phong.NAME,
                                             "diffuse": [float(x) for x in mat.get("diffuse", [0.5] * 3)],
                                             "specular": [float(x) for x in mat.get("specular", [0.2] * 3)],
                                             "exponent": float(mat.get("exponent", 30.0))}}
    d = np.asarray(mat.get("diffuse", [0.0] * 3), np.float64)
    s = np.asarray(mat.get("specular", [1.0] * 3), np.float64)
    alpha = mat.get("alpha", 0.1)
    ld, ls = luminance(d), luminance(s)
    if ls <= 0.0:
        inner = diffuse_bsdf(d)
    elif ld <= 0.0:
        inner = ggx_bsdf(alpha, s)
    else:
        w = ls / (ld + ls)  # blendbsdf: (1 - w) * bsdf_0 + w * bsdf_1
        inner = {"type": "blendbsdf", "weight": w,
                 "bsdf_0": diffuse_bsdf(d / (1.0 - w)), "bsdf_1": ggx_bsdf(alpha, s / w)}
    return {"type": "twosided", "bsdf": inner}


# ---------------------------------------------------------------- conversion

def object_shape(obj, mat, xf, scene_dir, mesh_dir, index):
    """Mitsuba shape dict of one trc object at the evaluated transform xf."""
    if "sphere" in obj:
        sph = obj["sphere"]
        shape = {"type": "sphere", "center": apply_transform(xf, sph.get("center", [0, 0, 0])).tolist(),
                 "radius": float(sph["radius"]) * xf[2]}
    else:
        if "quad" in obj:
            pos, nrm, tris = quad_mesh(obj["quad"])
        else:
            pos, nrm, tris = obj_mesh(os.path.join(scene_dir, obj["mesh"]), bool(obj.get("smooth", False)))
        pos = apply_transform(xf, pos)
        if nrm is not None:  # uniform scale: rotating the normals is enough
            nrm = nrm @ xf[1].T
        ply = os.path.join(mesh_dir, f"{index:03d}_{_safe(obj['name'])}.ply")
        write_ply(ply, pos, nrm, tris)
        shape = {"type": "ply", "filename": ply, "face_normals": nrm is None}
    shape["bsdf"] = material_bsdf(mat)
    if mat["type"] == "emitter":
        shape["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": [float(x) for x in mat["radiance"]]}}
    return shape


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
    out = {"type": "scene",
           "integrator": {"type": "path", "max_depth": int(bounces) + 2},
           "sensor": sensor_dict(mi, scene, frame, spp, width, height, seed)}
    materials = scene.get("materials", {})
    for i, obj in enumerate(scene.get("objects", [])):
        xf = eval_transform(obj.get("keys", []), frame)
        out[f"shape_{i:03d}_{_safe(obj['name'])}"] = object_shape(obj, materials[obj["material"]], xf,
                                                                 scene_dir, mesh_dir, i)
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
            write_xml(mi, d, xml)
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


def write_xml(mi, scene_dict, path):
    """Write the scene dict as Mitsuba XML, atomically."""
    tmp = _temp_name(path)
    try:
        state = mi.parser.parse_dict(mi.parser.ParserConfig(mi.variant()), scene_dict)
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

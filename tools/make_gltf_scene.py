#!/usr/bin/env python3
"""Writes the shipped glTF 2.0 scenes scenes/gltf/glossy-slide.gltf, textured-slide.gltf and
textured-orbit.gltf (docs/scene-format.md, "glTF"), the last two with their PNG textures in
scenes/gltf/textures/.

    tools/make_gltf_scene.py [OUT.gltf]        glossy-slide (default: scenes/gltf/glossy-slide.gltf)
    tools/make_gltf_scene.py --textured [DIR]  textured-slide.gltf, textured-orbit.gltf and textures/*.png
                                               in DIR (default: scenes/gltf)
    tools/make_gltf_scene.py --big TRIANGLES OUT.gltf

--big writes instead a load-time benchmark scene (docs/performance.md, "glTF load
time"): one static sphere tessellated into about TRIANGLES triangles (32-bit
indices, per-vertex normals) on a floor, lit by an emissive quad, with its buffer
in OUT.bin beside OUT.gltf (1e6 triangles is 24 MB: keep it out of git,
e.g. in /tmp or out/).

A glossy gold sphere slides across a grey floor in front of a back wall, a red
box turns beside it (a CUBICSPLINE rotation), a point light
(KHR_lights_punctual) moves overhead, and an emissive quad
(KHR_materials_emissive_strength) lights the scene from above; the camera looks
down at it all. Two seconds of animation: 49 frames at trc render's default
--fps 24. One .gltf file with its buffer as a base64 data URI, the same bytes
every run (pure Python: json, struct, base64, zlib).

--textured writes two textured animations of the same length (49 frames), each
texture a small procedural PNG (16 to 64 texels a side) read by the glTF
loader's base colour and metallic-roughness bake (docs/algorithms.md §7.8):

  textured-slide   a glossy checker floor whose base colour is tinted red to the right
                   (+u) and blue downward (+v) of each tile, with a yellow mark at the
                   image's top-left corner, so that a flipped or mirrored texture shows (the
                   quads map their images upright as the camera sees them: the image's top
                   far away on the floor and up on the wall), with a metallic-roughness map (roughness from 0.15 to 0.6
                   along u, the dark tiles metal; REPEAT, uv 0..2); a brick wall (NEAREST,
                   MIRRORED_REPEAT, uv 0..2 x 0..1.5); a striped metal ball (CLAMP_TO_EDGE)
                   that slides and rolls; the point light moves overhead and an emissive
                   quad lights from above.
  textured-orbit   a tiled floor (NEAREST, REPEAT, uv 0..3) whose metallic-roughness map
                   varies roughness and metal per tile, a crate (bilinear, CLAMP_TO_EDGE)
                   that turns, and the light: an emissive sphere orbiting the crate, with a
                   fixed fill point light.

Exit status 0, or 2 on bad usage.
"""

import base64
import json
import math
import os
import struct
import sys
import zlib

FLOAT, U16, U32 = 5126, 5123, 5125


class Builder:
    def __init__(self):
        self.bin = bytearray()
        self.views, self.accessors = [], []

    def accessor(self, values, fmt, component, type_, count, bounds=False):
        while len(self.bin) % 4:
            self.bin.append(0)
        offset = len(self.bin)
        self.bin += struct.pack("<%d%s" % (len(values), fmt), *values)
        self.views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(self.bin) - offset})
        acc = {"bufferView": len(self.views) - 1, "componentType": component, "type": type_, "count": count}
        if bounds:  # POSITION accessors carry min and max (glTF requires them)
            n = len(values) // count
            acc["min"] = [min(values[i::n]) for i in range(n)]
            acc["max"] = [max(values[i::n]) for i in range(n)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def mesh(self, positions, normals, indices, uvs=None):
        flat = [c for p in positions for c in p]
        wide = len(positions) > 65535
        attributes = {"POSITION": self.accessor(flat, "f", FLOAT, "VEC3", len(positions), bounds=True),
                      "NORMAL": self.accessor([c for n in normals for c in n], "f", FLOAT, "VEC3", len(normals))}
        if uvs is not None:  # glTF's convention: (0, 0) the image's top-left, v down
            attributes["TEXCOORD_0"] = self.accessor([c for uv in uvs for c in uv], "f", FLOAT, "VEC2", len(uvs))
        return attributes, self.accessor(indices, "I" if wide else "H", U32 if wide else U16, "SCALAR", len(indices))


def quad(origin, u, v):
    """origin + s u + t v, counter-clockwise about u x v."""
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    ln = math.sqrt(sum(c * c for c in n))
    n = [c / ln for c in n]
    p = [origin, [origin[i] + u[i] for i in range(3)], [origin[i] + u[i] + v[i] for i in range(3)], [origin[i] + v[i] for i in range(3)]]
    return p, [n] * 4, [0, 1, 2, 0, 2, 3]


def textured(geometry, uvs):
    """geometry (positions, normals, indices) with per-vertex texture coordinates."""
    return geometry + (uvs,)


def quad_uvs(us, vs):
    """The texture coordinates of quad()'s corners with the image upright as seen looking along -(u x v) with v up:
    the image's top-left corner (0, 0) at origin + v, (us, vs) at origin (v runs downward in the image)."""
    return [[0, vs], [us, vs], [us, 0], [0, 0]]


def sphere(radius, segments, rings, uvs=None):
    """A UV sphere about +y; with uvs, also its texture coordinates (u = s/segments around, v = r/rings from the top)."""
    pos, nor, idx, tex = [], [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            n = [math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi)]
            nor.append([round(c, 6) for c in n])
            pos.append([round(radius * c, 6) for c in n])
            tex.append([s / segments, r / rings])
    for r in range(rings):
        for s in range(segments):
            a, b = r * (segments + 1) + s, (r + 1) * (segments + 1) + s
            # Counter-clockwise seen from outside; the poles' rings have one triangle a quad (the other has no area).
            if r > 0:
                idx += [a, b, a + 1]
            if r < rings - 1:
                idx += [a + 1, b, b + 1]
    return (pos, nor, idx, tex) if uvs else (pos, nor, idx)


def box(half, uvs=False):
    """A cube of half-size `half`; with uvs, each face's texture runs (0, 0) to (1, 1) over it."""
    pos, nor, idx, tex = [], [], [], []
    for axis in range(3):
        for sign in (1, -1):
            n = [0.0, 0.0, 0.0]
            n[axis] = float(sign)
            u, v = [0.0] * 3, [0.0] * 3
            u[(axis + 1) % 3] = 2 * half
            v[(axis + 2) % 3] = 2 * half
            if sign < 0:
                u, v = v, u
            o = [-half if (i != axis) else sign * half for i in range(3)]
            p, _, q = quad(o, u, v)
            base = len(pos)
            pos += p
            nor += [n] * 4
            idx += [base + i for i in q]
            tex += quad_uvs(1, 1)
    return (pos, nor, idx, tex) if uvs else (pos, nor, idx)


def add_mesh(b, meshes, name, geometry, material):
    """Appends a one-primitive mesh of geometry (positions, normals, indices[, uvs]); returns its index."""
    attributes, indices = b.mesh(*geometry)
    meshes.append({"name": name, "primitives": [{"attributes": attributes, "indices": indices, "material": material}]})
    return len(meshes) - 1


def quaternion(axis, degrees):
    h = math.radians(degrees) / 2
    return [axis[0] * math.sin(h), axis[1] * math.sin(h), axis[2] * math.sin(h), math.cos(h)]


def build():
    b = Builder()
    materials = [
        {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.6, 0.58, 1], "metallicFactor": 0.0, "roughnessFactor": 1.0}},
        {"name": "gold", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.78, 0.34, 1], "metallicFactor": 1.0, "roughnessFactor": 0.35}},
        {"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.12, 0.1, 1], "metallicFactor": 0.0, "roughnessFactor": 0.6}},
        {"name": "lamp", "emissiveFactor": [1.0, 0.95, 0.85], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 6.0}}},
    ]
    meshes = []
    floor = add_mesh(b, meshes, "floor", quad([-2, 0, 2], [4, 0, 0], [0, 0, -4]), 0)
    wall = add_mesh(b, meshes, "wall", quad([-2, 0, -2], [4, 0, 0], [0, 2.5, 0]), 0)
    ball = add_mesh(b, meshes, "ball", sphere(0.35, 24, 16), 1)
    cube = add_mesh(b, meshes, "box", box(0.25), 2)
    lamp = add_mesh(b, meshes, "lamp", quad([-0.4, 2.2, -0.4], [0.8, 0, 0], [0, 0, 0.8]), 3)  # (0.8, 0, 0) x (0, 0, 0.8): faces down

    nodes = [
        {"name": "floor", "mesh": floor},
        {"name": "wall", "mesh": wall},
        {"name": "ball", "mesh": ball, "translation": [-1.2, 0.35, 0.0]},
        {"name": "box", "mesh": cube, "translation": [0.9, 0.25, -0.8]},
        {"name": "lamp", "mesh": lamp},
        {"name": "light", "translation": [-1.0, 1.6, 1.0], "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"name": "camera", "camera": 0, "translation": [0.0, 1.3, 3.6], "rotation": quaternion([1, 0, 0], -14.0)},
    ]
    times = [0.0, 1.0, 2.0]
    t_in = b.accessor(times, "f", FLOAT, "SCALAR", 3)
    ball_out = b.accessor([-1.2, 0.35, 0.0, 0.0, 0.35, 0.3, 1.2, 0.35, 0.0], "f", FLOAT, "VEC3", 3)
    light_out = b.accessor([-1.0, 1.6, 1.0, 0.0, 1.8, 1.2, 1.0, 1.6, 1.0], "f", FLOAT, "VEC3", 3)
    # CUBICSPLINE: in-tangent, value, out-tangent per key; a quarter turn about y each second, easing in and out.
    spin = []
    for degrees in (0.0, 90.0, 180.0):
        spin += [0.0, 0.0, 0.0, 0.0] + quaternion([0, 1, 0], degrees) + [0.0, 0.0, 0.0, 0.0]
    box_out = b.accessor(spin, "f", FLOAT, "VEC4", 9)
    animations = [{
        "name": "slide",
        "samplers": [{"input": t_in, "output": ball_out, "interpolation": "LINEAR"},
                     {"input": t_in, "output": light_out, "interpolation": "LINEAR"},
                     {"input": t_in, "output": box_out, "interpolation": "CUBICSPLINE"}],
        "channels": [{"sampler": 0, "target": {"node": 2, "path": "translation"}},
                     {"sampler": 1, "target": {"node": 5, "path": "translation"}},
                     {"sampler": 2, "target": {"node": 3, "path": "rotation"}}],
    }]
    lights = {"KHR_lights_punctual": {"lights": [{"name": "warm", "type": "point", "color": [1.0, 0.9, 0.75], "intensity": 2.5}]}}
    return document("glossy-slide", "", b, nodes, meshes, materials, data_uri(b), lights, animations)


def document(scene, generator_flag, b, nodes, meshes, materials, uri, extensions=None, animations=None, textures=None):
    """The glTF document of one scene: its nodes, meshes and materials, one camera, b's accessors and views, one
    buffer at uri; the extensions (KHR_lights_punctual's lights), animations and textures (a dict of glTF's
    images, samplers and textures) where given."""
    doc = {"asset": {"version": "2.0", "generator": "trc tools/make_gltf_scene.py" + generator_flag},
           "extensionsUsed": list(extensions or {}) + ["KHR_materials_emissive_strength"]}
    if extensions:
        doc["extensions"] = extensions
    doc.update({"scene": 0, "scenes": [{"name": scene, "nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": meshes,
                "materials": materials,
                "cameras": [{"name": "main", "type": "perspective", "perspective": {"yfov": 0.75, "aspectRatio": 1.0, "znear": 0.05}}]})
    if animations:
        doc["animations"] = animations
    doc.update(textures or {})
    doc.update({"accessors": b.accessors, "bufferViews": b.views, "buffers": [{"byteLength": len(bytes(b.bin)), "uri": uri}]})
    return doc


# ---------------------------------------------------------------- textured scenes

REPEAT, CLAMP, MIRROR, NEAREST, LINEAR = 10497, 33071, 33648, 9728, 9729  # glTF sampler codes


def png(width, height, channels, pixel):
    """An 8-bit PNG (channels 1 grey, 3 RGB) of pixel(x, y) -> tuple of 0..255, row 0 the image's top row."""
    rows = b"".join(b"\0" + bytes(c for x in range(width) for c in pixel(x, y)[:channels]) for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, {1: 0, 3: 2}[channels], 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")


class Textures:
    """The images (PNG files in textures/ beside the glTF file), samplers and textures of one document."""

    def __init__(self):
        self.images, self.samplers, self.textures, self.files = [], [], [], {}

    def add(self, name, data, wrap, mag=LINEAR):
        """A texture of PNG bytes `data` (written as textures/NAME.png), wrapped `wrap` on both axes; its index."""
        self.files["textures/" + name + ".png"] = data
        self.images.append({"name": name, "uri": "textures/" + name + ".png"})
        self.samplers.append({"magFilter": mag, "wrapS": wrap, "wrapT": wrap})
        self.textures.append({"sampler": len(self.samplers) - 1, "source": len(self.images) - 1})
        return len(self.textures) - 1

    def gltf(self):
        return {"images": self.images, "samplers": self.samplers, "textures": self.textures}


def pbr(name, base, metallic, roughness, base_texture=None, mr_texture=None):
    """A metallic-roughness material; the textures multiply the factors (glTF 2.0, pbrMetallicRoughness)."""
    m = {"baseColorFactor": base + [1], "metallicFactor": metallic, "roughnessFactor": roughness}
    if base_texture is not None:
        m["baseColorTexture"] = {"index": base_texture}
    if mr_texture is not None:
        m["metallicRoughnessTexture"] = {"index": mr_texture}
    return {"name": name, "pbrMetallicRoughness": m}


def lamp_material(strength):
    return {"name": "lamp", "emissiveFactor": [1.0, 0.95, 0.85], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": strength}}}


def animate(b, name, channels):
    """One animation of LINEAR channels (node, path, key times, key values, glTF type)."""
    samplers, targets = [], []
    for node, path, times, values, type_ in channels:
        n = len(times)
        samplers.append({"input": b.accessor(times, "f", FLOAT, "SCALAR", n),
                         "output": b.accessor([c for v in values for c in v], "f", FLOAT, type_, n), "interpolation": "LINEAR"})
        targets.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path}})
    return [{"name": name, "samplers": samplers, "channels": targets}]


def checker_png():
    """64x64: 8x8 tiles alternating light and dark, each tinted red to its right and blue toward its bottom, and a
    yellow mark in the image's top-left corner, so that a flipped or mirrored image shows."""
    def pixel(x, y):
        if 1 <= x <= 4 and 1 <= y <= 4:
            return (250, 220, 40)
        tx, ty, fx, fy = x // 8, y // 8, (x % 8) / 7.0, (y % 8) / 7.0
        light = (tx + ty) % 2 == 0
        g = 200 if light else 60
        return (int(g * (0.55 + 0.45 * fx)), int(g * 0.8), int(g * (0.55 + 0.45 * fy)))
    return png(64, 64, 3, pixel)


def checker_mr_png():
    """64x64 metallic-roughness: G (roughness) from 0.15 at the left to 0.6 at the right, B (metal) 1 on the dark tiles."""
    return png(64, 64, 3, lambda x, y: (0, int(255 * (0.15 + 0.45 * x / 63.0)), 0 if ((x // 8) + (y // 8)) % 2 == 0 else 255))


def bricks_png():
    """32x16 bricks: 4 rows of 8x4-texel bricks, offset every other row, mortar lines light."""
    def pixel(x, y):
        row = y // 4
        if y % 4 == 3 or (x + 4 * (row % 2)) % 8 == 7:
            return (215, 210, 200)
        shade = (x // 8 + row) % 3
        return ((150, 60, 40), (170, 80, 50), (120, 45, 35))[shade]
    return png(32, 16, 3, pixel)


def stripes_png():
    """16x32: horizontal gold and dark bands (v), a light notch at the left (u) of each band."""
    return png(16, 32, 3, lambda x, y: (250, 250, 240) if x < 2 else ((255, 200, 90) if (y // 4) % 2 == 0 else (90, 50, 30)))


def tiles_png():
    """32x32: 4x4 tiles of 8 texels in four colours and grout, read with NEAREST."""
    colours = ((200, 190, 170), (70, 110, 150), (160, 70, 60), (90, 140, 90))
    return png(32, 32, 3, lambda x, y: (40, 40, 40) if x % 8 == 0 or y % 8 == 0 else colours[(x // 8 + 2 * (y // 8)) % 4])


def tiles_mr_png():
    """32x32 metallic-roughness per tile: roughness 0.2 to 0.7 by tile, every third tile metal."""
    def pixel(x, y):
        k = x // 8 + 4 * (y // 8)
        return (0, int(255 * (0.2 + 0.5 * ((k * 7) % 16) / 15.0)), 255 if k % 3 == 0 else 0)
    return png(32, 32, 3, pixel)


def crate_png():
    """32x32: planks with a dark frame and an asymmetric diagonal brace, from the top-left corner down to the right."""
    def pixel(x, y):
        if x < 3 or y < 3 or x > 28 or y > 28:
            return (70, 45, 25)
        if abs(x - y) < 3:
            return (110, 70, 35)
        return (200, 150, 90) if (y // 5) % 2 == 0 else (185, 135, 80)
    return png(32, 32, 3, pixel)


CAMERA = {"name": "camera", "camera": 0, "translation": [0.0, 1.3, 3.6], "rotation": quaternion([1, 0, 0], -14.0)}
TIMES = [0.0, 1.0, 2.0]


def build_textured_slide():
    b, t = Builder(), Textures()
    checker = t.add("checker", checker_png(), REPEAT)
    checker_mr = t.add("checker-mr", checker_mr_png(), REPEAT)
    bricks = t.add("bricks", bricks_png(), MIRROR, NEAREST)
    stripes = t.add("stripes", stripes_png(), CLAMP)
    materials = [pbr("floor", [1.0, 1.0, 1.0], 1.0, 1.0, checker, checker_mr),
                 pbr("wall", [1.0, 1.0, 1.0], 0.0, 0.55, bricks),
                 pbr("ball", [1.0, 1.0, 1.0], 1.0, 0.3, stripes),
                 lamp_material(5.0)]
    meshes = []
    floor = add_mesh(b, meshes, "floor", textured(quad([-2, 0, 2], [4, 0, 0], [0, 0, -4]), quad_uvs(2, 2)), 0)
    wall = add_mesh(b, meshes, "wall", textured(quad([-2, 0, -2], [4, 0, 0], [0, 2.5, 0]), quad_uvs(2, 1.5)), 1)
    ball = add_mesh(b, meshes, "ball", sphere(0.35, 32, 16, uvs=True), 2)
    lamp = add_mesh(b, meshes, "lamp", quad([-0.4, 2.2, -0.4], [0.8, 0, 0], [0, 0, 0.8]), 3)
    nodes = [{"name": "floor", "mesh": floor}, {"name": "wall", "mesh": wall},
             {"name": "ball", "mesh": ball, "translation": [-1.2, 0.35, 0.2]}, {"name": "lamp", "mesh": lamp},
             {"name": "light", "translation": [-1.0, 1.6, 1.0], "extensions": {"KHR_lights_punctual": {"light": 0}}}, CAMERA]
    # The ball rolls without slipping: 2.4 / 0.35 rad over 2 s, about -z (it moves toward +x), in quarter steps.
    turn = math.degrees(2.4 / 0.35)
    roll_times = [i * 0.25 for i in range(9)]
    animations = animate(b, "slide", [
        (2, "translation", TIMES, [[-1.2, 0.35, 0.2], [0.0, 0.35, 0.5], [1.2, 0.35, 0.2]], "VEC3"),
        (2, "rotation", roll_times, [quaternion([0, 0, -1], turn * k / 8) for k in range(9)], "VEC4"),
        (4, "translation", TIMES, [[-1.0, 1.6, 1.0], [0.0, 1.8, 1.2], [1.0, 1.6, 1.0]], "VEC3")])
    lights = {"KHR_lights_punctual": {"lights": [{"name": "warm", "type": "point", "color": [1.0, 0.9, 0.75], "intensity": 2.5}]}}
    return document("textured-slide", " --textured", b, nodes, meshes, materials, data_uri(b), lights, animations, t.gltf()), t.files


def build_textured_orbit():
    b, t = Builder(), Textures()
    tiles = t.add("tiles", tiles_png(), REPEAT, NEAREST)
    tiles_mr = t.add("tiles-mr", tiles_mr_png(), REPEAT, NEAREST)
    crate = t.add("crate", crate_png(), CLAMP)
    materials = [pbr("floor", [1.0, 1.0, 1.0], 1.0, 1.0, tiles, tiles_mr),
                 pbr("crate", [1.0, 1.0, 1.0], 0.0, 0.45, crate),
                 pbr("back", [0.55, 0.55, 0.6], 0.0, 0.8),
                 lamp_material(50.0)]
    meshes = []
    floor = add_mesh(b, meshes, "floor", textured(quad([-2, 0, 2], [4, 0, 0], [0, 0, -4]), quad_uvs(3, 3)), 0)
    back = add_mesh(b, meshes, "back", quad([-2, 0, -2], [4, 0, 0], [0, 2.5, 0]), 2)
    cube = add_mesh(b, meshes, "crate", box(0.3, uvs=True), 1)
    lamp = add_mesh(b, meshes, "lamp", sphere(0.1, 16, 8), 3)
    nodes = [{"name": "floor", "mesh": floor}, {"name": "back", "mesh": back},
             {"name": "crate", "mesh": cube, "translation": [0.0, 0.3, 0.0]},
             {"name": "lamp", "mesh": lamp, "translation": [1.0, 0.9, 0.0]},
             {"name": "fill", "translation": [0.0, 2.2, 1.5], "extensions": {"KHR_lights_punctual": {"light": 0}}}, CAMERA]
    # The lamp circles the crate once (radius 1, at 0.9 above the floor), the crate turns a half turn the other way.
    orbit_times = [i * 0.25 for i in range(9)]
    orbit = [[math.cos(math.pi * k / 4), 0.9, -math.sin(math.pi * k / 4)] for k in range(9)]
    animations = animate(b, "orbit", [
        (3, "translation", orbit_times, orbit, "VEC3"),
        (2, "rotation", orbit_times, [quaternion([0, 1, 0], -22.5 * k) for k in range(9)], "VEC4")])
    lights = {"KHR_lights_punctual": {"lights": [{"name": "fill", "type": "point", "color": [0.9, 0.95, 1.0], "intensity": 1.5}]}}
    return document("textured-orbit", " --textured", b, nodes, meshes, materials, data_uri(b), lights, animations, t.gltf()), t.files


def data_uri(b):
    return "data:application/octet-stream;base64," + base64.b64encode(bytes(b.bin)).decode("ascii")


def build_big(triangles, bin_name):
    """The load-time benchmark scene: a sphere of about `triangles` triangles; the buffer goes to bin_name."""
    b = Builder()
    rings = max(2, int(round(math.sqrt(triangles / 4.0))))
    materials = [
        {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.6, 0.58, 1], "metallicFactor": 0.0, "roughnessFactor": 1.0}},
        {"name": "gold", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.78, 0.34, 1], "metallicFactor": 1.0, "roughnessFactor": 0.35}},
        {"name": "lamp", "emissiveFactor": [1.0, 0.95, 0.85], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 6.0}}},
    ]
    meshes = []
    for name, geometry, material in (("floor", quad([-2, 0, 2], [4, 0, 0], [0, 0, -4]), 0),
                                     ("ball", sphere(0.6, 2 * rings, rings), 1),
                                     ("lamp", quad([-0.4, 2.2, -0.4], [0.8, 0, 0], [0, 0, 0.8]), 2)):
        add_mesh(b, meshes, name, geometry, material)
    nodes = [{"name": "floor", "mesh": 0}, {"name": "ball", "mesh": 1, "translation": [0.0, 0.6, 0.0]}, {"name": "lamp", "mesh": 2},
             {"name": "camera", "camera": 0, "translation": [0.0, 1.3, 3.6], "rotation": quaternion([1, 0, 0], -14.0)}]
    return document("big-sphere", " --big", b, nodes, meshes, materials, os.path.basename(bin_name)), bytes(b.bin)


def write_atomic(path, write):
    tmp = path + ".tmp"
    write(tmp)
    os.replace(tmp, path)


def main(argv):
    if argv and argv[0] == "--big":
        if len(argv) != 3 or not argv[1].isdigit() or int(argv[1]) < 16:
            print("usage: tools/make_gltf_scene.py --big TRIANGLES OUT.gltf (TRIANGLES >= 16)", file=sys.stderr)
            return 2
        out = argv[2]
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        bin_path = os.path.splitext(out)[0] + ".bin"
        gltf, data = build_big(int(argv[1]), bin_path)

        write_bytes(bin_path, data)
        write_json(out, gltf)
        print(f"{out} ({sum(a['count'] for a in gltf['accessors'] if a['type'] == 'SCALAR') // 3} triangles, buffer {bin_path})")
        return 0
    scenes_dir = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "gltf"))
    if argv and argv[0] == "--textured":
        if len(argv) > 2:
            print("usage: tools/make_gltf_scene.py --textured [DIR]", file=sys.stderr)
            return 2
        folder = argv[1] if len(argv) == 2 else scenes_dir
        for name, builder in (("textured-slide", build_textured_slide), ("textured-orbit", build_textured_orbit)):
            gltf, files = builder()
            for rel, data in files.items():
                os.makedirs(os.path.dirname(os.path.join(folder, rel)), exist_ok=True)
                write_bytes(os.path.join(folder, rel), data)
            write_json(os.path.join(folder, name + ".gltf"), gltf)
            print(os.path.join(folder, name + ".gltf"), f"({len(files)} textures)")
        return 0
    if len(argv) > 1 or (argv and argv[0].startswith("-")):
        print("usage: tools/make_gltf_scene.py [OUT.gltf] | --textured [DIR] | --big TRIANGLES OUT.gltf", file=sys.stderr)
        return 2
    out = argv[0] if argv else os.path.join(scenes_dir, "glossy-slide.gltf")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    write_json(out, build())
    print(out)
    return 0


def write_bytes(path, data):
    def write(tmp):
        with open(tmp, "wb") as f:
            f.write(data)
    write_atomic(path, write)


def write_json(path, doc):
    def write(tmp):
        with open(tmp, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
    write_atomic(path, write)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""Writes the shipped glTF 2.0 scene scenes/gltf/glossy-slide.gltf (docs/scene-format.md, "glTF").

    tools/make_gltf_scene.py [OUT.gltf]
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
every run (pure Python: json, struct, base64).

Exit status 0, or 2 on bad usage.
"""

import base64
import json
import math
import os
import struct
import sys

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

    def mesh(self, positions, normals, indices):
        flat = [c for p in positions for c in p]
        wide = len(positions) > 65535
        return {"POSITION": self.accessor(flat, "f", FLOAT, "VEC3", len(positions), bounds=True),
                "NORMAL": self.accessor([c for n in normals for c in n], "f", FLOAT, "VEC3", len(normals))}, \
            self.accessor(indices, "I" if wide else "H", U32 if wide else U16, "SCALAR", len(indices))


def quad(origin, u, v):
    """origin + s u + t v, counter-clockwise about u x v."""
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    ln = math.sqrt(sum(c * c for c in n))
    n = [c / ln for c in n]
    p = [origin, [origin[i] + u[i] for i in range(3)], [origin[i] + u[i] + v[i] for i in range(3)], [origin[i] + v[i] for i in range(3)]]
    return p, [n] * 4, [0, 1, 2, 0, 2, 3]


def sphere(radius, segments, rings):
    pos, nor, idx = [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            n = [math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi)]
            nor.append([round(c, 6) for c in n])
            pos.append([round(radius * c, 6) for c in n])
    for r in range(rings):
        for s in range(segments):
            a, b = r * (segments + 1) + s, (r + 1) * (segments + 1) + s
            # Counter-clockwise seen from outside; the poles' rings have one triangle a quad (the other has no area).
            if r > 0:
                idx += [a, b, a + 1]
            if r < rings - 1:
                idx += [a + 1, b, b + 1]
    return pos, nor, idx


def box(half):
    pos, nor, idx = [], [], []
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
    return pos, nor, idx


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

    def add_mesh(name, geometry, material):
        attributes, indices = b.mesh(*geometry)
        meshes.append({"name": name, "primitives": [{"attributes": attributes, "indices": indices, "material": material}]})
        return len(meshes) - 1

    floor = add_mesh("floor", quad([-2, 0, 2], [4, 0, 0], [0, 0, -4]), 0)
    wall = add_mesh("wall", quad([-2, 0, -2], [4, 0, 0], [0, 2.5, 0]), 0)
    ball = add_mesh("ball", sphere(0.35, 24, 16), 1)
    cube = add_mesh("box", box(0.25), 2)
    lamp = add_mesh("lamp", quad([-0.4, 2.2, -0.4], [0.8, 0, 0], [0, 0, 0.8]), 3)  # (0.8, 0, 0) x (0, 0, 0.8): faces down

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
    data = bytes(b.bin)
    lights = {"KHR_lights_punctual": {"lights": [{"name": "warm", "type": "point", "color": [1.0, 0.9, 0.75], "intensity": 2.5}]}}
    return document("glossy-slide", "", b, nodes, meshes, materials,
                    "data:application/octet-stream;base64," + base64.b64encode(data).decode("ascii"), lights, animations)


def document(scene, generator_flag, b, nodes, meshes, materials, uri, extensions=None, animations=None):
    """The glTF document of one scene: its nodes, meshes and materials, one camera, b's accessors and views, one
    buffer at uri; the extensions (KHR_lights_punctual's lights) and animations where given."""
    doc = {"asset": {"version": "2.0", "generator": "trc tools/make_gltf_scene.py" + generator_flag},
           "extensionsUsed": list(extensions or {}) + ["KHR_materials_emissive_strength"]}
    if extensions:
        doc["extensions"] = extensions
    doc.update({"scene": 0, "scenes": [{"name": scene, "nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": meshes,
                "materials": materials,
                "cameras": [{"name": "main", "type": "perspective", "perspective": {"yfov": 0.75, "aspectRatio": 1.0, "znear": 0.05}}]})
    if animations:
        doc["animations"] = animations
    doc.update({"accessors": b.accessors, "bufferViews": b.views, "buffers": [{"byteLength": len(bytes(b.bin)), "uri": uri}]})
    return doc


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
        attributes, indices = b.mesh(*geometry)
        meshes.append({"name": name, "primitives": [{"attributes": attributes, "indices": indices, "material": material}]})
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

        def write_bin(tmp):
            with open(tmp, "wb") as f:
                f.write(data)

        def write_gltf(tmp):
            with open(tmp, "w") as f:
                json.dump(gltf, f, indent=1)
                f.write("\n")

        write_atomic(bin_path, write_bin)
        write_atomic(out, write_gltf)
        print(f"{out} ({sum(a['count'] for a in gltf['accessors'] if a['type'] == 'SCALAR') // 3} triangles, buffer {bin_path})")
        return 0
    if len(argv) > 1 or (argv and argv[0].startswith("-")):
        print("usage: tools/make_gltf_scene.py [OUT.gltf] | --big TRIANGLES OUT.gltf", file=sys.stderr)
        return 2
    out = argv[0] if argv else os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "gltf", "glossy-slide.gltf"))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(build(), f, indent=1)
        f.write("\n")
    os.replace(tmp, out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

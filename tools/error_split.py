#!/usr/bin/env python3
"""Where a cached frame's error comes from: band limit, interpolation, record noise, per material (issue 24).

    tools/error_split.py [--scenes LIST] [--frame F] [--resolution WxH] [--spp N] [--sh-order N] [--reference mitsuba|pt]
        [--ref-spp N] [--out DIR] [--trc PATH] [--quiet]

For each scene it renders one frame in radiance mode with trc's defaults (the scene's bounces; `--sh-order` sets the
default run's order, trc's own default otherwise) and three variants, each of which removes one source of the cache's
error and keeps everything else:

- band limit: radiance records of the highest order the default run's strata resolve (--sh-order H, H = the default
  run's --hemisphere rows, 12 by default; docs/algorithms.md §2.1: M = max(hemisphere, order), so up to H the records
  gather the very same rays; only their SH projection has more bands). The records' radii come from the irradiance
  the coefficients imply (§2.5), whose even bands above the default order are small but not zero, so placement can
  differ slightly: the table gives both runs' record counts.
- interpolation: records at (nearly) every pixel: --min-spacing 1 --max-spacing 1 (every record's radius is one pixel
  footprint; §6.3 visits every pixel at the last spacing). 0.5 would put a record at every pixel that needs one but
  leaves a third of the lookups without a record in reach (path-traced fallbacks), so 1 is used; the table gives the
  records per pixel needing one and the fallbacks. --accuracy is left alone: it also sets the light samples (auto:
  round(4/a)), i.e. the direct light's noise.
- record noise: records gathered with about 4x the rays: --hemisphere 2H (M x round(pi M) strata: 24 x 75 = 1800
  against 12 x 38 = 456). More rays also change the harmonic mean distances, so radii and placement change a little.

Each variant's row gives the error removed (the default run's relMSE or FLIP minus the variant's) and, in brackets,
the variant's own; "residual" is the default's error minus the three removals (what none of them removes, e.g. the
per-pixel noise of direct light and of the reference; the parts need not add up: they interact). Per material: pixels
are grouped by the frame's `material.id` layer (the material most of a pixel's samples first hit, -1 where most
escape: docs/algorithms.md §8.4), named by stats.json "materials". relMSE is `trc diff`'s, (Y - Yref)^2 /
(Yref^2 + 0.01) on linear luminance, averaged over the group's pixels (the whole image's mean is checked against
`trc diff --json`); FLIP is LDR-FLIP of the sRGB frames (flip_evaluator, as tools/study.py), its per-pixel map
averaged over the group.

The reference: Mitsuba 3 (tools/mitsuba_scene.py, llvm_ad_rgb, seed 77) or trc pt (--seed 77) at --ref-spp, cached in
DIR/SCENE/WxH/ref-REFERENCE-SPP. Writes DIR/table.md (printed too) and DIR/table.json atomically, with the machine
(lscpu's model and vector ISA) and the date. Renders already in DIR are kept.

Options and defaults:
  --scenes LIST      (default every scenes/*.json of the shipped seven)
  --frame F          (default 0)
  --resolution WxH   (default 256x256)
  --spp N            the cached runs' samples per pixel (default 16)
  --sh-order N       the default run's SH order (default: trc's, 8)
  --reference R      mitsuba (default) or pt
  --ref-spp N        (default 1024)
  --out DIR          (default out/error-split)
  --trc PATH         trc executable (default build/release/trc)

Exit status 0, 2 on bad input (one line), 1 if a render fails.
"""

import datetime
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_util import TRC_LUMINANCE, InputError, Parser, machine, write_atomic, write_table  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = ",".join(f"scenes/{s}.json" for s in ["cornell-box", "diffuse-room", "flythrough", "ghosting", "glossy-spheres",
                                                "moving-light", "sliding-sphere"])
PARTS = ["band", "interp", "noise"]
PART_LABEL = {"band": "band limit", "interp": "interpolation", "noise": "record noise"}


def log(a, text):
    if not a.quiet:
        print(text, file=sys.stderr, flush=True)


def frame_exr(folder, frame):
    return os.path.join(folder, f"frame_{frame:04d}.exr")


def trc_render(a, scene, out, extra):
    """Renders a.frame into out unless out/stats.json says it is done; returns stats.json."""
    stats = os.path.join(out, "stats.json")
    if not (os.path.isfile(stats) and os.path.isfile(frame_exr(out, a.frame))):
        subprocess.run([a.trc, "render", scene, "--quiet", "--out", out, "--resolution", a.resolution, "--frames", str(a.frame)] + extra,
                       check=True)
    with open(stats) as f:
        return json.load(f)


def reference(a, scene, out):
    """The converged frame, rendered once into out."""
    if a.reference == "pt":
        trc_render(a, scene, out, ["--mode", "pt", "--spp", str(a.ref_spp), "--seed", "77"])
        return
    if os.path.isfile(os.path.join(out, "done.json")):
        return
    import mitsuba_scene as ms
    width, height = (int(v) for v in a.resolution.split("x"))
    mi, loaded, _ = ms.load_frame(scene, a.frame, a.ref_spp, None, (width, height), 77)  # None: the scene's bounces
    image, seconds = ms.render_loaded(mi, loaded, a.ref_spp, 77)
    ms.write_exr(frame_exr(out, a.frame), image)
    write_atomic(os.path.join(out, "done.json"), json.dumps({"mitsuba_spp": a.ref_spp, "seed": 77, "seconds": seconds}) + "\n")


def read_layers(path):
    """(colour (h, w, 3), material ids (h, w) or None) of an EXR."""
    import numpy as np
    import OpenEXR
    with OpenEXR.File(path) as f:
        ch = f.channels()
        colour = (np.asarray(ch["RGB"].pixels, np.float32)[:, :, :3] if "RGB" in ch
                  else np.stack([np.asarray(ch[c].pixels, np.float32) for c in "RGB"], axis=-1))
        material = np.asarray(ch["material.id"].pixels, np.float32).reshape(colour.shape[:2]) if "material.id" in ch else None
    return colour, material


def srgb(image):
    """trc's PNG encoding without the 8-bit rounding (as tools/study.py): clamp to [0, 1], sRGB OETF."""
    import numpy as np
    x = np.clip(np.nan_to_num(image, nan=0.0), 0.0, 1.0)
    return np.ascontiguousarray(np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055), dtype=np.float32)


def error_maps(a, test_path, ref):
    """(per-pixel relMSE, per-pixel LDR-FLIP) of test against ref = (linear, sRGB); the relMSE's mean is checked
    against trc diff --json."""
    import flip_evaluator as flip
    import numpy as np
    test, _ = read_layers(test_path)
    lum = np.asarray(TRC_LUMINANCE, np.float64)
    yt, yr = test.astype(np.float64) @ lum, ref[0].astype(np.float64) @ lum
    rel = (yt - yr) ** 2 / (yr * yr + 0.01)  # trc diff's relMSE per pixel (core/image/image_metrics.h)
    fmap, _, _ = flip.evaluate(ref[1], srgb(test), "LDR", inputsRGB=True, applyMagma=False)
    return rel, np.asarray(fmap, np.float64).reshape(rel.shape)


def check_relmse(a, test_path, ref_path, rel):
    r = subprocess.run([a.trc, "diff", test_path, ref_path, "--json"], check=True, capture_output=True, text=True)
    trc_rel = json.loads(r.stdout)["relmse"]
    if abs(trc_rel - float(rel.mean())) > 1e-5 * max(trc_rel, 1e-12) + 1e-9:
        raise RuntimeError(f"{test_path}: relMSE {rel.mean()} here, {trc_rel} by trc diff")


def material_types(scene_path):
    """name -> type of the scene's own materials (MTL materials of meshes are not listed)."""
    with open(scene_path) as f:
        mats = json.load(f).get("materials", {})
    return {name: m.get("type", "?") for name, m in mats.items()} if isinstance(mats, dict) else {}


def parse_args():
    p = Parser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenes", default=SCENES)
    p.add_argument("--frame", type=int, default=0)
    p.add_argument("--resolution", default="256x256")
    p.add_argument("--spp", type=int, default=16)
    p.add_argument("--sh-order", type=int)
    p.add_argument("--reference", choices=["mitsuba", "pt"], default="mitsuba")
    p.add_argument("--ref-spp", type=int, default=1024)
    p.add_argument("--out", default="out/error-split")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"))
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args()
    if not re.fullmatch(r"[1-9][0-9]*x[1-9][0-9]*", a.resolution):
        raise InputError(f"--resolution {a.resolution!r}: expected WxH, e.g. 256x256")
    for opt, v in [("--spp", a.spp), ("--ref-spp", a.ref_spp)]:
        if v < 1:
            raise InputError(f"{opt} {v}: at least 1")
    if a.sh_order is not None and not 1 <= a.sh_order <= 30:
        raise InputError(f"--sh-order {a.sh_order}: 1..30")
    if a.frame < 0:
        raise InputError(f"--frame {a.frame}: at least 0")
    if not os.access(a.trc, os.X_OK):
        raise InputError(f"{a.trc}: not an executable")
    scenes = [s if os.path.isabs(s) else os.path.join(ROOT, s) for s in a.scenes.split(",")]
    for s in scenes:
        if not os.path.isfile(s):
            raise InputError(f"{s}: no such scene")
        try:
            with open(s) as f:
                frames = int(json.load(f).get("frames", 1))
        except (ValueError, AttributeError) as e:
            raise InputError(f"{s}: not a trc scene ({e})")
        if a.frame >= frames:
            raise InputError(f"{s}: --frame {a.frame} out of range (the scene has frames 0..{frames - 1})")
    return a, scenes


def split_scene(a, scene):
    """The runs and the per-material split of one scene: a dict for table.json."""
    import numpy as np
    name = os.path.splitext(os.path.basename(scene))[0]
    base = os.path.join(a.out, name, a.resolution)
    ref_dir = os.path.join(base, f"ref-{a.reference}-{a.ref_spp}")
    log(a, f"{name}: {a.ref_spp}-spp {a.reference} reference")
    reference(a, scene, ref_dir)
    ref_path = frame_exr(ref_dir, a.frame)
    ref_lin, _ = read_layers(ref_path)
    ref = (ref_lin, srgb(ref_lin))
    common = ["--mode", "radiance", "--spp", str(a.spp)]
    order_opt = ["--sh-order", str(a.sh_order)] if a.sh_order else []
    tag = f"f{a.frame}-s{a.spp}" + (f"-o{a.sh_order}" if a.sh_order else "")
    log(a, f"{name}: default")
    runs = {"default": trc_render(a, scene, os.path.join(base, f"default-{tag}"), common + order_opt)}
    settings = runs["default"]["settings"]
    order, hemisphere = int(settings["sh_order"]), int(settings["hemisphere"])
    variants = {"band": ["--sh-order", str(min(30, max(order, hemisphere)))],
                "interp": order_opt + ["--min-spacing", "1", "--max-spacing", "1"],
                "noise": order_opt + ["--hemisphere", str(2 * hemisphere)]}
    for key, extra in variants.items():
        log(a, f"{name}: {PART_LABEL[key]} ({' '.join(extra)})")
        runs[key] = trc_render(a, scene, os.path.join(base, f"{key}-{tag}"), common + extra)
    # trc pt at the same spp: the error of the per-pixel part alone (camera samples and direct light, no cache), which
    # the residual is to be compared with.
    log(a, f"{name}: trc pt at {a.spp} spp")
    runs["pt"] = trc_render(a, scene, os.path.join(base, f"pt-f{a.frame}-s{a.spp}"), ["--mode", "pt", "--spp", str(a.spp)])
    dirs = {"default": f"default-{tag}", **{k: f"{k}-{tag}" for k in PARTS}, "pt": f"pt-f{a.frame}-s{a.spp}"}
    _, material = read_layers(frame_exr(os.path.join(base, dirs["default"]), a.frame))
    if material is None:
        raise InputError(f"{frame_exr(os.path.join(base, dirs['default']), a.frame)}: no material.id layer (a trc from before it?)")
    names = runs["default"].get("materials", [])
    maps = {}
    for key, d in dirs.items():
        path = frame_exr(os.path.join(base, d), a.frame)
        _, m = read_layers(path)
        if m is None or not np.array_equal(m, material):
            raise RuntimeError(f"{path}: its material layer differs from the default run's")
        maps[key] = error_maps(a, path, ref)
        check_relmse(a, path, ref_path, maps[key][0])
    types = material_types(scene)
    groups = [("all", np.ones(material.shape, bool))]
    for mid in sorted(set(int(v) for v in np.unique(material))):
        label = "(escaped)" if mid < 0 else names[mid] if mid < len(names) else f"#{mid}"
        if mid >= 0 and label in types:
            label += f" ({types[label]})"
        groups.append((label, material == mid))
    rows = []
    for label, mask in groups:
        row = {"material": label, "pixels": int(mask.sum())}
        for metric, i in [("relmse", 0), ("flip", 1)]:
            own = {k: float(maps[k][i][mask].mean()) for k in maps}
            row[metric] = {"default": own["default"], **{k: {"removed": own["default"] - own[k], "own": own[k]} for k in PARTS},
                           "residual": own["default"] - sum(own["default"] - own[k] for k in PARTS), "pt": own["pt"]}
        rows.append(row)

    def run_info(s):
        f = s["frames"][0]
        return {"records": f.get("records_created", 0), "radiance_records": f.get("radiance_records", 0),
                "pixels_needing_record": f.get("pixels_needing_record", 0.0),
                "fallbacks": f.get("irradiance_lookups", {}).get("fallbacks", 0) + f.get("radiance_lookups", {}).get("fallbacks", 0),
                "lookups": f.get("irradiance_lookups", {}).get("lookups", 0) + f.get("radiance_lookups", {}).get("lookups", 0),
                "seconds": s.get("total_seconds", 0.0), "sh_order": s["settings"]["sh_order"], "hemisphere": s["settings"]["hemisphere"]}
    # The pixels that ask for a record (§6.3): a non-emitter first hit. MTL materials (no type here) count as asking.
    emitters = [i for i, n in enumerate(names) if types.get(n) == "emitter"]
    asking = int(((material >= 0) & ~np.isin(material, emitters)).sum())
    return {"scene": name, "pixels": int(material.size), "pixels_asking": asking, "sh_order": order, "hemisphere": hemisphere,
            "variants": {k: " ".join(v) for k, v in variants.items()}, "runs": {k: run_info(s) for k, s in runs.items()}, "rows": rows}


def table_lines(a, results, when):
    ref = f"{a.ref_spp}-spp {'Mitsuba 3 (llvm_ad_rgb)' if a.reference == 'mitsuba' else 'trc pt'}"
    lines = [f"Frame {a.frame}, {a.resolution}, {a.spp} spp, the scene's bounces, radiance mode"
             f"{f', --sh-order {a.sh_order}' if a.sh_order else ''}, against a {ref} frame; {machine()}; {when}", "",
             "Each part: the error that change removes (the default's minus the variant's), and (in brackets) the variant's own; "
             "pt: trc pt's own error at the same spp.", ""]
    for metric, label, digits in [("relmse", "relMSE", 5), ("flip", "LDR-FLIP", 4)]:
        lines += [f"{label}:", "",
                  "| scene | material | pixels | default | band limit | interpolation | record noise | residual | pt |",
                  "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
        for r in results:
            for row in r["rows"]:
                m = row[metric]
                lines.append(f"| {r['scene']} | {row['material']} | {row['pixels']} | {m['default']:.{digits}f} | "
                             + " | ".join(f"{m[k]['removed']:.{digits}f} ({m[k]['own']:.{digits}f})" for k in PARTS)
                             + f" | {m['residual']:.{digits}f} | {m['pt']:.{digits}f} |")
        lines.append("")
    lines += ["Runs (records created; records per pixel that asks for one, i.e. whose first hit is no emitter; lookups without a record in reach, path traced; seconds):", "",
              "| scene | default (order, hemisphere) | band limit | interpolation | record noise |", "|---|---|---|---|---|"]
    for r in results:
        cells = []
        for k in ["default"] + PARTS:
            ri = r["runs"][k]
            need = r["pixels_asking"]
            cells.append(f"{ri['records']} rec, {ri['records'] / need if need else 0:.2f}/px, {ri['fallbacks']} fb, {ri['seconds']:.1f} s"
                         + (f" (order {ri['sh_order']}, M {ri['hemisphere']})" if k in ("default", "band", "noise") else ""))
        lines.append(f"| {r['scene']} | " + " | ".join(cells) + " |")
    return lines


def main():
    try:
        a, scenes = parse_args()
    except InputError as e:
        print(f"error_split.py: {e}", file=sys.stderr)
        return 2
    try:
        results = [split_scene(a, s) for s in scenes]
    except InputError as e:
        print(f"error_split.py: {e}", file=sys.stderr)
        return 2
    except (subprocess.CalledProcessError, RuntimeError) as e:
        print(f"error_split.py: {e}", file=sys.stderr)
        return 1
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines = table_lines(a, results, when)
    write_table(a.out, lines)
    write_atomic(os.path.join(a.out, "table.json"), json.dumps({"machine": machine(), "date": when, "frame": a.frame, "resolution": a.resolution,
                                                                "spp": a.spp, "sh_order": a.sh_order, "reference": a.reference,
                                                                "ref_spp": a.ref_spp, "scenes": results}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""One self-contained HTML report of a trc output folder: `tools/report OUT_DIR [--ref REF_DIR] [--out FILE.html]`.

The kind of folder is told by its files:
  compare     compare.json, diffuse.exr, radiance.exr, reference.exr (`trc compare`)
  study       results.csv and summary.md (`tools/study`)
  validate    results.json, trc/ and mitsuba/ (`tools/validate_reference.py`)
  sequence    stats.json with "frames" and OUT_DIR/frame_NNNN.exr (`trc render`; `tools/farm` when stats.json has
              "farm"); --ref REF_DIR names a reference sequence (the same frame_NNNN.exr files) to compare with
The page (default OUT_DIR/report.html) holds everything: HDR images as zlib-deflated float16 RGB the page's own
script tone-maps into canvases at the exposure its header sets (trc's PNG transfer: 2^stops, clamp, sRGB), LDR
images (heat maps, block maps, records overlays, the study's plots) as PNG data URIs, the plots as inline SVG.
Page style and script: tools/report_page.css, tools/report_page.js. No network, no server, no library.

Exit status: 0, 2 on bad input (one line naming the file and key; nothing written), 1 on failure.
"""

import argparse
import base64
import csv
import html
import io
import json
import math
import os
import re
import sys
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flicker  # noqa: E402
import study  # noqa: E402  (srgb, as_number; it also keeps FLIP's OpenMP to one thread)
import study_plots  # noqa: E402
import validate_reference as vr  # noqa: E402
from tool_util import TRC_LUMINANCE, InputError, Parser, write_atomic  # noqa: E402

PROG = "report.py"
HERE = os.path.dirname(os.path.abspath(__file__))
RECORDS_PNG = re.compile(r"records.*\.png")
LUM = np.array(TRC_LUMINANCE)


def log(args, text):
    if not args.quiet:
        print(f"{PROG}: {text}", file=sys.stderr, flush=True)


# ---------------------------------------------------------------- input

def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file")
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot read ({e})")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e})")


def get(doc, key, path, kind=float, optional=False):
    """doc's value at the dotted key ("modes.diffuse.seconds", "frames.2.seconds"), checked against kind
    (float: any finite number; int; str; dict; list); InputError naming the file and the key."""
    v = doc
    for part in key.split("."):
        if isinstance(v, list) and part.isdigit() and int(part) < len(v):
            v = v[int(part)]
        elif isinstance(v, dict) and part in v:
            v = v[part]
        else:
            if optional:
                return None
            raise InputError(f"{path}: no key '{key}'")
    ok = {float: lambda x: isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x),
          int: lambda x: isinstance(x, int) and not isinstance(x, bool),
          str: lambda x: isinstance(x, str), dict: lambda x: isinstance(x, dict), list: lambda x: isinstance(x, list)}[kind]
    if not ok(v):
        raise InputError(f"{path}: key '{key}' is not {'a number' if kind is float else 'an integer' if kind is int else 'a ' + kind.__name__}")
    return v


def detect(folder):
    """The kind of output folder (compare, study, validate, sequence); InputError when it is none of them."""
    if not os.path.isdir(folder):
        raise InputError(f"{folder}: not a directory")
    has = lambda name: os.path.exists(os.path.join(folder, name))  # noqa: E731
    if has("compare.json"):
        return "compare"
    if has("results.csv") and has("summary.md"):
        return "study"
    if has("results.json") and os.path.isdir(os.path.join(folder, "trc")) and os.path.isdir(os.path.join(folder, "mitsuba")):
        return "validate"
    if has("stats.json"):
        return "sequence"
    raise InputError(f"{folder}: not a trc output folder (no compare.json, results.csv + summary.md, "
                     "results.json + trc/ + mitsuba/, or stats.json)")


# ---------------------------------------------------------------- images

def tone_map(rgb, exposure=0.0):
    """uint8 (h, w, 3): trc's PNG preview (2^exposure, clamp, sRGB transfer, rounded)."""
    return np.rint(255.0 * study.srgb(np.asarray(rgb, np.float64) * 2.0 ** exposure)).astype(np.uint8)


def png_uri(rgb8):
    from PIL import Image
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgb8, np.uint8), "RGB").save(buf, "PNG")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def hdr_payload(rgb):
    """The page's HDR image: base64 of zlib(uint16 w, uint16 h, float16 RGB rows), little-endian."""
    rgb = np.nan_to_num(np.asarray(rgb, np.float64), nan=0.0, posinf=65504.0, neginf=-65504.0)
    h, w = rgb.shape[:2]
    if w > 65535 or h > 65535:
        raise InputError(f"image of {w}x{h} pixels is too large for the page")
    raw = np.array([w, h], "<u2").tobytes() + np.clip(rgb, -65504.0, 65504.0).astype("<f2").tobytes()
    return base64.b64encode(zlib.compress(raw, 6)).decode("ascii")


HEAT_STOPS = np.array([(0, 0, 0), (0.05, 0.1, 0.8), (0.85, 0.1, 0.1), (1.0, 0.9, 0.1), (1, 1, 1)])


def relmse_map(test, ref):
    """Per-pixel (Yt - Yr)^2 / (Yr^2 + 0.01) on trc's luminance, and trc's error heat map of it (uint8 RGB,
    core/image/image_metrics.cpp errorHeatmap: log10 from 1e-4, black, through blue, red, yellow to 1, white)."""
    yt, yr = test @ LUM, ref @ LUM
    e = (yt - yr) ** 2 / (yr * yr + 0.01)
    t = np.clip((np.log10(np.maximum(e, 1e-12)) + 4.0) / 4.0, 0.0, 1.0) * 4.0
    k = np.minimum(3, t.astype(int))
    colour = HEAT_STOPS[k] + (t - k)[..., None] * (HEAT_STOPS[k + 1] - HEAT_STOPS[k])
    return e, tone_map(colour)


def flip_map(test, ref):
    """(mean LDR-FLIP, uint8 magma map) as tools/study measures it (frames clamped and sRGB-encoded)."""
    import flip_evaluator
    m, mean, _ = flip_evaluator.evaluate(study.srgb(ref), study.srgb(test), "LDR", inputsRGB=True, applyMagma=True)
    return float(mean), np.rint(255.0 * np.clip(m, 0.0, 1.0)).astype(np.uint8)


def read_png(path):
    from PIL import Image
    try:
        with Image.open(path) as im:
            return np.asarray(im.convert("RGB"))
    except Exception as e:  # Pillow raises many kinds
        raise InputError(f"{path}: cannot read PNG ({e})")


# ---------------------------------------------------------------- the page

def esc(x):
    return html.escape(str(x), quote=True)


def fmt(v):
    if isinstance(v, bool) or v is None:
        return "–" if v is None else str(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return f"{v:.4g}"
    return esc(v)


class Page:
    """The images, sequences and HTML of one report."""

    def __init__(self, title, folder):
        self.title, self.folder = title, folder
        self.images, self.sequences, self.parts = {}, {}, []

    def rel(self, path):
        return os.path.relpath(path, self.folder)

    def hdr(self, key, rgb, label, exr=()):
        """Registers an HDR image; exr: the EXR file it is, or the files it is the mean of (for the browser test)."""
        exr = [exr] if isinstance(exr, str) else list(exr)
        self.images[key] = {"label": label, "hdr": hdr_payload(rgb), "exr": [self.rel(e) for e in exr],
                            "size": (rgb.shape[1], rgb.shape[0])}
        return key

    def ldr(self, key, rgb8, label, cls="ldr", file=None):
        """Registers an LDR image; returns its <img> (the page decodes it from there, so place it once).
        file: the PNG it shows, if it is one (for the browser test)."""
        h, w = rgb8.shape[:2]
        self.images[key] = {"label": label, "ldr": True, "size": (w, h)}
        src = f' data-file="{esc(self.rel(file))}"' if file else ""
        return (f'<img class="{cls}" data-image="{esc(key)}" data-width="{w}" data-height="{h}"{src} alt="{esc(label)}" '
                f'style="width:{w * scale_for(w)}px;height:{h * scale_for(w)}px" src="{png_uri(rgb8)}">')

    def label(self, src):
        if src.startswith("seq:"):
            return self.sequences[src[4:]]["label"]
        return self.images[src]["label"]

    def size(self, src):
        return self.sequences[src[4:]]["size"] if src.startswith("seq:") else self.images[src]["size"]

    def view(self, src, caption=None):
        w, h = self.size(src)
        k = scale_for(w)
        return (f'<figure><canvas class="view" data-src="{esc(src)}" data-scale="{k}" width="{w}" height="{h}" '
                f'style="width:{w * k}px;height:{h * k}px"></canvas>'
                f'<figcaption>{esc(caption or self.label(src))}</figcaption></figure>')

    def wipe(self, sources, a, b, title="Slider"):
        w, h = self.size(sources[0])
        k = scale_for(w)
        opts = lambda sel: "".join(f'<option value="{esc(s)}"{" selected" if s == sel else ""}>{esc(self.label(s))}</option>'  # noqa: E731
                                   for s in sources)
        return (f'<div class="wipe"><h3>{esc(title)}</h3><div class="controls">'
                f'<label>left <select class="wipe-a">{opts(a)}</select></label>'
                f'<label>right <select class="wipe-b">{opts(b)}</select></label>'
                f'<input class="wipe-pos" type="range" min="0" max="1000" value="500" aria-label="slider position">'
                f'<span class="wipe-label note"></span></div>'
                f'<div class="wipe-frame"><canvas class="wipe-canvas" data-scale="{k}" width="{w}" height="{h}" '
                f'style="width:{w * k}px;height:{h * k}px"></canvas><div class="wipe-line"></div></div></div>')

    def zoom(self, sources):
        w, h = self.size(sources[0])
        size = max(4, min(16, w, h))
        cans = "".join(f'<figure><canvas class="zoom" data-src="{esc(s)}" width="192" height="192"></canvas>'
                       f'<figcaption>{esc(self.label(s))}</figcaption></figure>' for s in sources)
        sizes = "".join(f'<option{" selected" if z == size else ""}>{z}</option>' for z in (4, 8, 16, 32, 64) if z <= max(w, h))
        return (f'<section class="zoom-block"><h2>Zoom</h2><div class="controls">'
                f'<label>x <input class="zoom-x" type="number" min="0" max="{w - 1}" value="{w // 2}"></label>'
                f'<label>y <input class="zoom-y" type="number" min="0" max="{h - 1}" value="{h // 2}"></label>'
                f'<label>size <select class="zoom-size">{sizes}</select></label><span class="zoom-label note"></span></div>'
                f'<div class="row">{cans}</div></section>')

    def add(self, text):
        self.parts.append(text)

    def html(self, controls=True):
        data = {"images": {k: {kk: vv for kk, vv in v.items() if kk in ("label", "hdr", "exr")} for k, v in self.images.items()},
                "sequences": {k: {"frames": v["frames"], "images": v["images"], "label": v["label"]} for k, v in self.sequences.items()}}
        with open(os.path.join(HERE, "report_page.css")) as f:
            css = f.read()
        with open(os.path.join(HERE, "report_page.js")) as f:
            js = f.read()
        exposure = ('<label>exposure <input id="exposure" type="range" min="-10" max="10" step="0.25" value="0">'
                    '<span id="exposure-value">+0.00 stops</span></label><button id="exposure-reset">0</button>'
                    '<span class="note">HDR images are tone-mapped in the page as trc\'s PNG previews are</span>'
                    if controls and any("hdr" in v for v in self.images.values()) else "")
        payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
        return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                f"<title>{esc(self.title)}</title><style>{css}</style></head>\n<body>"
                f'<header class="bar"><h1>{esc(self.title)}</h1>{exposure}</header>'
                f'<main><p id="page-error" class="error"></p>{"".join(self.parts)}</main>\n'
                f'<script type="application/json" id="trc-data">{payload}</script>\n<script>{js}</script></body></html>\n')


def scale_for(w):
    """CSS magnification of an image w pixels wide: small test images are drawn up to about 256 px."""
    return max(1, min(8, 256 // max(w, 1)))


def num(value, file, key, derived=None):
    """A table cell with a number; the browser test checks data-value against FILE's KEY (or the derivation)."""
    attrs = f'data-file="{esc(file)}" data-key="{esc(key)}"' if file else f'data-derived="{esc(derived)}"'
    return f'<td class="num" {attrs} data-value="{esc(repr(value))}">{fmt(value)}</td>'


def table(head, rows, cls=""):
    th = "".join(f"<th>{h}</th>" for h in head)
    return f'<table class="{cls}"><thead><tr>{th}</tr></thead><tbody>{"".join(rows)}</tbody></table>'


def kv_table(items):
    return table(["", ""], [f"<tr><th>{esc(k)}</th>{v if v.startswith('<td') else '<td>' + v + '</td>'}</tr>" for k, v in items])


def settings_details(settings):
    rows = [f"<tr><th>{esc(k)}</th><td>{esc(json.dumps(v))}</td></tr>" for k, v in sorted(settings.items())]
    return f"<details><summary>settings (stats.json)</summary>{table(['setting', 'value'], rows)}</details>"


# ---------------------------------------------------------------- SVG plots

def svg_plot(series, xlabel, ylabel, logx=False, logy=False, width=460, height=300, marker_xs=None, title=""):
    """A small SVG plot. series: [{label, colour, points: [(x, y, tooltip, style)], line: "step"|"line"|None,
    line_points: [(x, y)], dash}] with style "" (filled), "hollow" or "default" (ringed and labelled).
    marker_xs: frame values for the frame marker line (the page moves it to the current frame)."""
    ml, mr, mt, mb = 58, 12, 22, 38
    pts = [(p[0], p[1]) for s in series for p in s["points"] + [(*q, "", "") for q in s.get("line_points", [])]]
    pts = [(x, y) for x, y in pts if (x > 0 or not logx) and (y > 0 or not logy) and math.isfinite(x) and math.isfinite(y)]
    if not pts:
        return f'<p class="note">{esc(title)}: nothing to plot</p>'
    tx = (lambda v: math.log10(v)) if logx else (lambda v: v)
    ty = (lambda v: math.log10(v)) if logy else (lambda v: v)
    xs, ys = [tx(x) for x, _ in pts], [ty(y) for _, y in pts]
    if marker_xs:
        xs += [tx(x) for x in marker_xs]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    if not logy and y0 > 0:
        y0 = 0.0
    padx, pady = (x1 - x0) * 0.05 or 0.5, (y1 - y0) * 0.08 or (abs(y1) * 0.1 or 0.5)
    x0, x1, y0, y1 = x0 - padx, x1 + padx, y0 - (pady if logy or y0 < 0 else 0), y1 + pady
    px = lambda v: ml + (tx(v) - x0) / (x1 - x0) * (width - ml - mr)  # noqa: E731
    py = lambda v: height - mb - (ty(v) - y0) / (y1 - y0) * (height - mt - mb)  # noqa: E731
    out = [f'<svg class="plot" xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">',
           f'<text x="{width / 2}" y="14" text-anchor="middle" font-weight="bold">{esc(title)}</text>']
    for lo, hi, log_, is_x in ((x0, x1, logx, True), (y0, y1, logy, False)):
        for v in ticks(lo, hi, log_):
            if is_x:
                X = px(v)
                out.append(f'<line x1="{X:.1f}" x2="{X:.1f}" y1="{mt}" y2="{height - mb}" stroke="#eee"/>'
                           f'<text x="{X:.1f}" y="{height - mb + 13}" text-anchor="middle">{tick_label(v)}</text>')
            else:
                Y = py(v)
                out.append(f'<line x1="{ml}" x2="{width - mr}" y1="{Y:.1f}" y2="{Y:.1f}" stroke="#eee"/>'
                           f'<text x="{ml - 4}" y="{Y + 3:.1f}" text-anchor="end">{tick_label(v)}</text>')
    out.append(f'<rect x="{ml}" y="{mt}" width="{width - ml - mr}" height="{height - mt - mb}" fill="none" stroke="#999"/>'
               f'<text x="{(ml + width - mr) / 2}" y="{height - 6}" text-anchor="middle">{esc(xlabel)}</text>'
               f'<text transform="translate(12 {(mt + height - mb) / 2}) rotate(-90)" text-anchor="middle">{esc(ylabel)}</text>')
    for s in series:
        lp = [(x, y) for x, y in s.get("line_points", []) if (x > 0 or not logx) and (y > 0 or not logy)]
        if s.get("line") and lp:
            if s["line"] == "step":  # matplotlib's step(where="post")
                coords = []
                for i, (x, y) in enumerate(lp):
                    if i:
                        coords.append((px(x), py(lp[i - 1][1])))
                    coords.append((px(x), py(y)))
            else:
                coords = [(px(x), py(y)) for x, y in lp]
            dash = f' stroke-dasharray="{s["dash"]}"' if s.get("dash") else ""
            out.append(f'<polyline fill="none" stroke="{s["colour"]}" stroke-width="1.4"{dash} points="'
                       + " ".join(f"{a:.1f},{b:.1f}" for a, b in coords) + '"/>')
        for x, y, tip, style in s["points"]:
            if (logx and x <= 0) or (logy and y <= 0):
                continue
            X, Y = px(x), py(y)
            fill = "none" if style == "hollow" else s["colour"]
            out.append(f'<circle cx="{X:.1f}" cy="{Y:.1f}" r="3.5" fill="{fill}" stroke="{s["colour"]}"><title>{esc(tip)}</title></circle>')
            if style == "default":
                out.append(f'<circle class="default-mark" cx="{X:.1f}" cy="{Y:.1f}" r="8" fill="none" stroke="#000" stroke-width="1.5">'
                           f'<title>{esc(tip)}</title></circle><text x="{X + 10:.1f}" y="{Y - 8:.1f}" font-weight="bold">default</text>')
    if marker_xs:
        xs_attr = " ".join(f"{px(x):.1f}" for x in marker_xs)
        X = px(marker_xs[0])
        out.append(f'<line class="frame-marker" data-xs="{xs_attr}" x1="{X:.1f}" x2="{X:.1f}" y1="{mt}" y2="{height - mb}" '
                   f'stroke="#d00" stroke-width="1"/>')
    out.append("</svg>")
    legend = "".join(f'<span><i style="background:{s["colour"]}"></i>{esc(s["label"])}</span>' for s in series)
    return f'<figure style="max-width:{width}px">{"".join(out)}<figcaption class="legend">{legend}</figcaption></figure>'


def ticks(lo, hi, log_):
    """Tick values between lo and hi, given in plot units (log10 of the value on a log axis): decades, with 2 and 5
    when the range is short, or 1, 2, 5 steps on a linear axis."""
    if log_:
        d0, d1 = math.floor(lo), math.ceil(hi)
        steps = (1, 2, 5) if d1 - d0 <= 3 else (1,)
        return [m * 10.0 ** d for d in range(d0, d1 + 1) for m in steps if lo <= math.log10(m * 10.0 ** d) <= hi]
    span = hi - lo
    step = 10 ** math.floor(math.log10(span / 5)) if span > 0 else 1
    for m in (1, 2, 5, 10):
        if span / (step * m) <= 6:
            step *= m
            break
    first = math.ceil(lo / step) * step
    return [first + i * step for i in range(int((hi - first) / step + 1e-9) + 1)]


def tick_label(v):
    return f"{v:.3g}" if abs(v) < 1e4 else f"{v:.0e}"


# ---------------------------------------------------------------- compare

def compare_report(args, folder):
    cj_path, st_path = os.path.join(folder, "compare.json"), os.path.join(folder, "stats.json")
    cj = load_json(cj_path)
    st = load_json(st_path) if os.path.exists(st_path) else {}
    scene, frame = get(cj, "scene", cj_path, str), get(cj, "frame", cj_path, int)
    res = get(cj, "resolution", cj_path, list)
    imgs = {}
    for name in ("diffuse", "radiance", "reference"):
        p = os.path.join(folder, name + ".exr")
        if not os.path.exists(p):
            raise InputError(f"{p}: no such file (a trc compare folder holds diffuse.exr, radiance.exr, reference.exr)")
        imgs[name] = flicker.read_exr(p)
        if imgs[name].shape[1] != get(cj, "resolution.0", cj_path, int) or imgs[name].shape[0] != get(cj, "resolution.1", cj_path, int):
            raise InputError(f"{p}: {imgs[name].shape[1]}x{imgs[name].shape[0]}, but {cj_path} says resolution {res}")
    ref_kind = get(cj, "reference", cj_path, str)
    ref_desc = f"pt {get(cj, 'ref_spp', cj_path, int)} spp" if ref_kind == "pt" else ref_kind
    ref_label = f"reference ({ref_desc})"
    h, w = imgs["diffuse"].shape[:2]
    page = Page(f"trc compare: {scene} frame {frame}", folder)
    labels = {"diffuse": "diffuse mode", "radiance": "radiance mode", "reference": ref_label}
    for name, img in imgs.items():
        page.hdr(name, img, labels[name], os.path.join(folder, name + ".exr"))
    log(args, "error maps (relMSE, FLIP)")
    heat, flips = {}, {}
    for name in ("diffuse", "radiance"):
        _, hm = relmse_map(imgs[name], imgs["reference"])
        flips[name], fm = flip_map(imgs[name], imgs["reference"])
        heat[name] = (page.ldr(f"relmse-{name}", hm, f"relMSE {labels[name]}"), page.ldr(f"flip-{name}", fm, f"FLIP {labels[name]}"))
    overlays = sorted(f for f in os.listdir(folder) if RECORDS_PNG.fullmatch(f))
    overlay_html = []
    for f in overlays:
        rgb8 = read_png(os.path.join(folder, f))
        key = "overlay-" + f
        overlay_html.append(f"<figure>{page.ldr(key, rgb8, 'records overlay ' + f, file=os.path.join(folder, f))}<figcaption>{esc(f)}</figcaption></figure>")
    sources = ["diffuse", "radiance", "reference", "relmse-diffuse", "relmse-radiance", "flip-diffuse", "flip-radiance"]
    sources += ["overlay-" + f for f in overlays if page.images["overlay-" + f]["size"] == (w, h)]

    page.add(f'<section><p>{esc(scene)}, frame {frame}, {w}x{h}; reference: {esc(ref_desc)}; '
             f'trc {esc(st.get("trc_version", "?"))}. Click an image to zoom there.</p>'
             f'<div class="row">{page.view("diffuse")}{page.view("radiance")}{page.view("reference")}</div></section>')
    page.add(f"<section>{page.wipe(sources, 'radiance', 'reference', 'Slider: any two images')}</section>")
    page.add('<section><h2>Error maps</h2><p class="note">relMSE per pixel, (Y − Y<sub>ref</sub>)² / (Y<sub>ref</sub>² + 0.01), '
             'log scale 10⁻⁴ (black) … 1 (white), as trc compare draws it; LDR-FLIP (flip_evaluator, magma) of the frames '
             'clamped to [0, 1] and sRGB-encoded, as tools/study measures it.</p><div class="row">'
             + "".join(f"<figure>{heat[n][0]}<figcaption>relMSE, {labels[n]}</figcaption></figure>" for n in heat)
             + "".join(f"<figure>{heat[n][1]}<figcaption>FLIP, {labels[n]} (mean {flips[n]:.4g})</figcaption></figure>" for n in heat)
             + "</div></section>")
    page.add(page.zoom(["diffuse", "radiance", "reference", "relmse-diffuse", "relmse-radiance"]))

    rows = []
    for name in ("diffuse", "radiance"):
        k = f"modes.{name}"
        rows.append(f"<tr><th>{name}</th>" + "".join(num(get(cj, f"{k}.{c}", cj_path), "compare.json", f"{k}.{c}") for c in
                    ("seconds", "irradiance_records", "radiance_records", "relmse_all", "relmse_glossy", "relmse_diffuse", "rmse"))
                    + num(flips[name], None, None, f"flip:{name}") + "</tr>")
    rows.append("<tr><th>radiance / diffuse</th>" + num(get(cj, "ratios.seconds", cj_path), "compare.json", "ratios.seconds")
                + "<td></td><td></td><td></td>" + num(get(cj, "ratios.relmse_glossy", cj_path), "compare.json", "ratios.relmse_glossy")
                + "<td></td><td></td><td></td></tr>")
    page.add("<section><h2>Errors and times</h2>"
             + table(["mode", "seconds (plan + frame)", "irradiance records", "radiance records", "relMSE all", "relMSE glossy",
                      "relMSE diffuse", "RMSE", "mean FLIP (this report)"], rows)
             + kv_table([("glossy pixels", num(get(cj, "glossy_pixels", cj_path, int), "compare.json", "glossy_pixels")),
                         ("diffuse pixels", num(get(cj, "diffuse_pixels", cj_path, int), "compare.json", "diffuse_pixels"))]
                        + ([("total seconds (stats.json)", num(get(st, "total_seconds", st_path), "stats.json", "total_seconds")),
                            ("peak RSS MB (stats.json)", num(get(st, "peak_rss_mb", st_path), "stats.json", "peak_rss_mb"))] if st else []))
             + "</section>")
    if overlay_html:
        page.add(f'<section><h2>Records overlay</h2><p class="note">trc render --debug-records: irradiance records red, '
                 f'radiance records blue (temporal: green long to red short life).</p><div class="row">{"".join(overlay_html)}</div></section>')
    else:
        page.add('<section><h2>Records overlay</h2><p class="note">none: trc compare draws no records. '
                 f'Add one with <code>trc render {esc(scene)} --mode radiance --frames {frame} --resolution {w}x{h} '
                 f'--out /tmp/x --debug-records {esc(folder)}/records.png</code> (with the compare run\'s options) '
                 'and make the report again.</p></section>')
    if st.get("settings"):
        page.add(f"<section>{settings_details(get(st, 'settings', st_path, dict))}</section>")
    return page


# ---------------------------------------------------------------- sequences (trc render, tools/farm)

def sequence_report(args, folder, ref):
    st_path = os.path.join(folder, "stats.json")
    st = load_json(st_path)
    frames_doc = get(st, "frames", st_path, list)
    if not frames_doc:
        raise InputError(f"{st_path}: key 'frames' is empty")
    numbers = [get(st, f"frames.{i}.frame", st_path, int) for i in range(len(frames_doc))]
    on_disk = flicker.frame_numbers(folder)
    missing = sorted(set(numbers) - set(on_disk))
    if missing:
        raise InputError(f"{flicker.frame_path(folder, missing[0])}: no such file ({st_path} lists frame {missing[0]})")
    farm = st.get("farm")
    kind = "tools/farm" if farm is not None else "trc render"
    page = Page(f"{kind}: {st.get('scene', folder)}, frames {numbers[0]}–{numbers[-1]}", folder)
    log(args, f"reading {len(numbers)} frames")
    test = []
    for i, f in enumerate(numbers):
        p = flicker.frame_path(folder, f)
        img = flicker.read_exr(p)
        if test:
            flicker.require_same_size(img, p, test[0], flicker.frame_path(folder, numbers[0]))
        test.append(img)
        page.hdr(f"f{f}", img, f"frame {f}", p)
    h, w = test[0].shape[:2]
    page.sequences["test"] = {"frames": numbers, "images": [f"f{f}" for f in numbers], "label": "rendered", "size": (w, h)}
    metrics = None
    if ref is not None:
        have = set(flicker.frame_numbers(ref))
        lack = [f for f in numbers if f not in have]
        if lack:
            raise InputError(f"{flicker.frame_path(ref, lack[0])}: no such file (--ref must hold every frame {st_path} lists)")
        for f in numbers:
            p = flicker.frame_path(ref, f)
            img = flicker.read_exr(p)
            flicker.require_same_size(img, p, test[0], flicker.frame_path(folder, numbers[0]))
            page.hdr(f"r{f}", img, f"reference frame {f}", p)
        page.sequences["ref"] = {"frames": numbers, "images": [f"r{f}" for f in numbers], "label": "reference", "size": (w, h)}
        log(args, "flicker against the reference")
        metrics = flicker.sequence_metrics(folder, ref, numbers)
    jumps = [None] + [flicker.rms(test[i] - test[i - 1]) for i in range(1, len(test))]

    temporal = st.get("temporal") or {}
    facts = [("scene", esc(st.get("scene", "?"))), ("mode", esc(st.get("mode", "?"))),
             ("temporal", esc(f"{temporal.get('mode', '–')}: {temporal.get('why', '')}")),
             ("frames", f"{numbers[0]}–{numbers[-1]} ({len(numbers)})"), ("resolution", f"{w}x{h}"),
             ("total seconds", num(get(st, "total_seconds", st_path), "stats.json", "total_seconds"))]
    if "seconds_shading_plan" in st:
        facts.append(("shading plan seconds", num(get(st, "seconds_shading_plan", st_path), "stats.json", "seconds_shading_plan")))
    if "peak_rss_mb" in st:
        facts.append(("peak RSS MB", num(get(st, "peak_rss_mb", st_path), "stats.json", "peak_rss_mb")))
    if farm is not None:
        for k in ("workers", "tasks", "seconds_pass1", "records_file_bytes"):
            if k in farm:
                facts.append((f"farm {k}", num(get(st, f"farm.{k}", st_path), "stats.json", f"farm.{k}")))
        facts.append(("farm job", esc(farm.get("job", "?"))))
    if metrics is not None:
        facts += [("flicker (mean e_t)", num(metrics["flicker"], None, None, "flicker")),
                  ("max jump, rendered", num(metrics["max_jump_test"], None, None, "max_jump_test")),
                  ("max jump, reference", num(metrics["max_jump_reference"], None, None, "max_jump_reference"))]
    page.add(f"<section>{kv_table(facts)}</section>")

    views = page.view("seq:test", "rendered") + (page.view("seq:ref", "reference") if ref is not None else "")
    fps = "".join(f'<option{" selected" if v == 5 else ""}>{v}</option>' for v in (1, 2, 5, 10, 24, 30))
    page.add(f'<section><h2>Frames</h2><div class="controls"><button class="play" data-seq="test">play</button>'
             f'<input class="scrubber" data-seq="test" type="range" min="0" max="{len(numbers) - 1}" value="0" aria-label="frame">'
             f'<span class="frame-label" data-seq="test"></span><label>fps <select class="fps" data-seq="test">{fps}</select></label></div>'
             f'<div class="row">{views}</div></section>')
    if ref is not None:
        page.add(f"<section>{page.wipe(['seq:test', 'seq:ref'], 'seq:test', 'seq:ref', 'Slider: rendered | reference')}</section>")
        page.add(page.zoom(["seq:test", "seq:ref"]))
    else:
        page.add(page.zoom(["seq:test"]))

    def val(i, key):
        return get(st, f"frames.{i}.{key}", st_path, optional=True)

    has_records = any(val(i, "records_created") is not None for i in range(len(numbers)))
    head = ["frame", "seconds"]
    if has_records:
        head += ["records born", "alive", "ended", "expired", "change-ended"]
    if farm is not None:
        head.append("worker")
    head.append("jump (RMS of I<sub>t</sub> − I<sub>t−1</sub>)")
    if metrics is not None:
        head.append("flicker e<sub>t</sub>")
    rows, ended = [], []
    for i, f in enumerate(numbers):
        cells = [f"<td>{f}</td>", num(get(st, f"frames.{i}.seconds", st_path), "stats.json", f"frames.{i}.seconds")]
        if has_records:
            for key in ("records_created", "records_alive"):
                v = val(i, key)
                cells.append(num(v, "stats.json", f"frames.{i}.{key}") if v is not None else "<td>–</td>")
            ex, ce = val(i, "records_expired"), val(i, "records_change_ended")
            e = None if ex is None and ce is None else int(ex or 0) + int(ce or 0)
            ended.append(e)
            cells.append(num(e, None, None, f"ended:{i}") if e is not None else "<td>–</td>")
            for key, v in (("records_expired", ex), ("records_change_ended", ce)):
                cells.append(num(v, "stats.json", f"frames.{i}.{key}") if v is not None else "<td>–</td>")
        if farm is not None:
            cells.append(f"<td>{esc(frames_doc[i].get('worker', '–'))}</td>")
        cells.append(num(jumps[i], None, None, f"jump:{i}") if jumps[i] is not None else "<td>–</td>")
        if metrics is not None:
            cells.append(num(metrics["flicker_per_frame"][i - 1], None, None, f"flicker:{i}") if i else "<td>–</td>")
        rows.append(f'<tr data-frame-index="{i}">{"".join(cells)}</tr>')

    plots = [svg_plot([{"label": "seconds", "colour": "#1f77b4", "line": "line",
                        "line_points": [(f, val(i, "seconds")) for i, f in enumerate(numbers)],
                        "points": [(f, val(i, "seconds"), f"frame {f}: {val(i, 'seconds'):.4g} s", "") for i, f in enumerate(numbers)]}],
                      "frame", "seconds", marker_xs=numbers, title="time per frame")]
    if has_records:
        rec = []
        for key, label, colour in (("records_created", "born", "#2ca02c"), ("records_alive", "alive", "#1f77b4"), (None, "ended", "#d62728")):
            vs = [val(i, key) for i in range(len(numbers))] if key else ended
            pts = [(f, v) for f, v in zip(numbers, vs) if v is not None]
            rec.append({"label": label, "colour": colour, "line": "line", "line_points": pts,
                        "points": [(f, v, f"frame {f}: {v} {label}", "") for f, v in pts]})
        plots.append(svg_plot(rec, "frame", "records", marker_xs=numbers, title="records born, alive, ended"))
    if len(numbers) > 1:
        tm = [{"label": "jump, rendered", "colour": "#9467bd", "line": "line",
               "line_points": [(f, j) for f, j in zip(numbers[1:], jumps[1:])],
               "points": [(f, j, f"frame {f}: jump {j:.4g}", "") for f, j in zip(numbers[1:], jumps[1:])]}]
        if metrics is not None:
            e = metrics["flicker_per_frame"]
            tm.append({"label": "flicker e_t", "colour": "#d62728", "line": "line", "line_points": list(zip(numbers[1:], e)),
                       "points": [(f, v, f"frame {f}: e_t {v:.4g}", "") for f, v in zip(numbers[1:], e)]})
        plots.append(svg_plot(tm, "frame", "RMS", marker_xs=numbers, title="frame-to-frame change" + (" and flicker" if metrics else "")))
    page.add(f'<section><h2>Per frame</h2><div class="row">{"".join(plots)}</div>'
             + table(head, rows) + '<p class="note">born: records_created (replacements included); ended: records_expired + '
             'records_change_ended; jump: RMS over pixels and RGB of the frame minus the one before'
             + ('; flicker e<sub>t</sub>: RMS of (I<sub>t</sub> − I<sub>t−1</sub>) − (R<sub>t</sub> − R<sub>t−1</sub>), as '
                'trc diff and tools/flicker.py' if metrics else '; give --ref REF_DIR for the flicker against a reference')
             + ".</p></section>")
    overlays = sorted(f for f in os.listdir(folder) if RECORDS_PNG.fullmatch(f))
    if overlays:
        figs = []
        for f in overlays:
            rgb8 = read_png(os.path.join(folder, f))
            figs.append(f"<figure>{page.ldr('overlay-' + f, rgb8, f, file=os.path.join(folder, f))}<figcaption>{esc(f)}</figcaption></figure>")
        page.add(f'<section><h2>Records overlay</h2><p class="note">trc render --debug-records (the last frame).</p>'
                 f'<div class="row">{"".join(figs)}</div></section>')
    if isinstance(st.get("settings"), dict):
        page.add(f"<section>{settings_details(st['settings'])}</section>")
    return page


# ---------------------------------------------------------------- study

def markdown(text):
    """The markdown tools/study writes (headings, paragraphs, bullets, tables, `code`, **bold**, *em*) as HTML."""
    def inline(s):
        s = esc(s)
        s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
        s = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", s)
        return re.sub(r"(?<![\w*])\*([^*\s][^*]*?)\*(?![\w*])", r"<em>\1</em>", s)

    out, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("|"):
            block = []
            while i < len(lines) and lines[i].startswith("|"):
                block.append([c.strip() for c in lines[i].strip().strip("|").split("|")])
                i += 1
            head, body = block[0], [r for r in block[1:] if not all(re.fullmatch(r":?-+:?", c) for c in r)]
            out.append(table([inline(c) for c in head], ["<tr>" + "".join(f"<td>{inline(c)}</td>" for c in r) + "</tr>" for r in body]))
            continue
        m = re.match(r"(#{1,4}) (.*)", line)
        if m:
            level = min(4, len(m.group(1)) + 1)
            out.append(f"<h{level}>{inline(m.group(2))}</h{level}>")
        elif line.startswith("- "):
            items = []
            while i < len(lines) and lines[i].startswith("- "):
                items.append(f"<li>{inline(lines[i][2:])}</li>")
                i += 1
            out.append(f"<ul>{''.join(items)}</ul>")
            continue
        elif line.strip():
            out.append(f"<p>{inline(line)}</p>")
        i += 1
    return f'<div class="md">{"".join(out)}</div>'


def study_report(args, folder):
    csv_path, md_path = os.path.join(folder, "results.csv"), os.path.join(folder, "summary.md")
    try:
        with open(csv_path, newline="") as f:
            raw = list(csv.DictReader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"{csv_path}: cannot read ({e})")
    try:
        with open(md_path) as f:
            summary = f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{md_path}: cannot read ({e})")
    need = ("scene", "mode", "temporal", "group", "spp", "seconds", "relmse", "flicker", "run")
    if not raw:
        raise InputError(f"{csv_path}: no rows")
    for c in need:
        if c not in raw[0]:
            raise InputError(f"{csv_path}: no column '{c}'")
    rows = []
    for i, r in enumerate(raw):
        row = {k: study.as_number(v) if v != "" else None for k, v in r.items()}
        row["temporal"] = r["temporal"]
        row["_index"] = i
        for c in ("seconds", "relmse", "flicker", "spp"):
            if not isinstance(row[c], (int, float)):
                raise InputError(f"{csv_path}: row {i + 2}, column '{c}' is not a number ({r[c]!r})")
        rows.append(row)
    page = Page(f"tools/study: {os.path.basename(os.path.abspath(folder))}", folder)
    first = next((line for line in summary.splitlines() if line.startswith("`tools/study")), "")
    page.add(f'<section>{markdown(first) if first else ""}<p class="note">Pareto plots drawn in the page from '
             'results.csv: one colour per family, its front as a step line, sweep runs hollow, the default run '
             '(radiance + interpolated at the sweeps\' spp, the centre of every sweep) ringed. Hover a point for its run.</p></section>')
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    for sc in scenes:
        srows = [r for r in rows if r["scene"] == sc]
        sweep_spp = sorted({r["spp"] for r in srows if str(r["group"]).startswith("sweep")})
        m = re.search(r"The headline row \(bold\) is spp (\d+)", summary)
        dspp = sweep_spp[0] if sweep_spp else (int(m.group(1)) if m else None)
        default = [r for r in srows if r["group"] == "grid" and r["mode"] == "radiance" and r["temporal"] == "interpolated"
                   and r["spp"] == dspp]
        plots = []
        for key, ylabel in (("relmse", "relMSE"), ("flip", "FLIP"), ("flicker", "flicker")):
            series = []
            for fam in study_plots._families(srows):
                pts = [r for r in srows if study_plots.family(r) == fam and isinstance(r.get(key), (int, float))
                       and r[key] > 0 and r["seconds"] > 0]
                if not pts:
                    continue
                colour = colour_hex(study_plots.COLOURS.get(fam, "tab:olive"))
                front = study_plots.pareto_front([(r["seconds"], r[key]) for r in pts])
                series.append({"label": f"{study_plots.family_label(fam)} ({len(pts)})", "colour": colour, "line": "step",
                               "line_points": front, "dash": "4 3" if fam[0] == "diffuse" else ("1 3" if fam[0] == "mitsuba" else ""),
                               "points": [(r["seconds"], r[key], f"{r['run']}: {r['seconds']:.4g} s, {ylabel} {r[key]:.4g}"
                                           + (" (default)" if r in default else ""),
                                           "default" if r in default else ("hollow" if str(r["group"]).startswith("sweep") else ""))
                                          for r in pts]})
            if series:
                plots.append(svg_plot(series, "seconds for the sequence", ylabel, logx=True, logy=True, width=520, height=360,
                                      title=f"{sc}: {ylabel} against time"))
        trs = []
        cols = ("spp", "seconds", "relmse", "flip", "flicker", "records", "trc_total_seconds")
        for r in srows:
            st_path = os.path.join(folder, str(r["run"]), "stats.json")
            st_cell = "<td>–</td>"
            if os.path.exists(st_path) and r["mode"] != "mitsuba":
                st_doc = load_json(st_path)
                st_cell = num(get(st_doc, "total_seconds", st_path), os.path.join(str(r["run"]), "stats.json"), "total_seconds")
            cells = [f"<td>{esc(r['group'])}</td><td>{esc(r['mode'])}</td><td>{esc(r['temporal'])}</td>"]
            for c in cols:
                v = r.get(c)
                cells.append(num(v, "results.csv", f"{r['_index']}.{c}") if isinstance(v, (int, float)) else "<td>–</td>")
            cells.append(st_cell)
            cls = ' class="current"' if r in default else ""
            trs.append(f"<tr{cls}>{''.join(cells)}<td><code>{esc(r['run'])}</code></td></tr>")
        page.add(f'<section><h2>{esc(sc)}</h2><div class="row">{"".join(plots)}</div>'
                 f'<details><summary>every run of {esc(sc)} (results.csv; the default run highlighted)</summary>'
                 + table(["group", "mode", "temporal", "spp", "seconds", "relMSE", "FLIP", "flicker", "records", "trc total_seconds",
                          "stats.json total_seconds", "run"], trs) + "</details></section>")
    page.add(f"<section><h2>Summary (summary.md)</h2>{markdown(summary)}</section>")
    pdir = os.path.join(folder, "plots")
    if os.path.isdir(pdir):
        figs = []
        for f in sorted(os.listdir(pdir)):
            if f.endswith(".png"):
                rgb8 = read_png(os.path.join(pdir, f))
                figs.append(f'<figure>{page.ldr("plot-" + f, rgb8, f, "ldr plot", os.path.join(pdir, f))}'
                            f'<figcaption>plots/{esc(f)}</figcaption></figure>')
        if figs:
            page.add(f'<section><h2>The study\'s own plots (plots/*.png)</h2><div class="row">{"".join(figs)}</div></section>')
    return page


def colour_hex(name):
    import matplotlib.colors
    return matplotlib.colors.to_hex(name)


# ---------------------------------------------------------------- validate_reference

def validate_report(args, folder):
    res_path = os.path.join(folder, "results.json")
    results = load_json(res_path)
    if not isinstance(results, list) or not results:
        raise InputError(f"{res_path}: not a non-empty list of frames")
    page = Page(f"tools/validate_reference.py: {os.path.basename(os.path.abspath(folder))}", folder)
    table_md = os.path.join(folder, "table.md")
    if os.path.exists(table_md):
        with open(table_md) as f:
            page.add(f"<section><p>{esc(f.readline().strip())}</p></section>")
    page.add('<section><p class="note">Each image is the mean of the two halves each renderer rendered. Block map: '
             "each 8x8 block over the trc image in grey, green where its mean luminance agrees with Mitsuba's within the "
             "run's tolerance (brighter: closer), red where it does not (brighter: further).</p></section>")
    summary_rows = []
    for i, r in enumerate(results):
        scene, frame = get(results, f"{i}.scene", res_path, str), get(results, f"{i}.frame", res_path, int)
        name = os.path.splitext(os.path.basename(scene))[0]
        trc_h, mi_h, files = halves(folder, name, frame)
        yt, ym = [vr.luminance(x) for x in trc_h], [vr.luminance(x) for x in mi_h]
        bt, set_, gt, _ = vr.noise_stats(*yt)
        bm, sem, gm, _ = vr.noise_stats(*ym)
        se_diff = np.sqrt(set_ ** 2 + sem ** 2)
        ref = np.maximum(bm, 1e-6 * max(gm, 1e-12))
        rel = np.abs(bt - bm) / ref
        want = get(results, f"{i}.blocks", res_path)
        tol = None
        for cand in (np.maximum(vr.BLOCK_TOL, vr.Z * se_diff / ref), np.full_like(ref, vr.BLOCK_TOL)):
            if abs(float(np.mean(rel <= cand)) - want) < 1e-9:
                tol = cand
                break
        if tol is None:
            raise InputError(f"{res_path}: key '{i}.blocks' ({want}) is not what the renders in {folder}/trc and "
                             f"{folder}/mitsuba give for {scene} frame {frame}")
        t_img, m_img = 0.5 * (trc_h[0] + trc_h[1]), 0.5 * (mi_h[0] + mi_h[1])
        h, w = t_img.shape[:2]
        key = f"{name}-{frame}"
        page.hdr(f"trc-{key}", t_img, f"trc pt, {name} frame {frame}", files[0])
        page.hdr(f"mi-{key}", m_img, f"Mitsuba 3, {name} frame {frame}", files[1])
        bmap = block_map(t_img, rel / tol, w, h)
        img = page.ldr(f"blocks-{key}", bmap, f"block map, {name} frame {frame}")
        cells = "".join(num(get(results, f"{i}.{c}", res_path), "results.json", f"{i}.{c}") for c in
                        ("blocks", "blocks_noise", "block_se_median", "mean_ratio", "relmse_trc_vs_mi", "relmse_mi_vs_trc",
                         "trc_seconds", "mitsuba_seconds"))
        passed = bool(r.get("pass"))
        row = f"<tr><td>{esc(scene)}</td><td>{frame}</td>{cells}<td>{'yes' if passed else '<b>NO</b>'}</td></tr>"
        summary_rows.append(row)
        page.add(f'<section><h2>{esc(scene)}, frame {frame}: {"pass" if passed else "FAIL"}</h2><div class="row">'
                 f'{page.view(f"trc-{key}", "trc pt")}{page.view(f"mi-{key}", "Mitsuba 3")}'
                 f'<figure>{img}<figcaption>block map ({int(round(100 * want))}% agree)</figcaption></figure></div>'
                 f'{page.wipe([f"trc-{key}", f"mi-{key}", f"blocks-{key}"], f"trc-{key}", f"mi-{key}", "Slider: trc | Mitsuba")}</section>')
    head = ["scene", "frame", "blocks agree (share)", "noise (3 SE, share)", "median block SE", "mean ratio trc/mi", "relMSE trc vs mi",
            "relMSE mi vs trc", "trc s", "mitsuba s", "pass"]
    page.parts.insert(1, f"<section><h2>Results (results.json)</h2>{table(head, summary_rows)}</section>")
    return page


def halves(folder, name, frame):
    """The two halves of trc and of Mitsuba for a scene and frame, as validate_reference.py writes them, and their files."""
    tdir, mdir = os.path.join(folder, "trc"), os.path.join(folder, "mitsuba")
    pat_t = re.compile(re.escape(f"{name}_f{frame:04d}_s") + r"(\d+)")
    pat_m = re.compile(re.escape(f"{name}_frame_{frame:04d}_s") + r"(\d+)\.exr")
    seeds_t = sorted(int(m.group(1)) for m in map(pat_t.fullmatch, os.listdir(tdir)) if m)
    seeds_m = sorted(int(m.group(1)) for m in map(pat_m.fullmatch, os.listdir(mdir)) if m)
    if len(seeds_t) != 2 or seeds_t != seeds_m:
        raise InputError(f"{folder}: expected two halves of {name} frame {frame} in trc/ and mitsuba/ "
                         f"(trc/{name}_f{frame:04d}_sS/, mitsuba/{name}_frame_{frame:04d}_sS.exr), found seeds {seeds_t} and {seeds_m}")
    files = ([os.path.join(tdir, f"{name}_f{frame:04d}_s{s}", f"frame_{frame:04d}.exr") for s in seeds_t],
             [os.path.join(mdir, f"{name}_frame_{frame:04d}_s{s}.exr") for s in seeds_m])
    trc, mi = [flicker.read_exr(p) for p in files[0]], [flicker.read_exr(p) for p in files[1]]
    for x in trc[1:] + mi:
        if x.shape != trc[0].shape:
            raise InputError(f"{folder}: the halves of {name} frame {frame} differ in size")
    return trc, mi, files


def block_map(img, score, w, h):
    """uint8 map: the image's tone-mapped luminance in grey, each block tinted by its score (|diff| / tolerance)."""
    grey = tone_map(np.repeat((img @ LUM)[..., None], 3, axis=2)).astype(np.float64)
    out = grey.copy()
    b = vr.BLOCK
    for by in range(score.shape[0]):
        for bx in range(score.shape[1]):
            s = float(score[by, bx])
            tint = np.array([0.0, 90 + 165 * (1 - s), 0.0]) if s <= 1 else np.array([120 + 135 * min(1.0, (s - 1) / 2), 0.0, 0.0])
            out[by * b:(by + 1) * b, bx * b:(bx + 1) * b] = 0.6 * grey[by * b:(by + 1) * b, bx * b:(bx + 1) * b] + 0.4 * tint
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


# ---------------------------------------------------------------- main

def main(argv=None):
    p = Parser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("folder", metavar="OUT_DIR", help="a trc compare, trc render, tools/farm, tools/study or validate_reference.py folder")
    p.add_argument("--ref", metavar="REF_DIR", help="sequences: a reference sequence's folder (frame_NNNN.exr) (default: none)")
    p.add_argument("--out", metavar="FILE.html", help="the report (default: OUT_DIR/report.html)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = p.parse_args(argv)
    out = args.out or os.path.join(args.folder, "report.html")
    try:
        kind = detect(args.folder)
        if args.ref is not None and kind != "sequence":
            raise InputError(f"--ref: only for a sequence folder (trc render, tools/farm); {args.folder} is a {kind} folder")
        if args.ref is not None and not os.path.isdir(args.ref):
            raise InputError(f"--ref: {args.ref}: not a directory")
        if not out.endswith(".html"):
            raise InputError(f"--out: must end in .html (got {out!r})")
        if not os.path.isdir(os.path.dirname(os.path.abspath(out))):
            raise InputError(f"--out: {os.path.dirname(os.path.abspath(out))}: no such directory")
        log(args, f"{args.folder}: a {kind} folder")
        page = {"compare": lambda: compare_report(args, args.folder), "study": lambda: study_report(args, args.folder),
                "validate": lambda: validate_report(args, args.folder),
                "sequence": lambda: sequence_report(args, args.folder, args.ref)}[kind]()
        text = page.html()
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    write_atomic(out, text)
    log(args, f"{len(text) / 1e6:.2f} MB")
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""tools/report.py's pages in a real browser: headless Chromium (Debian's chromium + chromium-driver) via selenium.

    tools/test_report.py --trc PATH --out DIR [--report tools/report.py] [--reuse]

Makes small real outputs with trc (a `trc compare` folder with a records overlay, a `trc render` sequence and its
pt reference, a `tools/farm` sequence, a quick `tools/study` and a quick `tools/validate_reference.py`), writes each
kind of report with tools/report.py (--report names another copy, e.g. a deliberately broken one), checks the
bad-input cases (exit 2, one line naming the file or key, nothing written), then opens every report and checks:

  load      the page's script finishes (body[data-ready]) and the browser log has no SEVERE entry
  images    every <img> decodes (naturalWidth/Height) at the size the page says, which is that of its PNG file
            where it shows one; every HDR image decodes to the size of its EXR, and every canvas showing one holds
            the EXR (or the mean of the EXRs it is made from) tone-mapped as trc's PNG previews, within 1/255
  exposure  (compare) +1 stop on the exposure control shows the EXRs tone-mapped at 2x
  slider    (every slider) Home, End and a click at a quarter of the bar: the pixels left of the split are the
            left image's, right of it the right image's, and the shown pixels change
  scrubber  (sequences) the arrow keys and the play button: the label's frame, the canvas's data-frame and its
            pixels are those of the named frame's EXR
  study     every Pareto plot rings one point, the default run's (radiance + interpolated at the sweeps' spp)
  blocks    (validate) the share of green blocks in each block map is results.json's share of agreeing blocks
  numbers   every number cell equals its file's value (stats.json, compare.json, results.json, results.csv, a
            run's stats.json) exactly in data-value and to the shown digits in its text; derived numbers (ended
            records, frame jumps, flicker against `trc diff --json`, FLIP) are recomputed here

Without chromium, chromedriver or selenium: "not run: ..." and exit 77 (ctest: skipped); under CI=true exit 1.
Exit status 0 when every check passes, 1 otherwise (the failed checks are printed).
"""

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import flicker  # noqa: E402

SEQ_SCENE = os.path.join(ROOT, "scenes", "moving-light.json")
CMP_SCENE = os.path.join(ROOT, "scenes", "glossy-spheres.json")
SMALL = ["--resolution", "40x24", "--spp", "2"]  # not square: a swapped width and height shows
FRAMES = "0:3"

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print(f"FAILED: {what}", flush=True)
    return ok


def run(cmd, ok=(0,)):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in ok:
        print(f"command failed ({p.returncode}): {' '.join(cmd)}\n{p.stdout}{p.stderr}", flush=True)
        sys.exit(1)
    return p


def tone_map(rgb, exposure=0.0):
    """trc's PNG preview, written again here: 2^exposure, clamp to [0, 1], sRGB transfer, rounded to 8 bits."""
    x = np.clip(np.nan_to_num(np.asarray(rgb, np.float64) * 2.0 ** exposure), 0.0, 1.0)
    s = np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)
    return np.rint(255.0 * s).astype(np.int64)


# ---------------------------------------------------------------- the outputs

def make_outputs(trc, out):
    """The folders of every kind, small: {name: folder}."""
    py = sys.executable
    d = {k: os.path.join(out, k) for k in ("cmp", "seq", "ref", "farm", "study", "val")}
    t0 = time.monotonic()
    run([trc, "compare", CMP_SCENE, *SMALL, "--ref-spp", "8", "--ref-cache", os.path.join(out, "ref-cache"),
         "--out", d["cmp"], "--quiet"])
    run([trc, "render", CMP_SCENE, "--mode", "radiance", "--frames", "0", *SMALL, "--quiet",
         "--out", os.path.join(out, "cmp-records"), "--debug-records", os.path.join(d["cmp"], "records.png")])
    os.makedirs(d["seq"])
    run([trc, "render", SEQ_SCENE, "--frames", FRAMES, *SMALL, "--quiet", "--out", d["seq"],
         "--debug-records", os.path.join(d["seq"], "records.png")])
    run([trc, "render", SEQ_SCENE, "--frames", FRAMES, "--mode", "pt", "--resolution", "40x24", "--spp", "8",
         "--quiet", "--out", d["ref"]])
    run([py, os.path.join(ROOT, "tools", "farm.py"), "render", SEQ_SCENE, "--out", d["farm"], "--workers", "1",
         "--frames", FRAMES, *SMALL, "--trc", trc, "--quiet"])
    run([py, os.path.join(ROOT, "tools", "study.py"), "--quick", "--no-mitsuba", "--scenes", CMP_SCENE, "--frames", "0:1",
         "--resolution", "24x16", "--ref-spp", "8", "--trc", trc, "--out", d["study"],
         "--cache-dir", os.path.join(out, "study-cache"), "--quiet"])
    run([py, os.path.join(ROOT, "tools", "validate_reference.py"), "--quick", "--scenes", os.path.join(ROOT, "scenes", "cornell-box.json"),
         "--frames", "0", "--resolution", "32x24", "--spp", "8", "--trc", trc, "--out", d["val"]], ok=(0, 1))
    print(f"outputs made in {time.monotonic() - t0:.1f} s", flush=True)
    return d


def make_reports(report, d, out):
    """Runs report.py on every folder: {name: html path}; and the bad-input cases."""
    py = sys.executable
    pages = {}
    for name, extra in (("cmp", []), ("seq", ["--ref", d["ref"]]), ("farm", []), ("study", []), ("val", [])):
        html = os.path.join(out, f"report-{name}.html")
        p = run([py, report, d[name], "--out", html, "--quiet", *extra])
        check(p.stdout.strip() == html and p.stderr == "", f"report {name}: stdout {p.stdout!r}, stderr {p.stderr!r} (--quiet)")
        check(os.path.isfile(html), f"report {name}: {html} not written")
        pages[name] = html
    # The default output is OUT_DIR/report.html; progress goes to stderr without --quiet.
    p = run([py, report, d["seq"]])
    check(os.path.isfile(os.path.join(d["seq"], "report.html")) and p.stderr, "report seq: no OUT_DIR/report.html or no progress")
    os.remove(os.path.join(d["seq"], "report.html"))

    # Bad input: one line naming the file and key, exit 2, nothing written.
    bad = os.path.join(out, "bad")
    os.makedirs(os.path.join(bad, "empty"))
    broken = os.path.join(bad, "broken")
    shutil.copytree(d["seq"], broken)
    stats = os.path.join(broken, "stats.json")
    with open(os.path.join(d["seq"], "stats.json")) as f:
        doc = json.load(f)
    cases = [("missing folder", [os.path.join(bad, "nope")], "nope: not a directory", None),
             ("unknown folder", [os.path.join(bad, "empty")], "not a trc output folder", None),
             ("malformed stats.json", [broken], "stats.json: not valid JSON", lambda: open(stats, "w").write('{"frames": [')),
             ("stats.json without a frame's seconds", [broken], "stats.json: no key 'frames.1.seconds'",
              lambda: json.dump({**doc, "frames": [doc["frames"][0], {k: v for k, v in doc["frames"][1].items() if k != "seconds"}]
                                 + doc["frames"][2:]}, open(stats, "w"))),
             ("stats.json with a string for seconds", [broken], "stats.json: key 'total_seconds' is not a number",
              lambda: json.dump({**doc, "total_seconds": "fast"}, open(stats, "w"))),
             ("--ref on a compare folder", [d["cmp"], "--ref", d["ref"]], "--ref: only for a sequence folder", None),
             ("--ref without frames", [d["seq"], "--ref", os.path.join(bad, "empty")], "holds no frame_NNNN.exr", None),
             ("--ref without a frame", [d["seq"], "--ref", os.path.join(bad, "ref-short")], "frame_0003.exr: no such file",
              lambda: (shutil.copytree(d["ref"], os.path.join(bad, "ref-short")),
                       os.remove(os.path.join(bad, "ref-short", "frame_0003.exr"))))]
    for what, argv, expect, setup in cases:
        if setup:
            setup()
        html = os.path.join(bad, "out.html")
        p = subprocess.run([py, report, *argv, "--out", html, "--quiet"], capture_output=True, text=True)
        lines = p.stderr.strip().splitlines()
        check(p.returncode == 2, f"bad input, {what}: exit {p.returncode}, not 2")
        check(len(lines) == 1 and lines[0].startswith("report.py: error: ") and expect in lines[0],
              f"bad input, {what}: stderr {p.stderr!r}, want one line with {expect!r}")
        check(not os.path.exists(html) and not [n for n in os.listdir(bad) if n.endswith(".tmp")],
              f"bad input, {what}: output written")
    return pages


# ---------------------------------------------------------------- the browser

def browser():
    """A headless Chromium WebDriver, or None with the reason."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        return None, "selenium is not installed (./setup.sh installs tools/requirements.txt)"
    if not chromium or not driver:
        return None, "no chromium or chromedriver on PATH (Debian: apt-get install chromium chromium-driver; ./setup.sh installs them)"
    opts = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1000",
              "--force-color-profile=srgb", "--allow-file-access-from-files"):
        opts.add_argument(a)
    opts.binary_location = chromium
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(options=opts, service=Service(driver)), None


def open_page(drv, path, name):
    drv.get("file://" + os.path.abspath(path))
    t0 = time.monotonic()
    while time.monotonic() - t0 < 15:
        state = drv.execute_script("return [document.body.dataset.ready || null, document.body.dataset.error || null]")
        if state[0] or state[1]:
            break
        time.sleep(0.05)
    check(state[0] == "1" and state[1] is None, f"{name}: the page's script did not finish: {state}")
    return state[0] == "1"


def console_errors(drv, name):
    errors = [e for e in drv.get_log("browser") if e["level"] == "SEVERE"]
    check(not errors, f"{name}: console errors {errors}")


def canvas_pixels(drv, el):
    """(h, w, 3) int array of a canvas's pixels (through a lossless PNG of it, faster than a list of numbers)."""
    import base64
    uri = drv.execute_script("return arguments[0].toDataURL('image/png');", el)
    return png_pixels(base64.b64decode(uri.split(",", 1)[1]))


def expected(folder, spec, exposure=0.0):
    """What an HDR image of the page must show: its EXR (or the mean of its EXRs) tone-mapped."""
    imgs = [flicker.read_exr(os.path.join(folder, p)) for p in spec["exr"]]
    return tone_map(np.mean(imgs, axis=0), exposure) if imgs else None


def close(a, b):
    return a is not None and b is not None and a.shape == b.shape and int(np.abs(a - b).max()) <= 1


def img_pixels(drv, el):
    """(h, w, 3) int array of an <img> as the browser decoded it (drawn into a canvas, read back losslessly)."""
    import base64
    uri = drv.execute_script(
        "const i = arguments[0], c = document.createElement('canvas'); c.width = i.naturalWidth; c.height = i.naturalHeight;"
        "c.getContext('2d').drawImage(i, 0, 0); return c.toDataURL('image/png');", el)
    return png_pixels(base64.b64decode(uri.split(",", 1)[1]))


def png_pixels(source):
    """(h, w, 3) int array of a PNG (a path or bytes) decoded by Pillow, which refuses truncated files; None if it cannot."""
    import io
    from PIL import Image
    try:
        with Image.open(io.BytesIO(source) if isinstance(source, bytes) else source) as im:
            return np.asarray(im.convert("RGB"), np.int64)
    except Exception as e:  # Pillow raises several kinds
        print(f"  cannot decode: {e}")
        return None


def check_images(drv, name, folder, data):
    import base64
    from selenium.webdriver.common.by import By
    imgs = drv.find_elements(By.CSS_SELECTOR, "img")
    for el in imgs:
        key = el.get_attribute("data-image")
        nat = drv.execute_script("return [arguments[0].complete, arguments[0].naturalWidth, arguments[0].naturalHeight]", el)
        want = [True, int(el.get_attribute("data-width")), int(el.get_attribute("data-height"))]
        check(nat == want, f"{name}: <img {key}> decoded as {nat}, want {want}")
        src = el.get_attribute("src")
        ref = png_pixels(base64.b64decode(src.split(",", 1)[1])) if src.startswith("data:image/png;base64,") else None
        check(ref is not None and np.array_equal(img_pixels(drv, el), ref),
              f"{name}: <img {key}>: the browser's pixels are not those of its PNG data (or the data is no whole PNG)")
        if el.get_attribute("data-file"):
            file_px = png_pixels(os.path.join(folder, el.get_attribute("data-file")))
            check(file_px is not None and ref is not None and np.array_equal(file_px, ref),
                  f"{name}: <img {key}> is not {el.get_attribute('data-file')}")
    decoded = drv.execute_script("const o = {}; for (const [k, v] of Object.entries(TRC.IMAGES)) o[k] = [v.w, v.h]; return o;")
    n_hdr = 0
    for key, spec in data["images"].items():
        if "hdr" not in spec:
            continue
        n_hdr += 1
        if spec["exr"]:
            h, w = flicker.read_exr(os.path.join(folder, spec["exr"][0])).shape[:2]
            check(decoded.get(key) == [w, h], f"{name}: HDR image {key} decoded as {decoded.get(key)}, its EXR is {w}x{h}")
    n_views = 0
    for el in drv.find_elements(By.CSS_SELECTOR, "canvas.view"):
        key = el.get_attribute("data-shown")
        spec = data["images"].get(key, {})
        if spec.get("exr"):
            n_views += 1
            got, want = canvas_pixels(drv, el), expected(folder, spec)
            check(close(got, want), f"{name}: canvas showing {key}: pixels differ from its EXR tone-mapped "
                  f"(max {np.abs(got - want).max() if got.shape == want.shape else (got.shape, want.shape)})")
    check(imgs or n_hdr, f"{name}: no images at all")
    return n_views


def check_exposure(drv, name, folder, data):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    exp = drv.find_element(By.ID, "exposure")
    exp.send_keys(*[Keys.ARROW_RIGHT] * 4)  # step 0.25: +1 stop
    n = 0
    for el in drv.find_elements(By.CSS_SELECTOR, "canvas.view"):
        spec = data["images"].get(el.get_attribute("data-shown"), {})
        if spec.get("exr"):
            n += 1
            check(close(canvas_pixels(drv, el), expected(folder, spec, 1.0)),
                  f"{name}: at +1 stop, canvas {el.get_attribute('data-shown')} is not its EXR tone-mapped at 2x")
    check(n > 0, f"{name}: no canvas to check the exposure on")
    drv.find_element(By.ID, "exposure-reset").click()


def check_sliders(drv, name, folder, data):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    blocks = drv.find_elements(By.CSS_SELECTOR, ".wipe")
    for i, b in enumerate(blocks):
        canvas = b.find_element(By.CSS_SELECTOR, "canvas.wipe-canvas")
        pos = b.find_element(By.CSS_SELECTOR, "input.wipe-pos")
        a_id, b_id = canvas.get_attribute("data-shown-a"), canvas.get_attribute("data-shown-b")
        ea, eb = expected(folder, data["images"][a_id]), expected(folder, data["images"][b_id])
        if ea is None or eb is None:  # LDR images: the canvas that shows them whole
            check(False, f"{name}: slider {i} starts on images without EXRs ({a_id}, {b_id})")
            continue
        check(int(np.abs(ea - eb).max()) > 1, f"{name}: slider {i}: {a_id} and {b_id} look the same (the check could not fail)")
        pos.send_keys(Keys.HOME)
        at0 = canvas_pixels(drv, canvas)
        check(close(at0, eb), f"{name}: slider {i} at the left end does not show {b_id} whole")
        pos.send_keys(Keys.END)
        at1 = canvas_pixels(drv, canvas)
        check(close(at1, ea), f"{name}: slider {i} at the right end does not show {a_id} whole")
        check(not np.array_equal(at0, at1), f"{name}: slider {i}: moving it changes nothing")
        ActionChains(drv).move_to_element_with_offset(pos, -pos.size["width"] // 4, 0).click().perform()
        mid = canvas_pixels(drv, canvas)
        w = mid.shape[1]
        split = int(round(float(pos.get_attribute("value")) / float(pos.get_attribute("max")) * w))
        check(0.1 * w <= split <= 0.4 * w, f"{name}: slider {i}: a click at a quarter of the bar put it at column {split} of {w}")
        check(close(mid[:, :split], ea[:, :split]) and close(mid[:, split:], eb[:, split:]),
              f"{name}: slider {i} at column {split}: the left part is not {a_id} or the right part not {b_id}")
    return len(blocks)


def check_scrubber(drv, name, folder, data):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    seq = data["sequences"]["test"]
    frames = seq["frames"]
    exr = {f: tone_map(flicker.read_exr(flicker.frame_path(folder, f))) for f in frames}
    check(all(int(np.abs(exr[f] - exr[frames[0]]).max()) > 1 for f in frames[1:]),
          f"{name}: frames look the same as frame {frames[0]} (the check could not fail)")
    scrub = drv.find_element(By.CSS_SELECTOR, "input.scrubber")
    canvas = drv.find_element(By.CSS_SELECTOR, 'canvas.view[data-src="seq:test"]')
    label = drv.find_element(By.CSS_SELECTOR, '.frame-label[data-seq="test"]')

    def shown(what):
        text = label.text
        f = int(text.split()[1]) if text.startswith("frame ") else None
        check(f in exr, f"{name}: {what}: the label says {text!r}")
        check(canvas.get_attribute("data-frame") == str(f), f"{name}: {what}: label frame {f}, canvas data-frame "
              f"{canvas.get_attribute('data-frame')}")
        check(close(canvas_pixels(drv, canvas), exr.get(f)), f"{name}: {what}: the canvas is not frame {f}'s EXR")
        return f

    scrub.send_keys(Keys.HOME)
    check(shown("scrubber at the start") == frames[0], f"{name}: the scrubber's start is not frame {frames[0]}")
    for k in range(1, len(frames)):
        scrub.send_keys(Keys.ARROW_RIGHT)
        check(shown(f"scrubber moved {k} right") == frames[k], f"{name}: {k} steps right is not frame {frames[k]}")
    scrub.send_keys(Keys.HOME)
    play = drv.find_element(By.CSS_SELECTOR, "button.play")
    drv.execute_script("arguments[0].value = '30'; arguments[0].dispatchEvent(new Event('input'));",
                       drv.find_element(By.CSS_SELECTOR, "select.fps"))
    play.click()
    t0, moved = time.monotonic(), False
    while len(frames) > 1 and not moved and time.monotonic() - t0 < 3:
        moved = label.text.split()[1] != str(frames[0])
        time.sleep(0.02)
    play.click()
    check(moved or len(frames) == 1, f"{name}: play did not move off frame {frames[0]} in 3 s")
    shown("after play and pause")


def number_source(folder, file, cache):
    if file not in cache:
        path = os.path.join(folder, file)
        if file.endswith(".csv"):
            with open(path, newline="") as f:
                cache[file] = list(csv.DictReader(f))
        else:
            with open(path) as f:
                cache[file] = json.load(f)
    return cache[file]


def lookup(doc, key):
    v = doc
    for part in key.split("."):
        v = v[int(part)] if isinstance(v, list) else v[part]
    return float(v)


def check_numbers(drv, name, folder, derived):
    """Every td.num: data-value == the file's value, the text the same to its shown digits; derived ones as given."""
    cells = drv.execute_script("return Array.from(document.querySelectorAll('td.num')).map(td => "
                               "[td.dataset.file || null, td.dataset.key || null, td.dataset.derived || null, td.dataset.value, td.textContent])")
    cache, n_file, n_derived = {}, 0, 0
    for file, key, der, value, text in cells:
        if file:
            try:
                want = lookup(number_source(folder, file, cache), key)
            except (KeyError, IndexError, ValueError, OSError) as e:
                check(False, f"{name}: cell {file}:{key}: no such value ({e})")
                continue
            n_file += 1
            where = f"{file}:{key}"
        else:
            if der not in derived:
                check(False, f"{name}: derived cell {der} not checked by the test")
                continue
            want, where = derived[der], f"derived {der}"
            n_derived += 1
        got = float(value)
        exact = got == want if file else abs(got - want) <= 1e-6 * abs(want) + 1e-9
        check(exact, f"{name}: {where}: data-value {value}, want {want!r}")
        shown = float(text.replace("−", "-"))
        check(abs(shown - want) <= 5e-4 * abs(want) + 1e-12, f"{name}: {where}: shows {text!r}, want {want!r}")
    return n_file, n_derived


# ---------------------------------------------------------------- the checks of each report

def derived_sequence(folder, ref, trc):
    with open(os.path.join(folder, "stats.json")) as f:
        st = json.load(f)
    d = {}
    frames = [e["frame"] for e in st["frames"]]
    imgs = [flicker.read_exr(flicker.frame_path(folder, f)) for f in frames]
    for i, e in enumerate(st["frames"]):
        if "records_expired" in e or "records_change_ended" in e:
            d[f"ended:{i}"] = e.get("records_expired", 0) + e.get("records_change_ended", 0)
        if i:
            diff = imgs[i] - imgs[i - 1]
            d[f"jump:{i}"] = float(np.sqrt(np.mean(diff * diff)))
    if ref:
        j = json.loads(run([trc, "diff", folder, ref, "--json"]).stdout)
        d["flicker"], d["max_jump_test"], d["max_jump_reference"] = j["flicker"], j["max_jump_test"], j["max_jump_reference"]
        for i, e in enumerate(j["flicker_per_frame"]):
            d[f"flicker:{i + 1}"] = e
    return d


def derived_compare(folder):
    import flip_evaluator
    d = {}
    ref = flicker.read_exr(os.path.join(folder, "reference.exr"))

    def enc(x):  # tools/study's FLIP input: clamped, sRGB-encoded, not rounded
        x = np.clip(x, 0.0, 1.0)
        return np.ascontiguousarray(np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055), np.float32)
    for mode in ("diffuse", "radiance"):
        img = flicker.read_exr(os.path.join(folder, mode + ".exr"))
        d[f"flip:{mode}"] = float(flip_evaluator.evaluate(enc(ref), enc(img), "LDR", inputsRGB=True, applyMagma=False)[1])
    return d


def check_study_defaults(drv, name, folder):
    """Every Pareto plot rings one point, the default run: radiance + interpolated (grid) at the sweeps' spp."""
    from selenium.webdriver.common.by import By
    with open(os.path.join(folder, "results.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    sweep_spp = {r["spp"] for r in rows if r["group"].startswith("sweep")}
    default = [r["run"] for r in rows if r["group"] == "grid" and r["mode"] == "radiance" and r["temporal"] == "interpolated"
               and r["spp"] in sweep_spp]
    check(len(default) == 1, f"{name}: results.csv has {len(default)} default runs, not 1 (the check could not work)")
    plots = drv.find_elements(By.CSS_SELECTOR, "svg.plot")
    check(len(plots) >= 2, f"{name}: {len(plots)} Pareto plots, want error and flicker at least")
    for i, svg in enumerate(plots):
        marks = svg.find_elements(By.CSS_SELECTOR, "circle.default-mark")
        tips = [m.get_attribute("textContent") for m in marks]
        check(len(marks) == 1 and default and tips[0].startswith(default[0] + ":"),
              f"{name}: plot {i}: default marks {tips}, want one on {default}")


def check_block_maps(drv, name, folder):
    """Each block map's green blocks (agree) are results.json's share of agreeing blocks."""
    from selenium.webdriver.common.by import By
    with open(os.path.join(folder, "results.json")) as f:
        results = json.load(f)
    n = 0
    for r in results:
        key = f"blocks-{os.path.splitext(os.path.basename(r['scene']))[0]}-{r['frame']}"
        els = drv.find_elements(By.CSS_SELECTOR, f'img[data-image="{key}"]')
        if not check(len(els) == 1, f"{name}: no block map {key}"):
            continue
        px = img_pixels(drv, els[0])
        h, w = (px.shape[0] // 8) * 8, (px.shape[1] // 8) * 8
        b = px[:h, :w].reshape(h // 8, 8, w // 8, 8, 3).mean(axis=(1, 3))
        share = float(np.mean(b[..., 1] > b[..., 0]))
        check(abs(share - r["blocks"]) < 1e-9, f"{name}: block map {key}: {share:.3f} of the blocks green, results.json says {r['blocks']}")
        n += 1
    check(n > 0, f"{name}: no block map checked")


def check_report(drv, name, html, folder, derived, want_numbers):
    from selenium.webdriver.common.by import By
    t0 = time.monotonic()
    if not open_page(drv, html, name):
        console_errors(drv, name)
        return
    data = json.loads(drv.find_element(By.ID, "trc-data").get_attribute("textContent"))
    n_views = check_images(drv, name, folder, data)
    if name == "cmp":
        check_exposure(drv, name, folder, data)
    n_sliders = check_sliders(drv, name, folder, data)
    if name in ("seq", "farm"):
        check_scrubber(drv, name, folder, data)
    if name == "study":
        check_study_defaults(drv, name, folder)
    if name == "val":
        check_block_maps(drv, name, folder)
    n_file, n_derived = check_numbers(drv, name, folder, derived)
    for key in want_numbers:
        check(drv.find_elements(By.CSS_SELECTOR, f'td.num[data-key="{key}"]'), f"{name}: no cell for {key}")
    console_errors(drv, name)
    print(f"{name}: {n_views} canvases against their EXRs, {n_sliders} sliders, {n_file} numbers against files, "
          f"{n_derived} derived, {time.monotonic() - t0:.1f} s", flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--trc", required=True)
    p.add_argument("--out", required=True, help="scratch folder (emptied first)")
    p.add_argument("--report", default=os.path.join(ROOT, "tools", "report.py"), help="the report.py to test")
    p.add_argument("--reuse", action="store_true", help="keep the trc outputs an earlier run left in --out (to try a changed report.py)")
    args = p.parse_args()
    t0 = time.monotonic()
    drv, why = browser()
    if drv is None:
        print(f"not run: {why}")
        if os.environ.get("CI") == "true":
            print("CI=true: the browser test is required")
            return 1
        return 77
    try:
        out = os.path.abspath(args.out)
        trc = os.path.abspath(args.trc)
        made = os.path.join(out, "outputs.json")
        if args.reuse and os.path.exists(made):
            with open(made) as f:
                d = json.load(f)
            shutil.rmtree(os.path.join(out, "bad"), ignore_errors=True)
        else:
            shutil.rmtree(out, ignore_errors=True)
            os.makedirs(out)
            d = make_outputs(trc, out)
            with open(made, "w") as f:
                json.dump(d, f)
        pages = make_reports(os.path.abspath(args.report), d, out)
        check_report(drv, "cmp", pages["cmp"], d["cmp"], derived_compare(d["cmp"]),
                     ["modes.radiance.relmse_all", "modes.diffuse.seconds", "ratios.seconds"])
        check_report(drv, "seq", pages["seq"], d["seq"], derived_sequence(d["seq"], d["ref"], trc),
                     ["frames.3.seconds", "frames.2.records_created", "frames.2.records_alive", "total_seconds"])
        check_report(drv, "farm", pages["farm"], d["farm"], derived_sequence(d["farm"], None, trc),
                     ["frames.1.seconds", "farm.workers"])
        check_report(drv, "study", pages["study"], d["study"], {}, ["0.seconds", "0.relmse", "total_seconds"])
        check_report(drv, "val", pages["val"], d["val"], {}, ["0.blocks", "0.mean_ratio", "0.trc_seconds"])
    finally:
        drv.quit()
    print(f"test_report: {'FAILED ' + str(len(failures)) + ' check(s)' if failures else 'passed'} in {time.monotonic() - t0:.1f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

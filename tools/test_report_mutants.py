#!/usr/bin/env python3
"""Mutants of tools/report.py and tools/report_page.js: each breaks one thing in a copy of tools/, and
tools/test_report.py must fail on it with the check that is meant to catch it (so every check can fail).

    .venv/bin/python tools/test_report_mutants.py [--trc PATH] [--out DIR] [NAME_PART ...]

Not a ctest test (about 20 s a mutant on 2 busy cores). The first run of test_report.py makes the trc outputs in
DIR (default out/test-report-mutants); the mutants reuse them (--reuse). Prints caught/MISSED per mutant; exit 1
if any is missed.
"""
import argparse
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MUTANTS = [
 # (name, file, old, new, expected substring of a FAILED line)
 ("console error", "report_page.js", "    window.TRC.ready = true;", "    console.error('mutant');\n    window.TRC.ready = true;", "console errors"),
 ("script dies", "report_page.js", "  main().catch(fail);", "  main().then(() => { throw new Error('mutant'); }).catch(fail);", "console errors"),
 ("script never finishes", "report_page.js", '    document.body.dataset.ready = "1";', "", "did not finish"),
 ("broken PNG", "report.py", 'return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")',
  'return "data:image/png;base64," + base64.b64encode(buf.getvalue()[:-40]).decode("ascii")', "PNG data"),
 ("PNG at half size", "report.py", '    Image.fromarray(np.ascontiguousarray(rgb8, np.uint8), "RGB").save(buf, "PNG")',
  '    Image.fromarray(np.ascontiguousarray(rgb8[::2, ::2], np.uint8), "RGB").save(buf, "PNG")', "decoded as"),
 ("page claims the wrong PNG size", "report.py", 'data-width="{w}" data-height="{h}"{src}', 'data-width="{w + 1}" data-height="{h}"{src}', "decoded as"),
 ("HDR width and height swapped", "report.py", 'raw = np.array([w, h], "<u2")', 'raw = np.array([h, w], "<u2")', "HDR image"),
 ("float16 decoded wrongly", "report_page.js", "Math.pow(2, e - 15)", "Math.pow(2, e - 14)", "pixels differ from its EXR"),
 ("tone map without sRGB", "report_page.js", "out[4 * p + c] = Math.round(255 * srgb(s * im.rgb[3 * p + c]));",
  "out[4 * p + c] = Math.round(255 * Math.min(1, Math.max(0, s * im.rgb[3 * p + c])));", "pixels differ from its EXR"),
 ("exposure ignored", "report_page.js", "const s = Math.pow(2, state.exposure), n", "const s = 1, n", "at +1 stop"),
 ("slider shows A only", "report_page.js", "src = x < split ? pa : pb;", "src = x < split ? pa : pa;", "slider 0"),
 ("slider does not redraw", "report_page.js", 'el.addEventListener("input", guarded(() => drawWipe(b)));', "", "slider 0"),
 ("slider split off by 3 columns", "report_page.js", "const split = Math.round(", "const split = 3 + Math.round(", "slider 0"),
 ("scrubber shows frame 0", "report_page.js", "return seq.images[Math.min(state.frameIndex, seq.images.length - 1)];", "return seq.images[0];", "is not frame"),
 ("scrubber label one ahead", "report_page.js", "label.textContent = `frame ${seq.frames[state.frameIndex]}", "label.textContent = `frame ${seq.frames[Math.min(state.frameIndex + 1, seq.frames.length - 1)]}", "label frame"),
 ("play does not advance", "report_page.js", "setFrame((state.frameIndex + 1) % seq.frames.length)", "setFrame(state.frameIndex)", "play did not move"),
 ("numbers shown to 2 digits", "report.py", 'return f"{v:.4g}"', 'return f"{v:.2g}"', "shows"),
 ("wrong number in a cell", "report.py", '("seconds", "irradiance_records", "radiance_records", "relmse_all", "relmse_glossy", "relmse_diffuse", "rmse"))',
  '("seconds", "irradiance_records", "radiance_records", "relmse_all", "relmse_glossy", "relmse_diffuse", "rmse")) if False else "".join(num(get(cj, f"{k}.{c}", cj_path) * 1.01, "compare.json", f"{k}.{c}") for c in ("seconds", "irradiance_records", "radiance_records", "relmse_all", "relmse_glossy", "relmse_diffuse", "rmse"))', "data-value"),
 ("ended miscounted", "report.py", "e = None if ex is None and ce is None else int(ex or 0) + int(ce or 0)", "e = None if ex is None and ce is None else int(ex or 0) + 2 * int(ce or 0) + 1", "derived ended"),
 ("flicker one frame off", "report.py", 'num(metrics["flicker_per_frame"][i - 1], None, None, f"flicker:{i}")', 'num(metrics["flicker_per_frame"][max(0, i - 2)], None, None, f"flicker:{i}")', "derived flicker"),
 ("bad input writes the page", "report.py", "        text = page.html()\n    except InputError as e:\n        print(",
  "        text = page.html()\n    except InputError as e:\n        write_atomic(out, 'partial')\n        print(", "output written"),
 ("default not ringed", "report.py", '"default" if r in default else ("hollow"', '"default" if r is None else ("hollow"', "default marks"),
 ("default ringed on the fastest run", "report.py", "        default = [r for r in srows if r[\"group\"] == \"grid\"", "        default = [min(srows, key=lambda r: r[\"seconds\"])] or [r for r in srows if r[\"group\"] == \"grid\"", "default marks"),
 ("block map tolerance inverted", "report.py", "if s <= 1 else np.array([120", "if s > 1 else np.array([120", "block map"),
 ("alive shows born", "report.py", "                v = val(i, key)\n", "                v = val(i, \"records_created\")\n", "records_alive: data-value"),
 ("FLIP of the wrong image", "report.py", 'flips[name], fm = flip_map(imgs[name], imgs["reference"])',
  'flips[name], fm = flip_map(imgs["diffuse"], imgs["reference"])', "derived flip:radiance"),
 ("error line without the file", "report.py", 'raise InputError(f"{path}: not valid JSON ({e})")', 'raise InputError(f"not valid JSON ({e})")',
  "bad input, malformed stats.json"),
 ("error in two lines", "report.py", '        print(f"{PROG}: error: {e}", file=sys.stderr)\n        return 2',
  '        print(f"{PROG}: error: {e}", file=sys.stderr)\n        print("see --help", file=sys.stderr)\n        return 2', "bad input, missing folder: stderr"),
]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--trc", default=os.path.join(ROOT, "build", "release", "trc"))
    p.add_argument("--out", default=os.path.join(ROOT, "out", "test-report-mutants"))
    p.add_argument("only", nargs="*", help="run only the mutants whose name contains one of these")
    args = p.parse_args()
    out = os.path.abspath(args.out)
    test = [sys.executable, os.path.join(ROOT, "tools", "test_report.py"), "--trc", os.path.abspath(args.trc), "--out", os.path.join(out, "test")]
    first = subprocess.run(test, capture_output=True, text=True)
    if first.returncode != 0:
        print(f"test_report.py fails without a mutant (exit {first.returncode}):\n{first.stdout}{first.stderr}")
        return 1
    results = []
    for name, file, old, new, expect in MUTANTS:
        if args.only and not any(o in name for o in args.only):
            continue
        ok = run_mutant(test, out, name, file, old, new, expect)
        results.append(ok)
    print(f"{sum(results)}/{len(results)} mutants caught")
    return 0 if all(results) else 1


def run_mutant(test, out, name, file, old, new, expect):
    d = os.path.join(out, "mutant")
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(os.path.join(ROOT, "tools"), os.path.join(d, "tools"), ignore=shutil.ignore_patterns("__pycache__"))
    path = os.path.join(d, "tools", file)
    with open(path) as f:
        s = f.read()
    if s.count(old) != 1:
        print(f"MISSED: {name}: the text to change is in {file} {s.count(old)} times, not once")
        return False
    with open(path, "w") as f:
        f.write(s.replace(old, new))
    p = subprocess.run(test + ["--reuse", "--report", os.path.join(d, "tools", "report.py")], capture_output=True, text=True, timeout=300)
    failed = [line for line in p.stdout.splitlines() if line.startswith("FAILED")]
    hit = [line for line in failed if expect in line]
    ok = p.returncode == 1 and bool(hit)
    print(f"{'caught' if ok else 'MISSED'}: {name} (exit {p.returncode}, {len(failed)} failed checks): "
          f"{(hit or failed or [p.stdout[-300:] + p.stderr[-300:]])[0][:230]}", flush=True)
    return ok


if __name__ == "__main__":
    sys.exit(main())

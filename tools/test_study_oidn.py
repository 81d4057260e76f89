#!/usr/bin/env python3
"""tools/study's OIDN competitors on a tiny study: glossy-spheres at 48x48, frames 0:2, references at 64 spp, the runs
Mitsuba 3 pt and Mitsuba 3 + OIDN at 4 spp, radiance + interpolated and trc + OIDN at 4 spp (--quick --runs).

Checks: both OIDN rows exist with finite positive relmse, flip, flicker and denoise_seconds; trc + OIDN is the same
trc run (its trc_total_seconds) plus the denoise time, so more seconds than the trc run; denoising lowers relMSE
below the noisy source's for Mitsuba at 4 spp, and for trc at 4 spp; summary.md lists both families as competitors
in the headline tables and has the trc + OIDN headline; --dry-run: --no-oidn plans no OIDN run, --no-mitsuba plans
trc + OIDN but no Mitsuba + OIDN.

    tools/test_study_oidn.py --trc PATH --out DIR
"""

import argparse
import csv
import math
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STUDY = os.path.join(ROOT, "tools", "study.py")
SCENE = os.path.join(ROOT, "scenes", "glossy-spheres.json")
RUNS = "mitsuba-spp4,mitsuba-oidn-spp4,radiance-interpolated-spp4,trc-oidn-interpolated-spp4"


def study(trc, out, *extra):
    cmd = [sys.executable, STUDY, "--quick", "--scenes", SCENE, "--frames", "0:2", "--ref-spp", "64", "--trc", trc,
           "--out", os.path.join(out, "study"), "--cache-dir", os.path.join(out, "cache"), "--quiet", *extra]
    return subprocess.run(cmd, capture_output=True, text=True)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--trc", required=True)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    failures, checks = [], 0

    def check(ok, what):
        nonlocal checks
        checks += 1
        if not ok:
            failures.append(what)
            print("FAILED: " + what)
        return ok

    r = study(args.trc, args.out, "--runs", RUNS)
    if not check(r.returncode == 0, f"the study exits 0, got {r.returncode}: {r.stderr.strip()[-800:]}"):
        return 1
    with open(os.path.join(args.out, "study", "results.csv"), newline="") as f:
        rows = {(r["mode"], r["spp"]): r for r in csv.DictReader(f)}
    check(sorted(rows) == sorted([("mitsuba", "4"), ("mitsuba-oidn", "4"), ("radiance", "4"), ("trc-oidn", "4")]),
          f"results.csv has the four runs, got {sorted(rows)}")
    num = lambda row, c: float(row[c]) if row.get(c) not in (None, "") else float("nan")
    for mode in ("mitsuba-oidn", "trc-oidn"):
        row = rows.get((mode, "4"))
        if not check(row is not None, f"a {mode} row"):
            continue
        for c in ("relmse", "flip", "flicker", "max_jump", "seconds", "denoise_seconds"):
            check(math.isfinite(num(row, c)) and num(row, c) > 0, f"{mode}: {c} is finite and > 0, got {row[c]!r}")
    trc, tro = rows.get(("radiance", "4")), rows.get(("trc-oidn", "4"))
    mit, mio = rows.get(("mitsuba", "4")), rows.get(("mitsuba-oidn", "4"))
    if trc and tro:
        check(num(tro, "trc_total_seconds") == num(trc, "trc_total_seconds"),
              f"trc + OIDN denoises the trc run itself: trc_total_seconds {tro['trc_total_seconds']} vs {trc['trc_total_seconds']}")
        check(num(tro, "seconds") > num(trc, "seconds"), f"trc + OIDN seconds {tro['seconds']} > trc's {trc['seconds']}")
        check(abs(num(tro, "seconds") - num(trc, "seconds") - num(tro, "denoise_seconds")) < 1e-3 * num(tro, "seconds") + 2e-6,
              f"trc + OIDN seconds {tro['seconds']} = trc's {trc['seconds']} + denoise {tro['denoise_seconds']}")
        check(num(tro, "relmse") < num(trc, "relmse"),
              f"trc + OIDN relMSE {tro['relmse']} < the noisy trc run's {trc['relmse']} (4 spp)")
    if mit and mio:
        check(num(mio, "relmse") < num(mit, "relmse"),
              f"Mitsuba + OIDN relMSE {mio['relmse']} < noisy Mitsuba's {mit['relmse']} (4 spp)")
        check(num(mio, "flip") < num(mit, "flip"), f"Mitsuba + OIDN FLIP {mio['flip']} < noisy Mitsuba's {mit['flip']} (4 spp)")
        check(num(mio, "seconds") > num(mio, "denoise_seconds"), "Mitsuba + OIDN seconds include the render")
    runs_dir = os.path.join(args.out, "study", "runs", "glossy-spheres")
    left = [n for d in os.listdir(runs_dir) for n in os.listdir(os.path.join(runs_dir, d)) if n.startswith("frame_")]
    check(not left, f"no frames left in runs/ without --keep-frames, found {left[:4]}")
    summary = open(os.path.join(args.out, "study", "summary.md"), encoding="utf-8").read()
    for name in ("Mitsuba 3 + OIDN", "trc + OIDN"):
        check(f"| {name} |" in summary, f"summary.md's headline tables list {name} as a competitor")
    check("### trc + OIDN" in summary and "trc + OIDN (interpolated) spp 4" in summary,
          "summary.md has the trc + OIDN headline with its run")

    for extra, want, unwanted in ((["--no-oidn"], [], ["mitsuba-oidn", "trc-oidn"]),
                                  (["--no-mitsuba"], ["trc-oidn"], ["mitsuba-oidn", "mitsuba "])):
        r = study(args.trc, args.out, "--dry-run", *extra)
        lines = [line.split()[1] + " " for line in r.stdout.splitlines() if line.startswith("  ") and not line.startswith("  note")]
        check(r.returncode == 0, f"--dry-run {extra} exits 0")
        for m in want:
            check(any(x.startswith(m + " ") for x in lines), f"--dry-run {extra} plans {m} runs")
        for m in unwanted:
            check(not any(x.startswith(m if m.endswith(" ") else m + " ") for x in lines), f"--dry-run {extra} plans no {m.strip()} run")
    print(f"{checks - len(failures)} of {checks} checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

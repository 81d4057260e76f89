#!/usr/bin/env python3
"""The accuracy–time study: every mode and setting of trc against a converged reference, per scene.

    tools/study [--quick | --production] [--scenes A.json,B.json] [--out DIR] [--cache-dir DIR] [--trc PATH]
        [--frames A:B] [--resolution WxH] [--ref-spp N] [--reference trc|mitsuba] [--variant V] [--no-mitsuba]
        [--no-oidn] [--runs PATTERNS] [--resume] [--keep-frames] [--dry-run] [--quiet]

(tools/study is the wrapper that makes the venv and the release build when they are missing,
then runs this file with .venv/bin/python.) For each scene it renders a reference sequence
(trc pt at --ref-spp, seed 77, cached on disk by scene content, frames, resolution, spp and
seed; delete --cache-dir after changing trc's pt), then a grid of runs over the same frames:

  group   runs (full grid; --quick in brackets)
  pt      trc --mode pt at spp 1,2,4,8,16,32,64,128 [1,2,4,8,16]
  grid    diffuse and radiance mode x --temporal off,lifespan,extrapolated,interpolated at the
          default settings, spp 2,4,8 [2,4], plus 16 for radiance off and 16,32 for radiance
          interpolated [8 for radiance interpolated];
          --temporal auto too where trc's auto plan is "records never expire" (only the camera
          moves). A scene without glossy materials gets no diffuse-mode runs: radiance mode
          is diffuse mode there (bit-identical images), the summary says so.
  sweep:* radiance + interpolated at spp 8 [4], one setting moved from its default:
          accuracy 0.5,2 [2]; temporal-accuracy 0.05,0.2,0.4 [0.4]; max-lifespan 5,10,20,40 [5];
          temporal-tau l2,band [band] (the SH sweeps' condition applies: radiance records only);
          sh-order 4,8,12 with --sh-order-policy lowest [8]; sh-order 4,8,12,20 with --sh-order-policy fixed [8]
          (the sweep of trc's default policy has the default run as its centre);
          hemisphere 8,16 [8]; light-samples 1,2,8 [1] (auto, 4 at the default accuracy, at the centre). The SH sweeps only where the scene has glossy materials. A value
          equal to the default is not re-run: the default run is the sweep's centre.
  mitsuba Mitsuba 3 pt (tools/mitsuba_scene.py, llvm_ad_rgb; Phong through the trcphong plugin,
          tools/mitsuba_phong.py) at spp 1,2,4,...,64 [1,4,16] on every scene the converter takes
          (every shipped scene), plus a Mitsuba reference at --ref-spp (seed 77, cached) that every
          run of the scene is also compared with (column relmse_vs_mitsuba).
  oidn    the denoisers as competitors, OIDN's RT filter (tools/denoise.py's denoise_image: pyoidn, hdr, CPU,
          quality high, auxiliaries prefiltered):
          mitsuba-oidn: Mitsuba 3 pt at the Mitsuba spp [4] and the albedo and shading-normal AOVs
          (Mitsuba's aov integrator "albedo:albedo,nn:sh_normal" alone, a second render at the same spp
          and seed: half the time of the aov integrator around the path integrator); the albedo clamped
          to [0, 1] for OIDN (Mitsuba's albedo AOV is the BSDF's eval_diffuse_reflectance, which for
          roughconductor, trc's ggx, is the lobe at wo = n times pi, up to ~20); each frame denoised
          with those auxiliaries; not with --no-mitsuba;
          trc-oidn: every radiance + interpolated grid run [spp 4] denoised from its frames' albedo and
          normal layers (docs/usage.md), the run's frames kept until then.

Runs are sequential, with trc's default threads (all cores); a failed run stops the study.
Per run (one results.csv row): seconds = trc's stats.json total_seconds + seconds_shading_plan
(total_seconds leaves out the shading plan, the BRDF SH tables radiance mode builds before the
first frame: 0.2-2 s; both are also columns, and process_seconds is the trc process's wall time); for
Mitsuba the sum over frames of converting the frame, mi.load_dict and mi.render, in this process,
after one untimed warm-up render of the first frame at the same spp (so the first JIT compile is
excluded; later recompiles are included; writing the EXRs is not). relmse = `trc diff TEST REF
--json` mean_relmse (per-frame mean of trc diff's relMSE on luminance); flicker and max_jump its
flicker and max_jump_test; flip = the per-frame mean of LDR-FLIP (flip_evaluator 1.7,
evaluate(ref, test, "LDR"), 67 pixels per degree) on the frames clamped to [0, 1] and sRGB-encoded
as trc's PNG previews (no 8-bit rounding); records = the sum of stats.json records_created
(0 for pt); peak_rss_mb = stats.json's (empty for Mitsuba). mitsuba-oidn: seconds = Mitsuba's (as above, the
AOV render) + OIDN's per frame, after one untimed warm-up render and denoise; trc-oidn: its trc run's seconds (the
same run's stats.json, copied to its folder; rendered again there when the run's frames are gone) + OIDN's seconds
on its frames (after one untimed warm-up denoise); column denoise_seconds is OIDN's part. Both are measured like
every run: trc diff and FLIP on the denoised frames.

Options and defaults:
  --production      the sizes users render: 256 px wide, frames 0:19, errors measured on frames 0:1 and 18:19
                    against a Mitsuba 3 reference at 1024 spp (no trc reference; relmse is against Mitsuba),
                    pt and Mitsuba at spp 4,16,64,256 rendering only those four frames (their seconds: the
                    per-frame mean times 20), radiance off at spp 4, radiance interpolated at spp 1,2,4,16,
                    the sweeps accuracy 0.5,2, temporal-accuracy 0.2,0.4, hemisphere 8, light-samples 1,2,8 and
                    sh-order 8,12 (policy lowest) and 4,12 (policy fixed) at spp 4,
                    on glossy-spheres, moving-light, flythrough, diffuse-room; plus glossy-spheres at 512 px
                    wide (frames 0:19, measured on 18:19; pt and Mitsuba 16,64,256, radiance interpolated 1,4,16),
                    left out when --resolution sets the size.
                    About an hour on 2 cores (default: off)
  --quick           48 px wide, frames 0:5 (ghosting: 18:23, where its sphere starts to move),
                    --ref-spp 64, the reduced grid above; 2-2.5 minutes on 2 shared cores
  --scenes LIST     comma-separated scene files (default: scenes/glossy-spheres.json,
                    scenes/moving-light.json,scenes/flythrough.json,scenes/diffuse-room.json,
                    scenes/ghosting.json)
  --out DIR         results.csv, summary.md, plots/, runs/ (default: out/study)
  --cache-dir DIR   reference sequences, DIR/<scene>/<key>/ (default: out/study-cache)
  --trc PATH        trc executable (default: build/release/trc)
  --frames A:B      frames for every scene (default: 0:29, glossy-spheres 0:59, ghosting 0:39,
                    clamped to the scene's frames; --quick 0:5, ghosting 18:23)
  --resolution WxH  image size for every scene (default: 96 px wide at the scene camera's
                    aspect ratio, e.g. 96x96, flythrough 96x72; --quick 48 px wide)
  --ref-spp N       the references' samples per pixel, trc and Mitsuba (default: 512; --quick 64);
                    the reference's own noise adds to every relMSE, about relMSE(pt 128 spp) / 4 at 512
  --reference R     trc: relmse against trc pt's reference, Mitsuba's too where it converts (relmse_vs_mitsuba);
                    mitsuba: against Mitsuba 3 pt's only, no trc reference (default: trc; --production mitsuba)
  --variant V       Mitsuba variant (default: llvm_ad_rgb)
  --no-mitsuba      no Mitsuba runs or reference, so no mitsuba-oidn (default: off)
  --no-oidn         no OIDN runs: neither mitsuba-oidn nor trc-oidn (default: off)
  --runs PATTERNS   comma-separated fnmatch patterns of run ids (the runs/ folder names, --dry-run's list: e.g.
                    radiance-interpolated-spp4, trc-oidn-*, mitsuba-oidn-spp16): only the matching runs are made;
                    a trc-oidn run without its radiance + interpolated run renders that run itself (default: all)
  --resume          keep the runs --out's results.csv already holds (the same run folder, frames and resolution;
                    their stats.json read back) and make only the others, e.g. sweeps added to a preset; not after
                    changing trc (default: off)
  --keep-frames     keep every run's EXR and PNG frames (default: off: only stats.json and
                    diff.json stay, the frames are deleted once measured)
  --dry-run         print the runs it would make and exit, writing nothing (default: off)
  --quiet           no progress lines on stderr (default: off)

Outputs: DIR/results.csv (one row per run), DIR/summary.md (headline ratios at equal error and
equal time against radiance off, trc pt, Mitsuba 3 pt, Mitsuba 3 + OIDN and trc + OIDN, then trc + OIDN's against
trc pt and both Mitsuba families; the settings on the radiance+interpolated Pareto front, the chosen defaults),
DIR/plots/<scene>-{error,flicker,records,lifespans,sweeps}.png, DIR/runs/<scene>/<run>/.
Paths given relative are taken from the current folder; the defaults are under the repository
root. All files are written under a temporary name and renamed.

Exit status: 0 success; 2 bad input (one line `study: error: ...` naming the file or option,
nothing written); 1 a run failed (the command is shown).
"""

import os

_CHILD_ENV = dict(os.environ)
# FLIP's OpenMP threads spin on a shared 2-core machine: one thread is 2-3x faster there.
os.environ.setdefault("OMP_NUM_THREADS", "1")

import csv  # noqa: E402
import fnmatch  # noqa: E402
import datetime  # noqa: E402
import hashlib  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import re  # noqa: E402
import shlex  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import denoise as dn  # noqa: E402
import mitsuba_scene as ms  # noqa: E402
import study_plots as sp  # noqa: E402
from tool_util import InputError, Parser  # noqa: E402

PROG = "study"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_SCENES = ["scenes/glossy-spheres.json", "scenes/moving-light.json", "scenes/flythrough.json",
                  "scenes/diffuse-room.json", "scenes/ghosting.json"]
TEMPORALS = ["off", "lifespan", "extrapolated", "interpolated"]
REF_SEED = 77

# The grids. Sweep values are the ones moved away from trc's default; the default run is the centre.
FULL = {
    "width": 96, "frames": (0, 29), "ref_spp": 512,
    "pt_spp": [1, 2, 4, 8, 16, 32, 64, 128],
    "cache_spp": [2, 4, 8], "extra_spp": {"off": [16], "interpolated": [16, 32]}, "sweep_spp": 8,
    "sweeps": {"accuracy": [0.5, 2], "temporal_accuracy": [0.05, 0.2, 0.4], "max_lifespan": [5, 10, 20, 40], "temporal_tau": ["l2", "band"],
               "sh_order": [4, 8, 12], "sh_order_fixed": [4, 8, 12, 20], "hemisphere": [8, 16], "light_samples": [1, 2, 8]},
    "mitsuba_spp": [1, 2, 4, 8, 16, 32, 64],
    "scene_frames": {"glossy-spheres": (0, 59), "ghosting": (0, 39)},
}
# The production preset (--production): the sizes users render. Errors are measured on pairs of consecutive frames
# (the first two and the last two: the cold start and the oldest records), against a Mitsuba 3 reference of those
# frames only; pt and Mitsuba need no history, so they render only those frames and their sequence time is the
# per-frame mean times the frames. The cached runs render every frame. One 512-px point on glossy-spheres.
PRODUCTION = {
    "width": 256, "frames": (0, 19), "ref_spp": 1024, "eval": "ends", "reference": "mitsuba",
    "modes": ["radiance"], "temporals": ["off", "interpolated"], "auto_runs": False,
    "pt_spp": [4, 16, 64, 256],
    "cache_spp": [4], "extra_spp": {"interpolated": [1, 2, 16]}, "sweep_spp": 4,
    "sweeps": {"accuracy": [0.5, 2], "temporal_accuracy": [0.2, 0.4], "hemisphere": [8], "light_samples": [1, 2, 8],
               "sh_order": [8, 12], "sh_order_fixed": [4, 12]},
    "mitsuba_spp": [4, 16, 64, 256],
    "scene_frames": {},
    "scenes": ["scenes/glossy-spheres.json", "scenes/moving-light.json", "scenes/flythrough.json",
               "scenes/diffuse-room.json"],
    "large": {"scene": "scenes/glossy-spheres.json", "width": 512, "eval_pairs": 1, "pt_spp": [16, 64, 256],
              "temporals": ["interpolated"],
              "cache_spp": [], "extra_spp": {"interpolated": [1, 4, 16]}, "sweeps": {}, "mitsuba_spp": [16, 64, 256]},
}
QUICK = {
    "width": 48, "frames": (0, 5), "ref_spp": 64,
    "pt_spp": [1, 2, 4, 8, 16],
    "cache_spp": [2, 4], "extra_spp": {"interpolated": [8]}, "sweep_spp": 4,
    "sweeps": {"accuracy": [2], "temporal_accuracy": [0.4], "max_lifespan": [5], "temporal_tau": ["band"],
               "sh_order": [8], "sh_order_fixed": [8], "hemisphere": [8], "light_samples": [1]},
    "mitsuba_spp": [1, 4, 16],
    "mitsuba_oidn_spp": [4], "trc_oidn_spp": [4],
    "scene_frames": {"ghosting": (18, 23)},
}
# setting -> (trc option, results.csv column, label)
SETTINGS = {
    "accuracy": ("--accuracy", "accuracy", "accuracy a"),
    "temporal_accuracy": ("--temporal-accuracy", "temporal_accuracy", "temporal accuracy a^t"),
    "max_lifespan": ("--max-lifespan", "max_lifespan", "max lifespan δtmax (inf plotted at 80)"),
    "temporal_tau": ("--temporal-tau", "temporal_tau", "τ of radiance records (0 irradiance, 1 l2, 2 band)"),
    "sh_order": ("--sh-order", "sh_order", "SH order (policy lowest)"),
    "sh_order_fixed": ("--sh-order", "sh_order", "SH order (policy fixed)"),
    "hemisphere": ("--hemisphere", "hemisphere", "hemisphere M"),
    "light_samples": ("--light-samples", "light_samples", "light samples per shading point"),
}
COLUMNS = ["scene", "mode", "temporal", "accuracy", "temporal_accuracy", "max_lifespan", "temporal_tau", "sh_order", "hemisphere",
           "light_samples", "spp", "frames", "seconds", "relmse", "flip", "flicker", "records", "peak_rss_mb",
           "group", "temporal_resolved", "sh_order_policy", "resolution", "relmse_vs_mitsuba", "relmse_ldr", "max_jump",
           "records_alive_mean", "trc_total_seconds", "seconds_shading_plan", "process_seconds", "denoise_seconds", "run"]
LUM = np.array([0.212671, 0.715160, 0.072169], dtype=np.float64)  # trc's luminance (core/util/math.h)
NEAR = 1.10  # "near the front": within 10% in error of the best run at equal or lower time


class RunError(Exception):
    """A run failed: reported with its command, exit status 1."""


# ---------------------------------------------------------------- small helpers

def log(args, text):
    if not args.quiet:
        print(f"{PROG}: {text}", file=sys.stderr, flush=True)


def fmt_duration(s):
    s = int(round(s))
    return f"{s // 60}m{s % 60:02d}s"


def fmt_num(v, digits=3):
    if isinstance(v, float) and math.isinf(v):
        return "inf"  # no --max-lifespan cap
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    if isinstance(v, (int, str)):
        return str(v)
    return f"{v:.{digits}g}"


def write_atomic(path, text):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def sha1_file(path):
    return hashlib.sha1(open(path, "rb").read()).hexdigest()


def run_command(cmd, capture=True):
    """Runs cmd; raises RunError with the command and its stderr tail on a non-zero exit."""
    r = subprocess.run(cmd, capture_output=capture, text=True, env=_CHILD_ENV)
    if r.returncode != 0:
        tail = (r.stderr or "").strip().splitlines()[-5:] if capture else []
        raise RunError(f"command failed with exit status {r.returncode}: {shlex.join(cmd)}"
                       + ("".join("\n  " + t for t in tail)))
    return r


def srgb(image):
    """trc's PNG encoding without the 8-bit rounding: clamp to [0, 1], sRGB OETF."""
    x = np.clip(np.nan_to_num(image, nan=0.0), 0.0, 1.0)
    return np.ascontiguousarray(np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055),
                                dtype=np.float32)


def frame_path(folder, f):
    return os.path.join(folder, "frame_%04d.exr" % f)


# ---------------------------------------------------------------- input

def parse_frames(text):
    m = re.fullmatch(r"(\d+):(\d+)", text or "")
    if not m or int(m.group(1)) > int(m.group(2)):
        raise InputError(f"--frames: expected A:B with 0 <= A <= B, got {text!r}")
    return int(m.group(1)), int(m.group(2))


def parse_resolution(text):
    m = re.fullmatch(r"(\d+)x(\d+)", text or "")
    if not m or int(m.group(1)) < 1 or int(m.group(2)) < 1:
        raise InputError(f"--resolution: expected WxH with W, H >= 1, got {text!r}")
    return int(m.group(1)), int(m.group(2))


def trc_defaults(trc):
    """{option: default text} from `trc render --help`."""
    r = subprocess.run([trc, "render", "--help"], capture_output=True, text=True, env=_CHILD_ENV)
    out = {}
    for line in (r.stdout + r.stderr).splitlines():
        m = re.match(r"^\s+(--[a-z-]+)\s.*\(default: (.*)\)\s*$", line)
        if m:
            out[m.group(1)] = m.group(2)
    if "--accuracy" not in out:
        raise InputError(f"--trc: {trc}: `trc render --help` does not list the options this study needs")
    return out


def as_number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return text
    if not math.isfinite(v):
        return v
    return int(v) if v == int(v) and "." not in str(text) else v


TAU_KINDS = ["irradiance", "l2", "band"]


def plot_value(setting, value):
    """A sweep value on its panel's x axis: the tau kinds by their index, an unbounded lifespan at 80."""
    if setting == "temporal_tau":
        return float(TAU_KINDS.index(value))
    v = float(value)
    return 80.0 if math.isinf(v) else v


class Scene:
    """A scene file, what trc info says about it, and the frames and resolution the study uses."""

    def __init__(self, path, args, grid, trc, large=None):
        self.path = path
        self.name = os.path.splitext(os.path.basename(path))[0]
        self.grid = dict(grid, **large) if large else grid  # the large point's runs replace the preset's
        if large:
            self.name += f"-{large['width']}"
        if not os.path.isfile(path):
            raise InputError(f"{path}: no such scene file")
        try:
            self.json = json.load(open(path, encoding="utf-8"))
        except (OSError, ValueError) as e:
            raise InputError(f"{path}: cannot read the scene: {e}")
        r = subprocess.run([trc, "info", path, "--json"], capture_output=True, text=True, env=_CHILD_ENV)
        if r.returncode != 0:
            msg = (r.stderr.strip().splitlines() or ["trc info failed"])[-1]
            raise InputError(f"{path}: {msg}")
        self.info = json.loads(r.stdout)
        self.glossy = bool(self.info["effects"].get("glossy_materials"))
        self.auto = self.info.get("temporal_auto", {})
        self.n_frames = int(self.info.get("frames", 1))
        if args.frames:
            self.frames = args.frames
            if self.frames[1] >= self.n_frames:
                raise InputError(f"--frames: {args.frames[0]}:{args.frames[1]} is out of range for {path} "
                                 f"(frames 0:{self.n_frames - 1})")
        else:
            a, b = grid["scene_frames"].get(self.name, grid["frames"])
            b = min(b, self.n_frames - 1)
            self.frames = (min(a, b), b)
        w, h = self.info["resolution"]
        width = self.grid["width"]
        self.resolution = (args.resolution if args.resolution and not large
                           else (width, max(1, int(round(width * h / w)))))
        frames = self.frame_list
        if grid.get("eval") == "ends" and len(frames) >= 4:
            pairs = [frames[:2], frames[-2:]]
            self.eval_runs = pairs[-self.grid.get("eval_pairs", 2):]
        else:
            self.eval_runs = [frames]
        self.render_block = self.json.get("render", {}) if isinstance(self.json.get("render"), dict) else {}
        self.mitsuba_reason = None
        if args.no_mitsuba:
            self.mitsuba_reason = "--no-mitsuba"
        else:
            try:
                ms.check_supported(self.json, path)
            except ms.InputError as e:
                self.mitsuba_reason = f"the converter refuses it: {e}"
        self.mitsuba = self.mitsuba_reason is None
        self.oidn = not args.no_oidn

    @property
    def frames_text(self):
        return f"{self.frames[0]}:{self.frames[1]}"

    @property
    def res_text(self):
        return f"{self.resolution[0]}x{self.resolution[1]}"

    @property
    def frame_list(self):
        return list(range(self.frames[0], self.frames[1] + 1))

    @property
    def eval_frames(self):
        """The frames errors are measured on (every frame, except in --production)."""
        return [f for run in self.eval_runs for f in run]

    @property
    def eval_text(self):
        return ", ".join(f"{r[0]}:{r[-1]}" for r in self.eval_runs)

    @property
    def eval_only(self):
        """Whether pt and Mitsuba render only the measured frames (their time scaled to the sequence)."""
        return len(self.eval_frames) < len(self.frame_list)


# ---------------------------------------------------------------- the plan

class Run:
    def __init__(self, scene, mode, temporal, spp, group, opts=None, setting=None, value=None):
        self.scene, self.mode, self.temporal, self.spp, self.group = scene, mode, temporal, spp, group
        self.opts = opts or []
        self.setting, self.value = setting, value
        self.source = None  # trc-oidn: the radiance + interpolated run whose frames it denoises
        self.keep_frames = False  # a trc-oidn run denoises this run's frames: they stay until it has
        parts = [mode] + ([temporal] if temporal else []) + [f"spp{spp}"]
        if setting:
            parts.append(f"{setting}{value}")
        self.id = "-".join(str(p) for p in parts)

    def describe(self):
        s = f"{self.mode}" + (f" {self.temporal}" if self.temporal else "") + f" spp {self.spp}"
        if self.setting:
            s += f" {SETTINGS[self.setting][0]} {self.value}" + (f" (policy {POLICY[self.setting]})" if self.setting in POLICY else "")
        return s

    def cost(self):
        """Rough relative cost, for the ETA only."""
        w, h = self.scene.resolution
        k = w * h * len(self.scene.frame_list) / (96 * 96 * 30)
        if self.mode in ("mitsuba", "mitsuba-oidn", "pt"):
            k *= len(self.scene.eval_frames) / len(self.scene.frame_list)
        if self.mode in ("mitsuba", "mitsuba-oidn"):
            return k * (0.33 * self.spp + 1.5 + 2.0 * (self.mode == "mitsuba-oidn"))
        if self.mode == "trc-oidn":
            return k * 2.0
        if self.mode == "pt":
            return k * 0.2 * self.spp
        base = {"off": 25.0, "auto": 4.0}.get(self.temporal, 8.0)
        if self.setting == "sh_order_fixed":
            base *= 1.5
        if self.mode == "radiance" and self.scene.glossy:
            base *= 1.3
        return k * (base + 0.15 * self.spp)


# The --sh-order-policy each SH sweep passes; the one equal to trc's default policy contains the default run.
POLICY = {"sh_order": "lowest", "sh_order_fixed": "fixed"}


def default_policy(setting, defaults):
    """Whether the SH sweep `setting` runs trc's default --sh-order-policy (so the default run is its centre)."""
    return POLICY.get(setting) == defaults.get("--sh-order-policy")


def effective_default(scene, setting, defaults):
    """The value a run without the option gets: the scene's render block, else trc's default."""
    opt = SETTINGS[setting][0]
    key = opt[2:]
    if key in scene.render_block:
        return as_number(str(scene.render_block[key]))
    return as_number(defaults.get(opt))


def plan(scenes, defaults, patterns=None):
    """Per scene: (runs, notes), notes being what was not run and why; patterns (--runs): keep only the runs whose id
    matches one of these fnmatch patterns."""
    out = []
    for sc in scenes:
        grid = sc.grid
        runs, notes = [], []
        for spp in grid["pt_spp"]:
            runs.append(Run(sc, "pt", "", spp, "pt"))
        modes = [m for m in grid.get("modes", ["diffuse", "radiance"]) if sc.glossy or m == "radiance"]
        if not sc.glossy and "diffuse" in grid.get("modes", ["diffuse"]):
            notes.append("no diffuse-mode runs: the scene has no glossy materials, so radiance mode is diffuse mode "
                         "(irradiance records only; bit-identical images)")
        for mode in modes:
            for t in grid.get("temporals", TEMPORALS):
                spps = grid["cache_spp"] + (grid["extra_spp"].get(t, []) if mode == "radiance" else [])
                for spp in spps:
                    runs.append(Run(sc, mode, t, spp, "grid"))
        if sc.auto.get("never_expire"):
            for spp in (grid["cache_spp"] + grid["extra_spp"].get("interpolated", [])) * grid.get("auto_runs", True):
                runs.append(Run(sc, "radiance", "auto", spp, "grid"))
        else:
            notes.append(f"no --temporal auto runs: trc's auto plan here is {sc.auto.get('mode', '?')} "
                         f"({sc.auto.get('why', '')}), already in the grid")
        for setting, values in grid["sweeps"].items():
            if (setting.startswith("sh_order") or setting == "temporal_tau") and not sc.glossy:
                notes.append(f"no {SETTINGS[setting][2]} sweep: no glossy materials, so no radiance records")
                continue
            default = effective_default(sc, setting, defaults)
            for v in values:
                if v == default and (setting not in POLICY or default_policy(setting, defaults)):
                    continue
                opts = [SETTINGS[setting][0], str(v)] + (["--sh-order-policy", POLICY[setting]] if setting in POLICY else [])
                runs.append(Run(sc, "radiance", "interpolated", grid["sweep_spp"], f"sweep:{setting}", opts, setting, v))
        if sc.mitsuba:
            for spp in grid["mitsuba_spp"]:
                runs.append(Run(sc, "mitsuba", "", spp, "mitsuba"))
        else:
            notes.append(f"no Mitsuba runs: {sc.mitsuba_reason}")
        if sc.oidn:
            if sc.mitsuba:
                for spp in grid.get("mitsuba_oidn_spp", grid["mitsuba_spp"]):
                    runs.append(Run(sc, "mitsuba-oidn", "", spp, "oidn"))
            sources = {r.spp: r for r in runs if r.group == "grid" and r.mode == "radiance" and r.temporal == "interpolated"}
            for spp in grid.get("trc_oidn_spp", sorted(sources)):
                r = Run(sc, "trc-oidn", "interpolated", spp, "oidn")
                r.source = sources.get(spp) or Run(sc, "radiance", "interpolated", spp, "grid")
                runs.append(r)
        else:
            notes.append("no OIDN runs: --no-oidn")
        if patterns:
            keep = [r for r in runs if any(fnmatch.fnmatchcase(r.id, p) for p in patterns)]
            notes.append(f"--runs: {len(keep)} of the {len(runs)} planned runs")
            runs = keep
        for r in runs:
            if r.source in runs:
                r.source.keep_frames = True
        out.append((runs, notes))
    return out


# ---------------------------------------------------------------- references

def ref_key(sc, renderer, spp, seed, extra=""):
    frames = sc.frames if not sc.eval_only else [sc.frames, sc.eval_frames]
    h = hashlib.sha1(json.dumps([sha1_file(sc.path), renderer, frames, sc.resolution, spp, seed, extra]).encode())
    return f"{renderer}-{sc.res_text}-f{sc.frames[0]}-{sc.frames[1]}-spp{spp}-seed{seed}-{h.hexdigest()[:10]}"


def complete(folder, sc):
    return os.path.isfile(os.path.join(folder, "done.json")) and all(
        os.path.isfile(frame_path(folder, f)) for f in sc.eval_frames)


def trc_frames(args, sc, out, spp, seed, extra=()):
    """trc render of the measured frames into out, one call per run of consecutive frames; the stats.json of each."""
    stats = []
    for frames in sc.eval_runs:
        cmd = [args.trc, "render", sc.path, "--quiet", "--out", out, "--mode", "pt", "--spp", str(spp), "--seed", str(seed),
               "--frames", f"{frames[0]}:{frames[-1]}", "--resolution", sc.res_text] + list(extra)
        run_command(cmd)
        stats.append(json.load(open(os.path.join(out, "stats.json"))))
    return stats


def trc_reference(args, sc, spp, seed):
    """The cached pt reference folder; renders it (into a temporary folder, then renamed) when missing."""
    folder = os.path.join(args.cache_dir, sc.name, ref_key(sc, "trc-pt", spp, seed))
    if complete(folder, sc):
        return folder, True
    tmp = folder + ".partial"
    shutil.rmtree(tmp, ignore_errors=True)
    stats = trc_frames(args, sc, tmp, spp, seed)
    write_atomic(os.path.join(tmp, "done.json"), json.dumps({"frames": sc.eval_frames, "spp": spp, "seed": seed,
                                                            "seconds": sum(st["total_seconds"] for st in stats)}) + "\n")
    shutil.rmtree(folder, ignore_errors=True)
    os.replace(tmp, folder)
    return folder, False


def mitsuba_sequence(args, sc, spp, seed, out):
    """Renders the measured frames with Mitsuba 3 into out/frame_NNNN.exr; returns the timed seconds (see the docstring)."""
    try:
        return _mitsuba_sequence(args, sc, spp, seed, out)
    except ms.InputError:
        raise
    except Exception as e:  # Mitsuba/Dr.Jit raise RuntimeError and friends
        raise RunError(f"Mitsuba render of {sc.path} (frames {sc.frames_text}, {sc.res_text}, {spp} spp, seed {seed}, "
                       f"variant {args.variant}) failed: {type(e).__name__}: {e}")


def _mitsuba_sequence(args, sc, spp, seed, out):
    first = sc.eval_frames[0]
    mi, scene, _ = ms.load_frame(sc.path, first, spp, None, sc.resolution, seed, args.variant)
    ms.render_loaded(mi, scene, spp, seed)  # warm-up, untimed: the first JIT compile
    seconds = 0.0
    for f in sc.eval_frames:
        start = time.perf_counter()
        mi, scene, _ = ms.load_frame(sc.path, f, spp, None, sc.resolution, seed, args.variant)
        image, _ = ms.render_loaded(mi, scene, spp, seed)
        seconds += time.perf_counter() - start
        ms.write_exr(frame_path(out, f), image)
    return seconds


def mitsuba_oidn_sequence(args, sc, spp, seed, out):
    """Mitsuba 3 + OIDN: renders the measured frames and their albedo and shading-normal AOVs
    (ms.render_loaded_aovs: the path integrator, then Mitsuba's aov integrator alone, same spp and seed) and denoises
    each with denoise.py's OIDN call (albedo clamped to [0, 1], as OIDN requires); writes the denoised
    out/frame_NNNN.exr. Returns (seconds of convert + load + render + AOVs + denoise, the denoise part), after an
    untimed warm-up render and denoise of the first frame."""
    try:
        first = sc.eval_frames[0]
        mi, scene, _ = ms.load_frame(sc.path, first, spp, None, sc.resolution, seed, args.variant)
        colour, albedo, normal, _ = ms.render_loaded_aovs(mi, scene, spp, seed)  # warm-up, untimed
        dn.denoise_image(colour, np.clip(albedo, 0.0, 1.0), normal)
        seconds = denoise_seconds = 0.0
        for f in sc.eval_frames:
            start = time.perf_counter()
            mi, scene, _ = ms.load_frame(sc.path, f, spp, None, sc.resolution, seed, args.variant)
            colour, albedo, normal, _ = ms.render_loaded_aovs(mi, scene, spp, seed)
            seconds += time.perf_counter() - start
            image, d = dn.denoise_image(colour, np.clip(albedo, 0.0, 1.0), normal)
            seconds += d
            denoise_seconds += d
            ms.write_exr(frame_path(out, f), image)
        return seconds, denoise_seconds
    except ms.InputError:
        raise
    except Exception as e:  # Mitsuba/Dr.Jit/OIDN raise RuntimeError and friends
        raise RunError(f"Mitsuba + OIDN of {sc.path} (frames {sc.frames_text}, {sc.res_text}, {spp} spp, seed {seed}, "
                       f"variant {args.variant}) failed: {type(e).__name__}: {e}")


def mitsuba_reference(args, sc, spp, seed):
    folder = os.path.join(args.cache_dir, sc.name, ref_key(sc, "mitsuba-pt", spp, seed, args.variant))
    if complete(folder, sc):
        return folder, True
    tmp = folder + ".partial"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    seconds = mitsuba_sequence(args, sc, spp, seed, tmp)
    write_atomic(os.path.join(tmp, "done.json"), json.dumps({"mitsuba_spp": spp, "seed": seed, "seconds": seconds}) + "\n")
    shutil.rmtree(folder, ignore_errors=True)
    os.replace(tmp, folder)
    return folder, False


# ---------------------------------------------------------------- one run

def trc_diff(args, test, ref):
    return json.loads(run_command([args.trc, "diff", test, ref, "--json"]).stdout)


def eval_diff(args, sc, test, ref):
    """trc diff of the measured frames: {mean_relmse, flicker, max_jump_test}, means over the runs of consecutive
    frames (so flicker never spans a gap), each run diffed in a folder of links to its frames."""
    if not sc.eval_only:
        return trc_diff(args, test, ref)
    parts = []
    for frames in sc.eval_runs:
        dirs = []
        for side, src in (("test", test), ("ref", ref)):
            d = os.path.join(test, f"eval-{frames[0]}-{side}")
            shutil.rmtree(d, ignore_errors=True)
            os.makedirs(d)
            for f in frames:
                os.symlink(frame_path(src, f), frame_path(d, f))
            dirs.append(d)
        parts.append(trc_diff(args, *dirs))
        for d in dirs:
            shutil.rmtree(d)
    return {"mean_relmse": float(np.mean([p["mean_relmse"] for p in parts])),
            "flicker": float(np.mean([p["flicker"] for p in parts])),
            "max_jump_test": max(p["max_jump_test"] for p in parts), "parts": parts}


def relmse_ldr(test, ref):
    """trc diff's relMSE, (Yt - Yr)^2 / (Yr^2 + 0.01) on luminance, of the frames clamped to [0, 1]."""
    yt = np.clip(test, 0.0, 1.0) @ LUM
    yr = np.clip(ref, 0.0, 1.0) @ LUM
    return float(np.mean((yt - yr) ** 2 / (yr * yr + 0.01)))


def image_metrics(test_dir, refs, frames):
    """(per-frame mean LDR-FLIP, per-frame mean relmse_ldr) of the test frames against refs [(linear, sRGB)]."""
    import flip_evaluator as flip
    flips, rels = [], []
    for f, (ref, ref_srgb) in zip(frames, refs):
        test = ms.read_exr(frame_path(test_dir, f))
        _, mean, _ = flip.evaluate(ref_srgb, srgb(test), "LDR", inputsRGB=True, applyMagma=False)
        flips.append(float(mean))
        rels.append(relmse_ldr(test, ref))
    return float(np.mean(flips)), float(np.mean(rels))


def run_dir(args, run):
    return os.path.join(args.out, "runs", run.scene.name, run.id)


def trc_command(args, run, out):
    sc = run.scene
    cmd = [args.trc, "render", sc.path, "--quiet", "--out", out, "--mode", run.mode, "--spp", str(run.spp),
           "--frames", sc.frames_text, "--resolution", sc.res_text]
    if run.mode != "pt":
        cmd += ["--temporal", run.temporal]
    return cmd + run.opts


def trc_row(run, stats, row):
    """The row's trc columns from the run's stats.json."""
    s = stats["settings"]
    # total_seconds leaves out the shading plan (the BRDF SH tables, built before the first frame): added here
    row["trc_total_seconds"] = stats["total_seconds"]
    row["seconds_shading_plan"] = stats.get("seconds_shading_plan", 0.0)
    row["seconds"] = row["trc_total_seconds"] + row["seconds_shading_plan"]
    row["peak_rss_mb"] = stats.get("peak_rss_mb")
    row["records"] = sum(f.get("records_created", 0) for f in stats["frames"])
    if run.mode != "pt":
        t = stats.get("temporal", {})
        # --max-lifespan auto as the run resolved it (stats.json's temporal block)
        row.update(accuracy=s.get("accuracy"), temporal_accuracy=round(s["temporal_accuracy"], 6),
                   max_lifespan=t.get("max_lifespan", s.get("max_lifespan")), hemisphere=s.get("hemisphere"), light_samples=s.get("light_samples"))
        if run.mode == "radiance":
            row.update(sh_order=s.get("sh_order"), sh_order_policy=s.get("sh_order_policy"), temporal_tau=s.get("temporal_tau"))
        row["temporal_resolved"] = t.get("mode", run.temporal) + (" (never expire)" if t.get("never_expire") else "")
        row["records_alive_mean"] = float(np.mean([f.get("records_alive", 0) for f in stats["frames"]]))


def delete_frames(folder):
    for name in os.listdir(folder):
        if name.startswith("frame_") and (name.endswith(".exr") or name.endswith(".png")):
            os.remove(os.path.join(folder, name))


def trc_oidn(args, run, out, row):
    """trc + OIDN: denoises the frames of run.source (rendered again into out/trc when they are gone, e.g. after
    --resume or --runs without it) with denoise.py, albedo and normal layers; the row has the source's trc columns and
    seconds = trc's + the denoise seconds (the measured frames' denoise time, per sequence). Returns the stats."""
    sc, src = run.scene, run.source
    src_dir = run_dir(args, src)
    if not (os.path.isfile(os.path.join(src_dir, "stats.json")) and all(
            os.path.isfile(frame_path(src_dir, f)) for f in sc.eval_frames)):
        src_dir = os.path.join(out, "trc")
        run_command(trc_command(args, src, src_dir))
    stats = json.load(open(os.path.join(src_dir, "stats.json")))
    write_atomic(os.path.join(out, "stats.json"), json.dumps(stats) + "\n")
    srun = Run(sc, "radiance", src.temporal, src.spp, "oidn")
    trc_row(srun, stats, row)
    paths = [frame_path(src_dir, f) for f in sc.eval_frames]
    try:
        for path in paths:
            dn.check_channels(path, True)
        dn.denoise_image(dn.stack(dn.read_channels(paths[0]), dn.COLOUR))  # warm-up, untimed (library load)
        seconds = dn.denoise_frames(paths, out, png=False)
    except dn.InputError as e:
        raise RunError(f"OIDN of {src_dir} failed: {e}")
    row["denoise_seconds"] = sum(seconds) * len(sc.frame_list) / len(sc.eval_frames)
    row["seconds"] += row["denoise_seconds"]
    if src_dir == os.path.join(out, "trc"):
        shutil.rmtree(src_dir)
    elif not args.keep_frames:
        delete_frames(src_dir)  # kept for this run (Run.keep_frames)
    return stats


def execute(args, run, ref_dir, refs, mi_ref_dir):
    """Runs one study run; returns (row, stats or None)."""
    sc = run.scene
    out = run_dir(args, run)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    row = {c: None for c in COLUMNS}
    row.update(scene=sc.name, mode=run.mode, temporal=run.temporal or None, spp=run.spp, frames=sc.frames_text,
               resolution=sc.res_text, group=run.group, run=os.path.relpath(out, args.out))
    stats = None
    start = time.perf_counter()
    scale = len(sc.frame_list) / len(sc.eval_frames)  # pt and Mitsuba: the measured frames' time, per sequence
    if run.mode == "mitsuba":
        row["seconds"] = mitsuba_sequence(args, sc, run.spp, 0, out) * scale
    elif run.mode == "mitsuba-oidn":
        seconds, denoise_seconds = mitsuba_oidn_sequence(args, sc, run.spp, 0, out)
        row["seconds"], row["denoise_seconds"] = seconds * scale, denoise_seconds * scale
    elif run.mode == "trc-oidn":
        stats = trc_oidn(args, run, out, row)
    elif run.mode == "pt" and sc.eval_only:
        parts = trc_frames(args, sc, out, run.spp, 0)
        row["trc_total_seconds"] = sum(st["total_seconds"] for st in parts) * scale
        row["seconds_shading_plan"] = 0.0
        row["seconds"] = row["trc_total_seconds"]
        row["peak_rss_mb"] = max(st.get("peak_rss_mb", 0) for st in parts)
        row["records"] = 0
    else:
        run_command(trc_command(args, run, out))
        stats = json.load(open(os.path.join(out, "stats.json")))
        trc_row(run, stats, row)
    row["process_seconds"] = time.perf_counter() - start
    d = eval_diff(args, sc, out, ref_dir)
    write_atomic(os.path.join(out, "diff.json"), json.dumps(d) + "\n")
    row.update(relmse=d["mean_relmse"], flicker=d["flicker"], max_jump=d["max_jump_test"])
    if mi_ref_dir:
        row["relmse_vs_mitsuba"] = eval_diff(args, sc, out, mi_ref_dir)["mean_relmse"]
    row["flip"], row["relmse_ldr"] = image_metrics(out, refs, sc.eval_frames)
    if not args.keep_frames and not run.keep_frames:
        delete_frames(out)
    return row, stats


def write_csv(path, rows):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r[k] is None else (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k])) for k in COLUMNS})
    write_atomic(path, buf.getvalue())


# ---------------------------------------------------------------- analysis

def interp_loglog(x, xs, ys):
    """Linear interpolation of log y in log x between the bracketing points (xs increasing)."""
    for i in range(len(xs) - 1):
        if xs[i] <= x <= xs[i + 1]:
            if xs[i + 1] == xs[i]:
                return ys[i]
            u = (math.log(x) - math.log(xs[i])) / (math.log(xs[i + 1]) - math.log(xs[i]))
            return math.exp(math.log(ys[i]) + u * (math.log(ys[i + 1]) - math.log(ys[i])))
    return ys[0] if x == xs[0] else None


def equal_error(front, e):
    """The competitor's time at error e on its front, or (None, bound text)."""
    ts, es = [p[0] for p in front], [p[1] for p in front]
    if e > es[0]:
        return None, "fastest", ts[0]
    if e < es[-1]:
        return None, "slowest", ts[-1]
    # errors decrease along the front: interpolate log t in log e on the reversed arrays
    t = interp_loglog(e, es[::-1], ts[::-1])
    return t, None, None


def equal_time(front, t):
    ts, es = [p[0] for p in front], [p[1] for p in front]
    if t < ts[0]:
        return None, "fastest", es[0]
    if t > ts[-1]:
        return None, "slowest", es[-1]
    return interp_loglog(t, ts, es), None, None


def fam_rows(rows, mode, temporal=None, grid_only=True):
    out = [r for r in rows if r["mode"] == mode and (temporal is None or (r["temporal"] or "") == temporal)]
    if grid_only:
        out = [r for r in out if not r["group"].startswith("sweep")]
    return [r for r in out if r["relmse"] and r["relmse"] > 0 and r["seconds"] > 0]


def front_of(rows, key="relmse"):
    return sp.pareto_front([(r["seconds"], r[key], r) for r in rows if r.get(key) and r[key] > 0])


def headline_lines(cached, competitors, headline_spp, key="relmse"):
    """Table rows: each cached run against each competitor family at equal error and equal time, the error being
    column `key` (relmse or flip)."""
    name_of = {"relmse": "relMSE", "flip": "FLIP"}[key]
    lines = [f"| cached run | s | {name_of} | flicker | vs | their s at equal error | speed-up | their {name_of} at equal time | "
             "error ratio (theirs/cached) | flicker ratio (theirs/cached, equal time) |",
             "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|"]
    for c in cached:
        for name, rows in competitors:
            front = front_of(rows, key)
            if not front:
                lines.append(f"| | | | | {name} | no runs | | | | |")
                continue
            t_eq, side, bound = equal_error(front, c[key])
            if t_eq is not None:
                ee = f"{fmt_num(t_eq)} | {t_eq / c['seconds']:.2f}×"
            elif side == "slowest":
                ee = (f"> {fmt_num(bound)} (beyond the sampled range: their best is {fmt_num(front[-1][1])}) | "
                      f"> {bound / c['seconds']:.2f}×")
            else:
                ee = (f"< {fmt_num(bound)} (beyond the sampled range: their fastest is already {fmt_num(front[0][1])}) | "
                      f"< {bound / c['seconds']:.2f}×")
            e_eq, side, bound = equal_time(front, c["seconds"])
            if e_eq is not None:
                et = f"{fmt_num(e_eq)} | {e_eq / c[key]:.2f}"
            elif side == "fastest":
                et = (f"≥ {fmt_num(bound)} (beyond the sampled range: their fastest takes {fmt_num(front[0][0])} s) | "
                      f"≥ {bound / c[key]:.2f}")
            else:
                et = (f"≤ {fmt_num(bound)} (beyond the sampled range: their slowest takes {fmt_num(front[-1][0])} s) | "
                      f"≤ {bound / c[key]:.2f}")
            ffront = front_of(rows, "flicker")
            fr = "-"
            if ffront and c["flicker"]:
                f_eq, side, bound = equal_time(ffront, c["seconds"])
                if f_eq is not None:
                    fr = f"{f_eq / c['flicker']:.2f}"
                else:
                    fr = f"{'≥' if side == 'fastest' else '≤'} {bound / c['flicker']:.2f} (beyond the sampled range)"
            label = f"{c['mode']} {c['temporal']} spp {c['spp']}".replace("trc-oidn interpolated", "trc + OIDN (interpolated)")
            if c["spp"] == headline_spp:
                label = f"**{label}**"
            lines.append(f"| {label} | {fmt_num(c['seconds'])} | {fmt_num(c[key])} | {fmt_num(c['flicker'])} | "
                         f"{name} | {ee} | {et} | {fr} |")
    return lines


def status_text(row, pool):
    """Where row lies against the runs of pool: the best relMSE among those at equal or lower time."""
    best = min(r["relmse"] for r in pool if r["seconds"] <= row["seconds"] * (1 + 1e-9))
    if row["relmse"] <= best:
        return "on"
    excess = 100 * (row["relmse"] / best - 1)
    pct = f"+{excess:.1f}%" if excess < 10 else f"+{excess:.0f}%"
    return ("near" if row["relmse"] <= NEAR * best else "off") + f" ({pct})"


def setting_table(rows, grid, defaults):
    """Per setting, the radiance+interpolated runs of each value and where they lie against the family's front
    and against the other values of the same setting. Returns (lines, {setting: status dict})."""
    family = fam_rows(rows, "radiance", "interpolated", grid_only=False)
    if not family:
        return [], {}
    centre = [r for r in family if r["group"] == "grid" and r["spp"] == grid["sweep_spp"]]
    lines = ["| setting | value | spp | s | relMSE | relMSE LDR | flicker | records | time, relMSE vs default | "
             "vs the family's front | vs the setting's other values |",
             "|---|---|---:|---:|---:|---:|---:|---:|---|---|---|"]
    status = {}

    def good(text):
        return text == "on" or text.startswith("near")

    def add(setting, label, col, runs, is_default):
        st = status.setdefault(setting, {"family": None, "sweep": None, "on_family": [], "on_sweep": []})
        for r in sorted(runs, key=lambda r: plot_value(setting, r[col])):
            fam_st, sweep_st = status_text(r, family), status_text(r, runs)
            if good(fam_st):
                st["on_family"].append(fmt_num(r[col]))
            if good(sweep_st):
                st["on_sweep"].append(fmt_num(r[col]))
            d = is_default(r)
            rel = (f"{r['seconds'] / centre[0]['seconds']:.2f}×, {r['relmse'] / centre[0]['relmse']:.3f}×"
                   if centre and setting != "spp" else "-")
            lines.append(f"| {label} | {fmt_num(r[col])}{' (default)' if d else ''} | {r['spp']} | {fmt_num(r['seconds'])} | "
                         f"{fmt_num(r['relmse'])} | {fmt_num(r['relmse_ldr'])} | {fmt_num(r['flicker'])} | {r['records']} | "
                         f"{rel} | {fam_st} | {sweep_st} |")
            if d:
                st["family"], st["sweep"] = fam_st, sweep_st

    for setting in grid["sweeps"]:
        col = SETTINGS[setting][1]
        runs = [r for r in family if r["group"] == f"sweep:{setting}"]
        if not runs:
            continue
        centred = setting not in POLICY or default_policy(setting, defaults)
        add(setting, SETTINGS[setting][2], col, runs + centre if centred else runs,
            lambda r, centred=centred: centred and r["group"] == "grid")
    add("spp", "spp (default settings)", "spp", [r for r in family if r["group"] == "grid"], lambda r: False)
    return lines, status


def speed_lines(pt, mitsuba, n_frames):
    """trc pt against Mitsuba 3 at equal spp: seconds per frame and their ratio."""
    mi = {r["spp"]: r for r in mitsuba}
    both = [r for r in sorted(pt, key=lambda r: r["spp"]) if r["spp"] in mi]
    if not both:
        return []
    L = ["", "trc pt against Mitsuba 3 at equal spp (seconds per frame; Mitsuba's after its warm-up compile):", "",
         "| spp | trc pt s/frame | Mitsuba s/frame | trc / Mitsuba | trc relMSE | Mitsuba relMSE |", "|---:|---:|---:|---:|---:|---:|"]
    for r in both:
        m = mi[r["spp"]]
        L.append(f"| {r['spp']} | {fmt_num(r['seconds'] / n_frames)} | {fmt_num(m['seconds'] / n_frames)} | "
                 f"{r['seconds'] / m['seconds']:.2f} | {fmt_num(r['relmse'])} | {fmt_num(m['relmse'])} |")
    return L


def scene_summary(sc, rows, notes, grid, defaults, refs):
    L = [f"## {sc.name} (`{sc.path}`)", ""]
    ref_dir, ref_cached, mi_ref, mi_cached, ref_vs_mi = refs
    ref_name = {"trc": "trc pt", "mitsuba": "Mitsuba 3 pt"}[references(sc)[0]]
    L.append(f"Frames {sc.frames_text} ({len(sc.frame_list)}), {sc.res_text}, the scene's bounces; "
             f"reference: {ref_name} at {grid['ref_spp']} spp, seed {REF_SEED} (`{ref_dir}`{', cached' if ref_cached else ''}).")
    if sc.eval_only:
        L.append(f"Errors are measured on frames {sc.eval_text} (each a run of consecutive frames, so flicker is measured "
                 f"within it); pt and Mitsuba render only those frames, and their seconds are the per-frame mean times "
                 f"{len(sc.frame_list)} frames. The cached runs render all {len(sc.frame_list)} frames.")
    if mi_ref:
        L.append(f"Mitsuba 3 reference at {grid['ref_spp']} spp, seed {REF_SEED} (`{mi_ref}`{', cached' if mi_cached else ''}); "
                 f"trc's reference against it: relMSE {fmt_num(ref_vs_mi)} (noise of both plus any disagreement; "
                 "column relmse_vs_mitsuba).")
    for n in notes:
        L.append(f"- {n}")
    pt = fam_rows(rows, "pt")
    if pt:
        best = max(pt, key=lambda r: r["spp"])
        L.append(f"- reference noise: pt at {best['spp']} spp has relMSE {fmt_num(best['relmse'])}; if that is all noise, the "
                 f"reference's own is about {fmt_num(best['relmse'] * best['spp'] / grid['ref_spp'])}, a floor under every error here.")
    L.append("")
    cached = sorted(fam_rows(rows, "radiance", "interpolated"), key=lambda r: r["spp"])
    comps = [("radiance off", fam_rows(rows, "radiance", "off")), ("trc pt", pt)]
    if sc.mitsuba:
        comps.append(("Mitsuba 3 pt", fam_rows(rows, "mitsuba")))
    mi_oidn, trc_oidn = fam_rows(rows, "mitsuba-oidn"), sorted(fam_rows(rows, "trc-oidn", "interpolated"), key=lambda r: r["spp"])
    if mi_oidn:
        comps.append(("Mitsuba 3 + OIDN", mi_oidn))
    if trc_oidn:
        comps.append(("trc + OIDN", trc_oidn))
    L.append("### Headline: radiance + interpolated (default settings) against per-frame caching, trc pt"
             + (", Mitsuba 3 pt" if sc.mitsuba else "") + (", Mitsuba 3 + OIDN" if mi_oidn else "")
             + (", trc + OIDN" if trc_oidn else ""))
    L.append("")
    L.append("Equal error: the competitor's time at the cached run's relMSE on its Pareto front (log–log linear "
             "between the bracketing runs), speed-up = their time / cached time. Equal time: their relMSE at the cached "
             "run's time, error ratio = theirs / cached (> 1: caching is better). Flicker ratio: their flicker front at "
             f"the cached run's time / cached flicker. The headline row (bold) is spp {grid['sweep_spp']}, the sweeps' spp.")
    L.append("")
    L += headline_lines(cached, comps, grid["sweep_spp"])
    L += ["", "The same in FLIP (equal FLIP instead of equal relMSE):", ""]
    L += headline_lines(cached, comps, grid["sweep_spp"], "flip")
    if trc_oidn:
        oidn_comps = [c for c in comps if c[0] in ("Mitsuba 3 + OIDN", "Mitsuba 3 pt", "trc pt")]
        L += ["", "### trc + OIDN (radiance + interpolated, default settings, denoised with OIDN from trc's albedo and normal "
              "layers) against " + ", ".join(c[0] for c in oidn_comps), "",
              "The same ratios, the trc + OIDN runs in place of the cached runs (seconds: trc's + OIDN's):", ""]
        L += headline_lines(trc_oidn, oidn_comps, grid["sweep_spp"])
        L += ["", "The same in FLIP:", ""]
        L += headline_lines(trc_oidn, oidn_comps, grid["sweep_spp"], "flip")
    L += speed_lines(pt, fam_rows(rows, "mitsuba"), len(sc.frame_list))
    auto = sorted(fam_rows(rows, "radiance", "auto"), key=lambda r: r["spp"])
    if auto:
        L.append("")
        L.append(f"trc's default here is `--temporal auto` = {auto[0]['temporal_resolved']}:")
        L.append("")
        L += headline_lines(auto, comps, grid["sweep_spp"])
    L.append("")
    if pt:
        best_pt = min(pt, key=lambda r: r["relmse"])
        fam = fam_rows(rows, "radiance", "interpolated", grid_only=False)
        wins = [r for r in fam if r["relmse"] <= best_pt["relmse"] and r["seconds"] < best_pt["seconds"]]
        if wins:
            w = min(wins, key=lambda r: r["seconds"])
            L.append(f"**Radiance + interpolated beats the best pt run: yes.** pt at {best_pt['spp']} spp: relMSE "
                     f"{fmt_num(best_pt['relmse'])} in {fmt_num(best_pt['seconds'])} s; `{w['run']}`: relMSE "
                     f"{fmt_num(w['relmse'])} in {fmt_num(w['seconds'])} s ({len(wins)} such run(s)).")
        else:
            close = min(fam, key=lambda r: r["relmse"]) if fam else None
            extra = (f"; its best run `{close['run']}` reaches relMSE {fmt_num(close['relmse'])} in "
                     f"{fmt_num(close['seconds'])} s") if close else ""
            L.append(f"**Radiance + interpolated beats the best pt run: no.** pt at {best_pt['spp']} spp: relMSE "
                     f"{fmt_num(best_pt['relmse'])} in {fmt_num(best_pt['seconds'])} s; no radiance+interpolated run has "
                     f"relMSE ≤ that in less time{extra}.")
        L.append("")
    lines, status = setting_table(rows, grid, defaults)
    if lines:
        L.append("### Settings against the radiance + interpolated Pareto front")
        L.append("")
        L.append(f"Every radiance+interpolated run (default settings at each spp, and the sweeps at spp {grid['sweep_spp']}) "
                 f"is one family. A run is *on* a front when no run at equal or lower time has a lower relMSE, *near* when "
                 f"its relMSE is within {round(100 * (NEAR - 1))}% of the best at equal or lower time, else *off*; "
                 "\"vs the family's front\" compares with every run of the family (so lower spp competes too), \"vs the "
                 "setting's other values\" only with the sweep of that setting (its values and the default run).")
        L.append("")
        L += lines
        L.append("")
    L.append(f"Plots: `plots/{sc.name}-error.png`, `-flicker.png`, `-records.png`, `-lifespans.png`, `-sweeps.png`.")
    L.append("")
    return L, status


def defaults_section(scenes, statuses, defaults):
    L = ["## Chosen defaults", "",
         "trc's current defaults (`trc render --help`). Per scene: the values of the setting on or near the "
         "radiance + interpolated Pareto front (every run of that family: default settings at each spp and the sweeps; "
         f"near = within {round(100 * (NEAR - 1))}% of the best relMSE at equal or lower time), then where the default "
         "run (the sweeps' spp) lies: against that front / against the setting's own sweep only.", "",
         "| setting | trc default | " + " | ".join(sc.name for sc in scenes) + " |",
         "|---|---|" + "---|" * len(scenes)]
    for setting in ["accuracy", "temporal_accuracy", "max_lifespan", "temporal_tau", "sh_order", "sh_order_fixed", "hemisphere", "light_samples",
                    "spp"]:
        if setting == "spp":
            label = "`--spp`"
            default = f"{defaults.get('--spp', '?')} (render.spp: " + ", ".join(
                f"{sc.name} {sc.render_block.get('spp', '-')}" for sc in scenes) + ")"
        else:
            opt = SETTINGS[setting][0]
            label = f"`{opt}`" + (f" with `--sh-order-policy {POLICY[setting]}`" if setting in POLICY else "")
            default = defaults.get(opt, "?")
            if setting in POLICY:
                default = (f"{default} (policy {POLICY[setting]})" if default_policy(setting, defaults)
                           else f"not the default (policy {defaults.get('--sh-order-policy', '?')})")
        cells = []
        for sc in scenes:
            st = statuses.get(sc.name, {}).get(setting)
            if not st:
                cells.append("not swept")
                continue
            cell = "on/near the front: " + (", ".join(st["on_family"]) or "none")
            if st["family"]:
                cell += f"; default: {st['family']} / {st['sweep']}"
            cells.append(cell)
        L.append(f"| {label} | {default} | " + " | ".join(cells) + " |")
    L.append(f"| `--temporal` | {defaults.get('--temporal', '?')} | "
             + " | ".join("resolves to " + sc.auto.get("mode", "?") + (" (never expire)" if sc.auto.get("never_expire") else "")
                          for sc in scenes) + " |")
    L.append("")
    L.append("Every default run is the same run (radiance + interpolated at the sweeps' spp), so its position against "
             "the family's front is the same in every row; the second status compares only the values of that setting. "
             "The per-scene tables above give each value's time and relMSE relative to the default.")
    L.append("")
    return L


def plots(args, sc, rows, stats_by_id):
    base = os.path.join(args.out, "plots", sc.name)
    sp.metric_vs_time(rows, "relmse", "relMSE against the reference (per-frame mean)",
                      f"{sc.name}: error against time ({sc.frames_text}, {sc.res_text})", base + "-error.png")
    sp.metric_vs_time(rows, "flicker", "flicker (trc diff's temporal error)",
                      f"{sc.name}: flicker against time ({sc.frames_text}, {sc.res_text})", base + "-flicker.png")
    series = {}
    spp = sc.grid["sweep_spp"]
    for r in rows:
        if r["group"] == "grid" and r["mode"] in ("diffuse", "radiance") and r["spp"] == spp:
            series[(r["mode"], r["temporal"])] = stats_by_id[r["run"]]
    if series:
        sp.records_per_frame(series, f"{sc.name}: records created (solid) and alive (dashed) per frame, spp {spp}",
                             base + "-records.png")
    st = series.get(("radiance", "interpolated"))
    if st:
        sp.lifespan_histogram(st, f"{sc.name}: lifespans of the alive records, radiance interpolated spp {spp},\n"
                                  "summed over the frames (a record counts once per frame it is alive)",
                              base + "-lifespans.png")
    family = [r for r in rows if r["mode"] == "radiance" and r["temporal"] == "interpolated"]
    centre = [r for r in family if r["group"] == "grid" and r["spp"] == spp]
    panels = []
    for setting in sc.grid["sweeps"]:
        if setting == "sh_order_fixed":
            continue
        col = SETTINGS[setting][1]
        pts = [r for r in family if r["group"] == f"sweep:{setting}"]
        if not pts:
            continue
        with_centre = lambda st, runs: runs + (centre if st not in POLICY or default_policy(st, args.defaults) else [])
        series_s = {"lowest" if setting == "sh_order" else "interpolated": [(plot_value(setting, r[col]), r["relmse"], r["seconds"]) for r in with_centre(setting, pts)]}
        if setting == "sh_order":
            fixed = [r for r in family if r["group"] == "sweep:sh_order_fixed"]
            if fixed:
                series_s["fixed"] = [(float(r[col]), r["relmse"], r["seconds"]) for r in with_centre("sh_order_fixed", fixed)]
        default = plot_value(setting, centre[0][col]) if centre else None
        panels.append((SETTINGS[setting][2].replace(" (policy lowest)", ""), default,
                       setting in ("accuracy", "temporal_accuracy"), series_s))
    sp.sweeps(panels, f"{sc.name}: radiance interpolated, spp {spp}, one setting moved at a time", base + "-sweeps.png")


# ---------------------------------------------------------------- main

def build_parser():
    p = Parser(prog=PROG, description="The accuracy–time study of trc's modes and settings: runs, results.csv, "
                                       "summary.md and plots (tools/README.md, section study).")
    p.add_argument("--quick", action="store_true", help="48 px wide, 6 frames, --ref-spp 64, the reduced grid (default: off)")
    p.add_argument("--production", action="store_true", help="256 px wide, 20 frames, a Mitsuba reference at 1024 spp, "
                                                            "pt to 256 spp, one 512-px point (default: off)")
    p.add_argument("--scenes", help="comma-separated scene files (default: " + ",".join(DEFAULT_SCENES)
                   + "; --production the first four)")
    p.add_argument("--out", help="output folder (default: out/study)")
    p.add_argument("--cache-dir", help="reference sequences (default: out/study-cache)")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"), help="trc executable (default: build/release/trc)")
    p.add_argument("--frames", help="A:B for every scene (default: 0:29, glossy-spheres 0:59, ghosting 0:39; "
                                    "--quick 0:5, ghosting 18:23)")
    p.add_argument("--resolution", help="WxH for every scene (default: 96 px wide at the camera's aspect; --quick 48)")
    p.add_argument("--ref-spp", type=int, help="references' spp, trc and Mitsuba (default: 512; --quick 64)")
    p.add_argument("--reference", choices=("trc", "mitsuba"), help="what every relmse is measured against: trc pt (and "
                   "Mitsuba 3 too, column relmse_vs_mitsuba) or Mitsuba 3 pt alone (default: trc; --production mitsuba)")
    p.add_argument("--variant", default=ms.DEFAULT_VARIANT, help="Mitsuba variant (default: %(default)s)")
    p.add_argument("--no-mitsuba", action="store_true", help="no Mitsuba runs or references, so no Mitsuba + OIDN (default: off)")
    p.add_argument("--no-oidn", action="store_true", help="no OIDN runs: neither Mitsuba + OIDN nor trc + OIDN (default: off)")
    p.add_argument("--runs", help="comma-separated fnmatch patterns of run ids (as --dry-run and runs/ name them, e.g. "
                                  "'mitsuba-oidn-*,radiance-interpolated-spp4'): make only the matching runs (default: all)")
    p.add_argument("--keep-frames", action="store_true", help="keep the runs' EXR/PNG frames (default: off)")
    p.add_argument("--resume", action="store_true", help="keep the runs --out's results.csv already has (same run folder), "
                                                        "make only the others (default: off)")
    p.add_argument("--dry-run", action="store_true", help="print the runs and exit, writing nothing (default: off)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr (default: off)")
    return p


def setup(args):
    """Checks every input before anything is written; InputError names the file or option."""
    if args.quick and args.production:
        raise InputError("--quick and --production: choose one")
    if args.production and args.no_mitsuba:
        raise InputError("--production and --no-mitsuba: the production preset's reference is Mitsuba's")
    args.grid = dict(QUICK if args.quick else PRODUCTION if args.production else FULL)
    if args.reference:
        if args.reference == "mitsuba" and args.no_mitsuba:
            raise InputError("--reference mitsuba and --no-mitsuba: choose one")
        args.grid["reference"] = args.reference
    if args.ref_spp is not None:
        if args.ref_spp < 1:
            raise InputError(f"--ref-spp: must be >= 1, got {args.ref_spp}")
        args.grid["ref_spp"] = args.ref_spp
    args.frames = parse_frames(args.frames) if args.frames is not None else None
    args.resolution = parse_resolution(args.resolution) if args.resolution is not None else None
    if not (os.path.isfile(args.trc) and os.access(args.trc, os.X_OK)):
        raise InputError(f"--trc: {args.trc}: no such executable (build it: cmake --preset release && cmake --build --preset release)")
    args.trc = os.path.abspath(args.trc)
    args.out = os.path.abspath(args.out or os.path.join(ROOT, "out", "study"))
    args.cache_dir = os.path.abspath(args.cache_dir or os.path.join(ROOT, "out", "study-cache"))
    for opt, path in (("--out", args.out), ("--cache-dir", args.cache_dir)):
        if os.path.exists(path) and not os.path.isdir(path):
            raise InputError(f"{opt}: {path} exists and is not a folder")
    scene_list = args.scenes or ",".join(args.grid.get("scenes", DEFAULT_SCENES))
    names = [s for s in scene_list.split(",") if s]
    if not names:
        raise InputError("--scenes: no scene given")
    resolved = []
    for s in names:
        if not os.path.isabs(s) and not os.path.exists(s) and s in DEFAULT_SCENES:
            s = os.path.join(ROOT, s)
        resolved.append(s)
    defaults = trc_defaults(args.trc)
    scenes = [Scene(s, args, args.grid, args.trc) for s in resolved]
    large = args.grid.get("large")
    if large and not args.resolution and any(os.path.abspath(s) == os.path.join(ROOT, large["scene"]) for s in resolved):
        scenes.append(Scene(os.path.join(ROOT, large["scene"]), args, args.grid, args.trc, large))
    refused = [sc for sc in scenes if args.grid.get("reference") == "mitsuba" and not sc.mitsuba]
    if refused:
        raise InputError(f"--reference mitsuba: {refused[0].path}: {refused[0].mitsuba_reason}")
    if len({sc.name for sc in scenes}) != len(scenes):
        raise InputError("--scenes: two scenes share a file name; the study names its outputs by it")
    if any(sc.mitsuba for sc in scenes):
        try:
            import mitsuba
            if args.variant not in mitsuba.variants():
                raise InputError(f"--variant: unknown Mitsuba variant {args.variant!r} "
                                 f"(available: {', '.join(mitsuba.variants())})")
        except ImportError as e:
            raise InputError(f"mitsuba: cannot import it ({e}); run ./setup.sh or pass --no-mitsuba")
    if not args.no_oidn:
        try:
            import pyoidn  # noqa: F401
        except ImportError as e:
            raise InputError(f"pyoidn: cannot import it ({e}); run ./setup.sh or pass --no-oidn")
    return scenes, defaults


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        scenes, defaults = setup(args)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    args.defaults = defaults
    planned = plan(scenes, defaults, [p for p in (args.runs or "").split(",") if p])
    total = sum(len(r) for r, _ in planned) + sum(len(references(sc)) for sc in scenes)
    if args.dry_run:
        import signal
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `--dry-run | head` ends quietly
        for sc, (runs, notes) in zip(scenes, planned):
            print(f"{sc.name}: frames {sc.frames_text}, {sc.res_text}, measured on {sc.eval_text}, references "
                  + " and ".join(references(sc)) + f" pt {sc.grid['ref_spp']} spp")
            for r in runs:
                print(f"  {r.group:24s} {r.describe()}" + (f" (denoises {r.source.id})" if r.source else ""))
            for n in notes:
                print(f"  note: {n}")
        print(f"{total} runs (references included)")
        return 0
    try:
        return study(args, scenes, defaults, planned, total)
    except (RunError, ms.InputError) as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 1


def references(sc):
    """The references a scene's runs are measured against, the first being the one every relmse column uses."""
    if sc.grid.get("reference") == "mitsuba":
        return ["mitsuba"]  # --production, --reference mitsuba
    return ["trc"] + (["mitsuba"] if sc.mitsuba else [])


def earlier_runs(args):
    """--resume: {run folder: (row, stats)} of the runs results.csv already holds (their stats.json read back)."""
    path = os.path.join(args.out, "results.csv")
    if not args.resume or not os.path.isfile(path):
        return {}
    text_columns = {"scene", "mode", "temporal", "temporal_tau", "frames", "group", "temporal_resolved", "sh_order_policy", "resolution", "run"}
    out = {}
    with open(path, newline="", encoding="utf-8") as f:
        for r in csv.DictReader(f):
            row = {c: (None if r.get(c, "") == "" else r[c] if c in text_columns else as_number(r[c])) for c in COLUMNS}
            stats_path = os.path.join(args.out, row["run"], "stats.json")
            out[row["run"]] = (row, json.load(open(stats_path)) if os.path.isfile(stats_path) else None)
    return out


def study(args, scenes, defaults, planned, total):
    earlier = earlier_runs(args)
    t0 = time.perf_counter()
    started = datetime.datetime.now()
    load0 = os.getloadavg()
    rows, done, statuses, summaries = [], 0, {}, []
    cost_total = sum(r.cost() for runs, _ in planned for r in runs)

    def ref_cost(sc, renderer):
        k = len(sc.eval_frames) * sc.resolution[0] * sc.resolution[1] / (96 * 96 * 30) * sc.grid["ref_spp"]
        return k * {"trc": 0.2, "mitsuba": 0.33}[renderer] * (renderer in references(sc))

    for sc in scenes:
        cost_total += ref_cost(sc, "trc") + ref_cost(sc, "mitsuba")
    cost_done = 0.0

    def progress(text, cost):
        nonlocal done, cost_done
        done += 1
        cost_done += cost
        elapsed = time.perf_counter() - t0
        eta = elapsed / cost_done * max(0.0, cost_total - cost_done) if cost_done > 0 else 0.0
        log(args, f"[{done}/{total}] {text} (elapsed {fmt_duration(elapsed)}, ETA {fmt_duration(eta)})")

    for sc, (runs, notes) in zip(scenes, planned):
        seed, spp = REF_SEED, sc.grid["ref_spp"]
        ref_dir = ref_cached = mi_ref = None
        mi_cached, ref_vs_mi = False, None
        if "trc" in references(sc):
            log(args, f"{sc.name}: trc reference, pt {spp} spp, frames {sc.eval_text}, {sc.res_text} ...")
            ref_dir, ref_cached = trc_reference(args, sc, spp, seed)
            cost_total -= ref_cost(sc, "trc") * ref_cached
            progress(f"{sc.name}: trc reference {'(cached)' if ref_cached else 'rendered'}: {ref_dir}", ref_cost(sc, "trc") * (not ref_cached))
        if "mitsuba" in references(sc):
            log(args, f"{sc.name}: Mitsuba reference, {spp} spp, frames {sc.eval_text} ...")
            mi_ref, mi_cached = mitsuba_reference(args, sc, spp, seed)
            cost_total -= ref_cost(sc, "mitsuba") * mi_cached
            if ref_dir:
                ref_vs_mi = eval_diff(args, sc, ref_dir, mi_ref)["mean_relmse"]
            progress(f"{sc.name}: Mitsuba reference {'(cached)' if mi_cached else 'rendered'}: {mi_ref}",
                     ref_cost(sc, "mitsuba") * (not mi_cached))
        if not ref_dir:  # --production: Mitsuba's is the reference
            ref_dir, ref_cached, mi_ref = mi_ref, mi_cached, None
        refs = []
        for f in sc.eval_frames:
            image = ms.read_exr(frame_path(ref_dir, f))
            refs.append((image, srgb(image)))
        scene_rows, stats_by_id = [], {}
        for run in runs:
            row, stats = earlier.get(os.path.relpath(run_dir(args, run), args.out), (None, None))
            if (row is None or (stats is None and run.mode not in ("mitsuba", "mitsuba-oidn")) or row["frames"] != sc.frames_text
                    or row["resolution"] != sc.res_text):
                row, stats = execute(args, run, ref_dir, refs, mi_ref)
            rows.append(row)
            scene_rows.append(row)
            stats_by_id[row["run"]] = stats
            write_csv(os.path.join(args.out, "results.csv"), rows)
            progress(f"{sc.name}: {run.describe()}: {row['seconds']:.2f} s, relMSE {row['relmse']:.3g}, "
                     f"flicker {row['flicker']:.3g}", run.cost())
        for run in runs:
            if run.keep_frames and not args.keep_frames and os.path.isdir(run_dir(args, run)):
                delete_frames(run_dir(args, run))  # kept for a trc-oidn run that --resume did not make again
        plots(args, sc, scene_rows, stats_by_id)
        lines, status = scene_summary(sc, scene_rows, notes, sc.grid, defaults,
                                      (ref_dir, ref_cached, mi_ref, mi_cached, ref_vs_mi))
        statuses[sc.name] = status
        summaries.append(lines)
        write_summary(args, scenes, summaries, statuses, defaults, started, t0, load0, final=False)
    write_summary(args, scenes, summaries, statuses, defaults, started, t0, load0, final=True)
    log(args, f"done in {fmt_duration(time.perf_counter() - t0)}: {args.out}/results.csv, summary.md, plots/")
    return 0


def write_summary(args, scenes, summaries, statuses, defaults, started, t0, load0, final):
    elapsed = time.perf_counter() - t0
    cmdline = "tools/study " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    L = ["# trc accuracy–time study", "",
         f"`{cmdline}`, started {started:%Y-%m-%d %H:%M}, "
         + (f"took {fmt_duration(elapsed)}" if final else f"in progress ({len(summaries)} of {len(scenes)} scenes)")
         + f"; {os.cpu_count()} cores, load average {load0[0]:.2f} at the start, {os.getloadavg()[0]:.2f} at the end; "
         f"trc `{args.trc}`.", "",
         "relMSE: `trc diff`'s per-frame mean against the reference each scene names (trc pt; Mitsuba 3 with --production or --reference mitsuba), "
         "over the frames it names; flicker: `trc diff`'s temporal error; "
         "seconds: the whole sequence (trc: stats.json total_seconds + seconds_shading_plan; Mitsuba: conversion + "
         "load + render of every frame after one untimed warm-up render); FLIP: LDR-FLIP (flip_evaluator 1.7, 67 pixels "
         "per degree) on the frames clamped to [0, 1] and sRGB-encoded (trc's PNG previews), per-frame mean; relMSE LDR: trc diff's relMSE of the frames clamped to [0, 1] (less "
         "dominated by emitter-edge pixels). One row per run in `results.csv`.", ""]
    for lines in summaries:
        L += lines
    if final:
        L += defaults_section(scenes, statuses, defaults)
    write_atomic(os.path.join(args.out, "summary.md"), "\n".join(L) + "\n")


if __name__ == "__main__":
    sys.exit(main())

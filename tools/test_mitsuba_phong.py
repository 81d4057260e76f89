#!/usr/bin/env python3
"""Checks the trcphong Mitsuba 3 plugin (tools/mitsuba_phong.py) against trc's modified Phong.

    tools/test_mitsuba_phong.py [--variant V] [--out DIR]

The reference is the formula of docs/algorithms.md §7.2 and §7.4, written here again in NumPy
(float64) without the plugin's code:

    f = diffuse/pi + specular (e+2)/(2 pi) max(0, wi . r)^e,  r = 2 (wo . n) n - wo,
    zero unless wi . n > 0 and wo . n > 0;
    pdf = (1 - p_s) cos theta_i/pi + p_s (e+1)/(2 pi) max(0, wi . r)^e,
    p_s = lum(specular) / (lum(diffuse) + lum(specular)).

Checks:
  (a) eval and pdf at random direction pairs (uniform on the sphere, and pairs near the mirror
      direction) for exponents 1 ... 1e5 equal the formula (float32 tolerance); the lobe masks
      (component 0 = diffuse, 1 = glossy); twosided(trcphong) at (-wi, -wo) equals trcphong at (wi, wo).
  (b) the directional albedo of the plugin's eval, integrated over the hemisphere (1024 Gauss-
      Legendre nodes in theta x 1024 in phi), equals the albedo of the formula by the same brute-force
      quadrature in NumPy, for e in {1, 20, 100, 1000} and theta_o in {0, 45, 80} degrees; the
      quadrature is checked against the closed form d + s at normal incidence (§7.2) and against
      itself at half the nodes (to 1e-8 and 1e-7).
  (c) the sampler: the mean sample weight of 2^20 samples equals that albedo (within 4 standard
      errors); the share of valid samples equals the integral of pdf over the hemisphere, which is 1
      at normal incidence; the weight equals eval/pdf at each sample; a chi-square test of a
      16 x 32 (theta, phi) histogram (plus a bin for invalid samples) against the pdf's integral
      over each bin (p >= 1e-4).
  (d) a small scene with Phong materials (tests/scenes/phong-box.json, through
      tools/mitsuba_scene.py), and a grazing view of e = 1e5, render finite and non-negative;
      the scene written as XML (--xml, DIR/phong-box.xml) renders the same image (to 1e-4 of its
      brightest pixel: the XML's decimals round the camera and the values).

Exit status: 0 all checks pass, 1 some check fails, 2 bad usage.
"""

import functools
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mitsuba_scene as ms  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FAILURES = []
LUM = np.array([0.212671, 0.715160, 0.072169])
DIFFUSE, SPECULAR = np.array([0.3, 0.2, 0.1]), np.array([0.4, 0.5, 0.6])
EXPONENTS_EVAL = [1.0, 7.5, 20.0, 100.0, 1000.0, 1e5]
EXPONENTS_ALBEDO = [1.0, 20.0, 100.0, 1000.0]
THETAS_DEG = [0.0, 45.0, 80.0]


def check(ok, what):
    """Record one check; print it."""
    print(f"{'ok  ' if ok else 'FAIL'} {what}", flush=True)
    if not ok:
        FAILURES.append(what)


# ---------------------------------------------------------------- the formula in NumPy

def p_specular(d, s):
    ld, ls = float(LUM @ d), float(LUM @ s)
    return ls / (ld + ls) if ld + ls > 0 else 0.0


def lobe_np(wi, wo, e):
    """max(0, wi . r)^e with r the mirror direction of wo about n = z, and the both-above mask."""
    n = np.array([0.0, 0.0, 1.0])
    r = 2.0 * (wo @ n)[..., None] * n - wo
    c = np.maximum(np.sum(wi * r, axis=-1), 0.0)
    above = (wi[..., 2] > 0) & (wo[..., 2] > 0)
    return np.where(above, c ** e, 0.0), above


def f_np(wi, wo, d, s, e):
    """trc's f (n, 3) for directions wi (light) and wo (viewer), (n, 3) each."""
    lobe, above = lobe_np(wi, wo, e)
    return np.where(above[:, None], d / math.pi + s * ((e + 2) / (2 * math.pi)) * lobe[:, None], 0.0)


def pdf_np(wi, wo, d, s, e):
    lobe, above = lobe_np(wi, wo, e)
    ps = p_specular(d, s)
    return np.where(above, (1 - ps) * wi[:, 2] / math.pi + ps * (e + 1) / (2 * math.pi) * lobe, 0.0)


@functools.lru_cache(maxsize=4)
def grid(n_theta, n_phi):
    """Quadrature nodes of the upper hemisphere: Gauss-Legendre in theta (nodes crowd towards the
    pole, where the lobe sits at normal incidence) times the periodic midpoint rule in phi
    (spectrally accurate for a smooth periodic integrand). Returns (directions, solid-angle weights)."""
    x, wx = np.polynomial.legendre.leggauss(n_theta)
    theta, w_theta = 0.25 * math.pi * (x + 1), 0.25 * math.pi * wx
    phi = (np.arange(n_phi) + 0.5) * (2 * math.pi / n_phi)
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    w = (np.sin(theta) * w_theta)[:, None] * np.full(n_phi, 2 * math.pi / n_phi)[None, :]
    dirs = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], axis=-1)
    return dirs.reshape(-1, 3), w.reshape(-1)


def midpoint_grid(n_theta, n_phi):
    """Midpoints of a uniform (theta, phi) grid of the upper hemisphere (cells nest in histogram bins)."""
    theta = (np.arange(n_theta) + 0.5) * (0.5 * math.pi / n_theta)
    phi = (np.arange(n_phi) + 0.5) * (2 * math.pi / n_phi)
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    w = np.sin(th) * (0.5 * math.pi / n_theta) * (2 * math.pi / n_phi)
    dirs = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], axis=-1)
    return dirs.reshape(-1, 3), w.reshape(-1)


def albedo_np(wo, e, n_theta=1024, n_phi=1024):
    """(diffuse part, specular part) of the albedo, integral of f cos theta_i, by quadrature on grid()
    (the formula is linear in the colours: albedo = d * D + s * S)."""
    dirs, w = grid(n_theta, n_phi)
    lobe, above = lobe_np(dirs, np.broadcast_to(wo, dirs.shape), e)
    cos = dirs[:, 2]
    return float(np.sum(w * cos * above) / math.pi), float(np.sum(w * cos * lobe) * (e + 2) / (2 * math.pi))


def direction(theta_deg, phi_deg=30.0):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    return np.array([math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)])


# ---------------------------------------------------------------- the plugin

class Plugin:
    """The plugin in one variant; numpy in and out."""

    def __init__(self, variant):
        self.mi = ms._mitsuba(variant)  # sets the variant and registers trcphong
        import drjit as dr
        self.dr = dr

    def bsdf(self, d, s, e, twosided=False):
        inner = {"type": "trcphong", "diffuse": list(map(float, d)), "specular": list(map(float, s)), "exponent": float(e)}
        return self.mi.load_dict({"type": "twosided", "bsdf": inner} if twosided else inner)

    def _si(self, wo):
        si = self.dr.zeros(self.mi.SurfaceInteraction3f)
        si.wi = self.mi.Vector3f(*[np.ascontiguousarray(wo[:, k], np.float32) for k in range(3)])
        return si

    def _vec(self, v):
        return self.mi.Vector3f(*[np.ascontiguousarray(v[:, k], np.float32) for k in range(3)])

    def ctx(self, component=None):
        c = self.mi.BSDFContext()
        if component is not None:
            c.component = component
        return c

    def eval_pdf(self, b, wi, wo, component=None):
        """(eval = f cos theta_i (n, 3), pdf (n,)) for light direction wi and viewer direction wo."""
        v, p = b.eval_pdf(self.ctx(component), self._si(wo), self._vec(wi))
        return np.array(v, np.float64).T, np.array(p, np.float64)

    def sample(self, b, wo, n, seed):
        """(directions (n, 3), weights (n, 3), pdfs (n,), valid (n,)) for viewer direction wo."""
        mi = self.mi
        rng = mi.PCG32(size=n, initstate=seed)
        s1 = rng.next_float32()
        s2 = mi.Point2f(rng.next_float32(), rng.next_float32())
        wos = np.broadcast_to(np.asarray(wo, np.float64), (n, 3))
        bs, w = b.sample(self.ctx(), self._si(wos), s1, s2)
        return (np.array(bs.wo, np.float64).T, np.array(w, np.float64).T, np.array(bs.pdf, np.float64),
                np.array(bs.pdf, np.float64) > 0)


# ---------------------------------------------------------------- (a) eval and pdf

def random_pairs(rng, n, e):
    """Direction pairs: uniform on the sphere, and wi within a few lobe widths of wo's mirror."""
    def unit(v):
        return v / np.linalg.norm(v, axis=1, keepdims=True)
    wo = unit(rng.normal(size=(n, 3)))
    wi = unit(rng.normal(size=(n, 3)))
    mirror = wo * np.array([-1.0, -1.0, 1.0])
    near = unit(mirror + rng.normal(size=(n, 3)) * (2.0 / math.sqrt(e + 2)))
    wo, wi = np.vstack([wo, wo]), np.vstack([wi, near])
    # the plugin sees float32 directions: the reference takes the same rounded values
    return wi.astype(np.float32).astype(np.float64), wo.astype(np.float32).astype(np.float64)


def close(a, b, rel, abs_):
    return np.abs(a - b) <= rel * np.abs(b) + abs_


def check_eval(pl):
    rng = np.random.default_rng(7)
    for e in EXPONENTS_EVAL:
        b, b2 = pl.bsdf(DIFFUSE, SPECULAR, e), pl.bsdf(DIFFUSE, SPECULAR, e, twosided=True)
        wi, wo = random_pairs(rng, 5000, e)
        ref = f_np(wi, wo, DIFFUSE, SPECULAR, e) * np.maximum(wi[:, 2], 0)[:, None]
        ref_pdf = pdf_np(wi, wo, DIFFUSE, SPECULAR, e)
        v, p = pl.eval_pdf(b, wi, wo)
        # float32: the cosine has an error of a few 1e-7, so cos^e is good to about e * 2e-7 relative
        rel = 2e-5 + 2.5e-7 * e
        ok_v, ok_p = close(v, ref, rel, 1e-7).all(), close(p, ref_pdf, rel, 1e-7).all()
        worst = float(np.max(np.abs(v - ref) / (np.abs(ref) + 1e-7)))
        check(ok_v, f"eval e={e:g}: f cos equals the formula at {len(wi)} pairs (worst rel {worst:.2e}, tol {rel:.1e})")
        check(ok_p, f"pdf e={e:g}: equals the mixture density at {len(wi)} pairs")
        check(int((ref[:, 0] > 0).sum()) > len(wi) // 10, f"eval e={e:g}: the pairs include nonzero values")
        vd, pd = pl.eval_pdf(b, wi, wo, component=0)
        vs, ps = pl.eval_pdf(b, wi, wo, component=1)
        lobe, above = lobe_np(wi, wo, e)
        cos = np.where(above, wi[:, 2], 0.0)
        check(close(vd, DIFFUSE / math.pi * cos[:, None], 2e-5, 1e-7).all()
              and close(pd, cos / math.pi, 2e-5, 1e-7).all(), f"lobe mask e={e:g}: component 0 is the Lambertian alone, pdf cos/pi")
        check(close(vs, SPECULAR * ((e + 2) / (2 * math.pi)) * (lobe * cos)[:, None], rel, 1e-7).all()
              and close(ps, (e + 1) / (2 * math.pi) * lobe, rel, 1e-7).all(),
              f"lobe mask e={e:g}: component 1 is the specular lobe alone, pdf (e+1)/(2 pi) cos^e")
        # trc flips the frame to the side of wo (§7): twosided at (wi, wo) is the one-sided BRDF at sign(wo.z) (wi, wo)
        side = np.where(wo[:, 2] < 0, -1.0, 1.0)[:, None]
        v1, p1 = pl.eval_pdf(b, side * wi, side * wo)
        v2, p2 = pl.eval_pdf(b2, wi, wo)
        ref2 = f_np(side * wi, side * wo, DIFFUSE, SPECULAR, e) * np.maximum(side[:, 0] * wi[:, 2], 0)[:, None]
        check(np.array_equal(v2, v1) and np.array_equal(p2, p1) and close(v2, ref2, rel, 1e-7).all()
              and int((ref2[wo[:, 2] < 0, 0] > 0).sum()) > 0,
              f"twosided e={e:g}: the BRDF on the side of wo, as trc's flipped frame")


# ---------------------------------------------------------------- (b) albedo, (c) sampler

def plugin_albedo(pl, b, wo, n_theta=1024, n_phi=1024):
    """Integral of the plugin's eval (f cos) and pdf over the hemisphere on grid()."""
    dirs, w = grid(n_theta, n_phi)
    v, p = pl.eval_pdf(b, dirs, np.broadcast_to(wo, dirs.shape))
    return (w[:, None] * v).sum(axis=0), float((w * p).sum())


def chi_square_p(stat, dof):
    """Upper tail of the chi-square distribution (Wilson-Hilferty; accurate for dof >= 10)."""
    z = ((stat / dof) ** (1 / 3) - (1 - 2 / (9 * dof))) / math.sqrt(2 / (9 * dof))
    return 0.5 * math.erfc(z / math.sqrt(2))


def histogram_check(pl, b, wo, dirs, valid, label, n_t=16, n_p=32, sub=16):
    """Chi-square of sampled directions in (theta, phi) bins against the plugin's pdf integrated per bin."""
    n = len(valid)
    d = dirs[valid]
    th = np.arccos(np.clip(d[:, 2], -1, 1))
    ph = np.mod(np.arctan2(d[:, 1], d[:, 0]), 2 * math.pi)
    it = np.minimum((th / (0.5 * math.pi) * n_t).astype(int), n_t - 1)
    ip = np.minimum((ph / (2 * math.pi) * n_p).astype(int), n_p - 1)
    observed = np.bincount(it * n_p + ip, minlength=n_t * n_p).astype(np.float64)
    g, w = midpoint_grid(n_t * sub, n_p * sub)
    _, p = pl.eval_pdf(b, g, np.broadcast_to(wo, g.shape))
    mass = (w * p).reshape(n_t, sub, n_p, sub).sum(axis=(1, 3)).reshape(-1)
    expected = n * mass
    observed = np.append(observed, n - valid.sum())
    expected = np.append(expected, n * max(0.0, 1.0 - mass.sum()))
    # pool the bins expected to hold fewer than 5 samples into one
    small = expected < 5
    obs = np.append(observed[~small], observed[small].sum())
    exp = np.append(expected[~small], expected[small].sum())
    keep = exp > 0
    obs, exp = obs[keep], exp[keep]
    stat = float(np.sum((obs - exp) ** 2 / exp))
    dof = len(obs) - 1
    pval = chi_square_p(stat, dof)
    check(pval >= 1e-4 and observed[exp.size:].sum() >= 0,
          f"chi-square {label}: {dof} dof, statistic {stat:.1f}, p = {pval:.3g} (>= 1e-4)")


def check_albedo_and_sampler(pl):
    d, s = DIFFUSE, SPECULAR
    for e in EXPONENTS_ALBEDO:
        b = pl.bsdf(d, s, e)
        for theta in THETAS_DEG:
            wo = direction(theta)
            label = f"e={e:g} theta_o={theta:g}"
            D, S = albedo_np(wo, e)
            D2, S2 = albedo_np(wo, e, 512, 512)
            check(abs(D2 - D) <= 1e-7 * D and abs(S2 - S) <= 1e-7 * S,
                  f"quadrature {label}: converged (half grid: diffuse {D2 - D:+.1e}, specular {S2 - S:+.1e})")
            if theta == 0.0:
                check(abs(D - 1) <= 1e-8 and abs(S - 1) <= 1e-8,
                      f"quadrature {label}: closed form at normal incidence, diffuse {D:.10f} and specular {S:.10f} = 1")
            albedo = d * D + s * S
            got, pdf_mass = plugin_albedo(pl, b, wo)
            err = np.max(np.abs(got - albedo) / albedo)
            check(err <= 2e-4, f"albedo {label}: plugin {np.round(got, 5)} vs quadrature of the formula "
                               f"{np.round(albedo, 5)} (rel {err:.1e}, tol 2e-4)")
            # (c) the sampler
            n = 1 << 20
            dirs, weight, pdf, valid = pl.sample(b, wo, n, seed=int(1000 * e + theta))
            mean, se = weight.mean(axis=0), weight.std(axis=0) / math.sqrt(n)
            z = np.max(np.abs(mean - albedo) / np.maximum(se, 1e-12))
            check(z <= 4, f"sampler {label}: mean weight {np.round(mean, 4)} = albedo {np.round(albedo, 4)} "
                          f"within 4 SE (|z| <= {z:.2f})")
            share = valid.mean()
            se_share = math.sqrt(max(share * (1 - share), 1.0 / n) / n)
            check(abs(share - pdf_mass) <= 4 * se_share + 1e-4,
                  f"sampler {label}: valid share {share:.5f} = integral of pdf {pdf_mass:.5f} (4 SE + 1e-4)")
            if theta == 0.0:
                check(abs(pdf_mass - 1) <= 1e-4, f"pdf {label}: integrates to 1 ({pdf_mass:.6f})")
            v, p = pl.eval_pdf(b, dirs[valid], np.broadcast_to(wo, dirs[valid].shape))
            check(np.allclose(weight[valid], v / p[:, None], rtol=1e-5, atol=0) and np.allclose(pdf[valid], p, rtol=1e-6)
                  and not weight[~valid].any(), f"sampler {label}: weight = eval/pdf, invalid samples weigh 0")
            if e <= 100:
                histogram_check(pl, b, wo, dirs, valid, label)


# ---------------------------------------------------------------- (d) scenes

def check_scenes(pl, out):
    scene = os.path.join(ROOT, "tests", "scenes", "phong-box.json")
    xml = os.path.join(out, "phong-box.xml")
    mi, loaded, spp = ms.load_frame(scene, 0, spp=8, bounces=3, resolution=(32, 32), seed=0, xml=xml)
    img, _ = ms.render_loaded(mi, loaded, spp, 0)
    check(np.isfinite(img).all() and (img >= 0).all() and img.mean() > 0.01,
          f"scene phong-box: 32x32 render finite, non-negative, lit (mean {img.mean():.4f})")
    again, _ = ms.render_loaded(mi, mi.load_file(xml), spp, 0)
    # the XML's decimal numbers round the camera and the values by ~1e-7: the same image to float rounding
    diff = float(np.max(np.abs(img - again)))
    check(diff <= 1e-4 * float(img.max()), f"scene phong-box: the --xml file (bsdf type trcphong) renders the same image "
                                           f"(largest difference {diff:.1e})")
    d = {"type": "scene", "integrator": {"type": "path", "max_depth": 5},
         "sensor": {"type": "perspective", "fov": 40, "to_world": mi.ScalarTransform4f().look_at(
             origin=[0, 0.05, 3], target=[0, 0, 0], up=[0, 1, 0]),
             "sampler": {"type": "independent", "sample_count": 16},
             "film": {"type": "hdrfilm", "width": 32, "height": 32, "rfilter": {"type": "box"}}},
         "floor": {"type": "rectangle", "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], -90).scale(4),
                   "bsdf": pl.mi.load_dict({"type": "twosided", "bsdf": {
                       "type": "trcphong", "diffuse": [0.0, 0.0, 0.0], "specular": [1.0, 1.0, 1.0], "exponent": 1e5}})},
         "ball": {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5,
                  "bsdf": {"type": "trcphong", "diffuse": [0.5, 0.4, 0.3], "specular": [0.0, 0.0, 0.0]}},
         "light": {"type": "point", "position": [0, 2, 1], "intensity": {"type": "rgb", "value": [5, 5, 5]}},
         "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [0.2, 0.2, 0.2]}}}
    img = np.array(mi.render(mi.load_dict(d)), np.float64)
    check(np.isfinite(img).all() and (img >= 0).all() and img.mean() > 0,
          f"scene grazing e=1e5 mirror and a specular-free ball: finite, non-negative (mean {img.mean():.4f})")


def main():
    ap = ms._Parser(prog="test_mitsuba_phong.py")
    ap.add_argument("--variant", default=ms.DEFAULT_VARIANT, help=f"Mitsuba variant (default: {ms.DEFAULT_VARIANT})")
    ap.add_argument("--out", default=os.path.join("out", "test-mitsuba-phong"),
                    help="scratch folder (default: out/test-mitsuba-phong)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    try:
        pl = Plugin(args.variant)
    except ms.InputError as e:
        print(f"test_mitsuba_phong.py: error: {e}", file=sys.stderr)
        return 2
    check_eval(pl)
    check_albedo_and_sampler(pl)
    check_scenes(pl, args.out)
    print(f"{len(FAILURES)} check(s) failed" if FAILURES else "all checks passed")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())

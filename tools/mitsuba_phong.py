"""trc's modified Phong BRDF as a Mitsuba 3 BSDF plugin ("trcphong"), vectorized for the JIT variants.

    import mitsuba as mi; mi.set_variant("llvm_ad_rgb")
    import mitsuba_phong; mitsuba_phong.register()
    mi.load_dict({"type": "twosided", "bsdf": {"type": "trcphong", "diffuse": [0.3, 0.3, 0.3],
                  "specular": [0.4, 0.4, 0.4], "exponent": 20}})

The BRDF is trc's `phong` material exactly (docs/algorithms.md §7.2 and §7.4, brdf/phong.cpp):

    f = diffuse/pi + specular (e+2)/(2 pi) max(0, cos alpha)^e,

alpha the angle between the sampled direction and the mirror direction (-x, -y, z) of the
viewing direction in the local shading frame; zero unless both directions are strictly above
the surface. The plugin itself is one-sided (Mitsuba's FrontSide); tools/mitsuba_scene.py wraps
it in `twosided`, which flips both directions to the side of the viewer as trc's integrator flips
its frame (§7). Colours are plain RGB triples (any value >= 0, no clamping). Any parameter may
instead be a Mitsuba texture (tools/mitsuba_scene.py passes trc's texture entries as raw bitmaps;
the exponent a one-channel one): it is evaluated at each point, and p_s below is then the point's,
as trc builds each point's Phong from its textures (§7.8).

Sampling (§7.4): the specular lobe with probability p_s = lum(specular)/(lum(diffuse) +
lum(specular)), trc's luminance weights, else the diffuse lobe by cosine; the specular lobe by
cos alpha = u^(1/(e+1)) about the mirror direction (density (e+1)/(2 pi) cos^e alpha over the
sphere); a direction below the surface is an invalid sample (zero weight). pdf is the mixture
(1 - p_s) cos theta/pi + p_s (e+1)/(2 pi) cos^e alpha. With a BSDFContext that selects one
component (0 = diffuse, 1 = glossy) that lobe alone is evaluated, sampled and its pdf given, as
trc's BsdfLobe masks do.

Mitsuba's naming: si.wi is trc's wo (towards the viewer), the `wo` argument is trc's wi;
eval returns f cos theta_o and sample returns (BSDFSample3f, f cos theta / pdf).
"""

import math

NAME = "trcphong"
LUM = (0.212671, 0.715160, 0.072169)  # trc's luminance weights (core/util/math.h)


def luminance(c):
    return LUM[0] * float(c[0]) + LUM[1] * float(c[1]) + LUM[2] * float(c[2])


def parameter_problem(diffuse, specular, exponent):
    """None for valid parameters, else what is wrong (one line): colours of three finite values >= 0,
    a finite exponent > 0 (trc's scene loader asks the same)."""
    try:
        d, s, e = [float(x) for x in diffuse], [float(x) for x in specular], float(exponent)
    except (TypeError, ValueError):
        return "diffuse and specular must be [r, g, b] and exponent a number"
    if len(d) != 3 or len(s) != 3 or min(d + s) < 0 or not all(map(math.isfinite, d + s)):
        return f"diffuse and specular must be three finite values >= 0 (got {diffuse}, {specular})"
    if not (e > 0 and math.isfinite(e)):
        return f"exponent must be finite and > 0 (got {exponent})"
    return None


def bsdf_class():
    """The plugin class for the current Mitsuba variant (mi.BSDF exists only once a variant is set)."""
    import drjit as dr
    import mitsuba as mi

    class TrcPhong(mi.BSDF):
        """trc's modified Phong; parameters diffuse, specular ([r, g, b]) and exponent (> 0)."""

        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            d, s, e = props.get("diffuse", [0.5] * 3), props.get("specular", [0.2] * 3), props.get("exponent", 30.0)
            # A parameter may be a texture (tools/mitsuba_scene.py passes trc's texture entries as bitmaps): it is
            # evaluated at each point, as trc builds each point's Phong from its textures (docs/algorithms.md §7.8).
            self.tex_d, self.tex_s, self.tex_e = (v if isinstance(v, mi.Texture) else None for v in (d, s, e))
            problem = parameter_problem(*(v if not isinstance(v, mi.Texture) else 1.0 if k == 2 else [0.0] * 3
                                          for k, v in enumerate((d, s, e))))  # a texture's values are the caller's to check
            if problem:
                raise ValueError(f"{NAME}: {problem}")
            self.diffuse, self.specular, self.exponent = (v if isinstance(v, mi.Texture) else
                                                          [float(x) for x in v] if k < 2 else float(v) for k, v in enumerate((d, s, e)))
            if self.tex_d is None and self.tex_s is None:
                ld, ls = luminance(self.diffuse), luminance(self.specular)
                self.p_specular = ls / (ld + ls) if ld + ls > 0 else 0.0
            else:
                self.p_specular = None  # per point, from the point's colours
            self.m_d = None if self.tex_d is not None else mi.Color3f(*self.diffuse)
            self.m_s = None if self.tex_s is not None else mi.Color3f(*self.specular)
            diffuse_flags = mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.FrontSide
            glossy_flags = mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.FrontSide
            self.m_components = [diffuse_flags, glossy_flags]
            self.m_flags = diffuse_flags | glossy_flags

        # ------------------------------------------------------------ lobes

        def _params(self, si, active):
            """(diffuse, specular, exponent, p_specular) at si: the constants, or the textures' values there."""
            d = self.tex_d.eval(si, active) if self.tex_d is not None else self.m_d
            s = self.tex_s.eval(si, active) if self.tex_s is not None else self.m_s
            e = self.tex_e.eval_1(si, active) if self.tex_e is not None else self.exponent
            p_s = self.p_specular
            if p_s is None:  # trc's p_s = lum(specular) / (lum(diffuse) + lum(specular)) of the point (§7.4)
                ld = LUM[0] * d[0] + LUM[1] * d[1] + LUM[2] * d[2]
                ls = LUM[0] * s[0] + LUM[1] * s[1] + LUM[2] * s[2]
                p_s = dr.select(ld + ls > 0, ls / dr.maximum(ld + ls, 1e-30), 0.0)
            return d, s, e, p_s

        def _choice(self, ctx, p_specular):
            """(has diffuse, has glossy, p_diffuse, p_specular) for the lobes ctx selects."""
            has_d = ctx.is_enabled(mi.BSDFFlags.DiffuseReflection, 0)
            has_s = ctx.is_enabled(mi.BSDFFlags.GlossyReflection, 1)
            if has_d and has_s:
                return True, True, 1.0 - p_specular, p_specular
            return has_d, has_s, 1.0 if has_d else 0.0, 1.0 if has_s else 0.0

        def _cos_power(self, wi, wo, e):
            """max(0, cos alpha)^e / (2 pi), in log space as trc (exponents up to 1e5 stay exact)."""
            c = dr.dot(wo, mi.Vector3f(-wi.x, -wi.y, wi.z))
            safe = dr.maximum(c, 1e-30)
            return dr.select(c > 0, dr.exp(e * dr.log(safe)), 0.0) * (0.5 / math.pi)

        def _eval_pdf(self, ctx, si, wo, active):
            """(f cos theta_o, pdf) of the selected lobes; both zero unless both directions are above."""
            d, s, e, p = self._params(si, active)
            has_d, has_s, p_d, p_s = self._choice(ctx, p)
            cos_i, cos_o = mi.Frame3f.cos_theta(si.wi), mi.Frame3f.cos_theta(wo)
            above = active & (cos_i > 0) & (cos_o > 0)
            cp = self._cos_power(si.wi, wo, e)
            f = mi.Color3f(0.0)
            if has_d:
                f += d * (1.0 / math.pi)
            if has_s:
                f += s * ((e + 2.0) * cp)
            pdf = p_d * cos_o * (1.0 / math.pi) + p_s * (e + 1.0) * cp
            return dr.select(above, f * cos_o, 0.0), dr.select(above, pdf, 0.0)

        # ------------------------------------------------------------ the BSDF interface

        def eval(self, ctx, si, wo, active=True):
            return self._eval_pdf(ctx, si, wo, active)[0]

        def pdf(self, ctx, si, wo, active=True):
            return self._eval_pdf(ctx, si, wo, active)[1]

        def eval_pdf(self, ctx, si, wo, active=True):
            return self._eval_pdf(ctx, si, wo, active)

        def sample(self, ctx, si, sample1, sample2, active=True):
            _, _, e, p = self._params(si, active)
            has_d, has_s, _, p_s = self._choice(ctx, p)
            active = mi.Bool(active) & (mi.Frame3f.cos_theta(si.wi) > 0) & (has_d or has_s)
            # trc: the specular lobe when uLobe < p_s (brdf/diffuse_specular.h).
            specular = mi.Bool(sample1 < p_s)
            wo_d = mi.warp.square_to_cosine_hemisphere(sample2)
            cos_a = dr.exp(dr.log(dr.maximum(sample2.x, 1e-30)) / (e + 1.0))
            sin_a = dr.safe_sqrt(1.0 - cos_a * cos_a)
            phi = 2.0 * math.pi * sample2.y
            lobe = mi.Frame3f(mi.Vector3f(-si.wi.x, -si.wi.y, si.wi.z))
            wo_s = dr.normalize(lobe.to_world(mi.Vector3f(sin_a * dr.cos(phi), sin_a * dr.sin(phi), cos_a)))
            wo = dr.select(specular, wo_s, wo_d)
            value, pdf = self._eval_pdf(ctx, si, wo, active)
            valid = active & (mi.Frame3f.cos_theta(wo) > 0) & (pdf > 0)

            bs = dr.zeros(mi.BSDFSample3f)
            bs.wo = wo
            bs.pdf = dr.select(valid, pdf, 0.0)
            bs.eta = 1.0
            bs.sampled_type = dr.select(specular, mi.UInt32(+mi.BSDFFlags.GlossyReflection),
                                        mi.UInt32(+mi.BSDFFlags.DiffuseReflection))
            bs.sampled_component = dr.select(specular, mi.UInt32(1), mi.UInt32(0))
            return bs, dr.select(valid, value / dr.maximum(pdf, 1e-30), 0.0)

        def traverse(self, callback):
            pass

        def parameters_changed(self, keys):
            pass

        def to_string(self):
            return f"TrcPhong[diffuse={self.diffuse}, specular={self.specular}, exponent={self.exponent}]"
    return TrcPhong


def register():
    """Register "trcphong" for the current Mitsuba variant (call after mi.set_variant)."""
    import mitsuba as mi
    cls = bsdf_class()
    mi.register_bsdf(NAME, lambda props: cls(props))

// Temporal radiance caching (Gautron, Bouatouch, Pattanaik 2007; docs/algorithms.md §1):
// the temporal weighting function that turns a record's predicted change of
// light into its lifespan, and the temporal modes.
#pragma once

#include "core/util/enum_names.h"
#include "core/util/math.h"

#include <limits>
#include <string>
#include <vector>

namespace trc {

/// The lifespan of a record that never expires, and the --max-lifespan of no cap (inf).
inline constexpr int kNever = std::numeric_limits<int>::max();
/// --max-lifespan auto: kInterpolatedLifespan where records are interpolated, else no cap (maxLifespanFor).
inline constexpr int kAutoLifespan = 0;
/// delta_t_max of --max-lifespan auto in interpolated mode: pass 2 shades a frame once every life in it has ended, so
/// the cap bounds how many frames of records a sequence holds (docs/algorithms.md §1.10); 16 by measurement (there).
inline constexpr int kInterpolatedLifespan = 16;

/// The temporal modes: what each reuses, and the value a record takes over its life (docs/algorithms.md §1.1, 1.4).
enum class TemporalMode {
    Off,          ///< a new cache every frame (the seed's baseline)
    Lifespan,     ///< records reused within their lifespan, no temporal gradient (pops at replacement)
    Extrapolated, ///< E(t) = E(t0) + (t - t0)(E_est(t0+1) - E(t0)) within the lifespan, one pass
    Interpolated, ///< two passes: E(t) = E_R0 + (t - t0)(E_R1 - E_R0)/n between a record and its replacement
    Auto,         ///< no lighting change: records never expire; else interpolated
};

/// How the lifespan of a radiance record measures its predicted change (docs/algorithms.md §1.7).
enum class TauKind {
    Irradiance, ///< tau = E(t0+1)/E(t0) of the irradiance the coefficients imply
    L2,         ///< |tau - 1| = ||Lambda(t0+1) - Lambda(t0)|| / ||Lambda(t0)|| (the L2 change of L_i, Parseval)
    Band,       ///< |tau - 1| = max_l ||Lambda_l(t0+1) - Lambda_l(t0)|| / ||Lambda_l(t0)||: each band's own change
};

struct TemporalSettings {
    TemporalMode mode = TemporalMode::Auto; ///< --temporal, default auto
    /// --temporal-accuracy a^t: the largest relative change of light a record may see in its life. Default 0.1.
    float accuracy = 0.1f;
    /// --max-lifespan delta_t_max in frames, kNever (inf): no cap, or kAutoLifespan (auto, the default; maxLifespanFor).
    /// Change detection (docs/algorithms.md §1.8) ends lives where the one-frame prediction cannot see a change coming.
    int maxLifespan = kAutoLifespan;
    /// --change-detection: end a record's life where anything that moves can have changed its light. Default on.
    bool detectChanges = true;
    /// --temporal-tau for radiance records, default band: the measure that sees light change direction (a reflection
    /// sweeping across a glossy record), chosen by measurement (docs/algorithms.md §1.7). Irradiance records always
    /// measure their irradiance.
    TauKind tau = TauKind::Band;
};

/// off, lifespan, extrapolated, interpolated, auto.
const EnumNames<TemporalMode> &temporalModeNames();
/// irradiance, l2, band.
const EnumNames<TauKind> &tauKindNames();

/// delta_t_max of settings s in a sequence of (resolved) mode m: --max-lifespan, or for auto kInterpolatedLifespan in
/// interpolated mode and no cap (kNever) in the others.
int maxLifespanFor(const TemporalSettings &s, TemporalMode m);

/// What a job's records do over its frames, and why (trc info and stats.json say it).
struct TemporalPlan {
    TemporalMode mode = TemporalMode::Off; ///< never Auto
    bool neverExpire = false;              ///< nothing changes the light: records live for the whole sequence
    std::string why;
};

/// Simulate only what the scene calls for: auto gives records that never expire (no reprojection, no
/// lifespans) to a single frame or a scene whose lighting never changes (only the camera moves), and
/// interpolated to the others. An explicit mode is kept (docs/algorithms.md §1.1).
TemporalPlan planTemporal(TemporalMode requested, bool lightingChanges, int frameCount);

/// |tau - 1| of a record from its luminance now (y0) and predicted for the next frame (y1), with the floor
/// of docs/algorithms.md §1.3: tau = (y1 + floor)/(y0 + floor). Both dark: 0 (no change). Never NaN or Inf
/// for finite, non-negative inputs and floor > 0; a NaN input gives NaN and an infinite one Inf (lifespan 1).
double temporalChange(double y0, double y1, double floor);

/// The relative L2 change ||b - a|| / (||a|| + floor) of two coefficient vectors (same length): TauKind::L2,
/// by Parseval the relative L2 change of the band-limited radiance (docs/algorithms.md §1.7). A NaN or Inf
/// coefficient gives NaN (lifespan 1).
double coefficientChange(const std::vector<float> &a, const std::vector<float> &b, double floor);

/// TauKind::Band: the largest relative L2 change of one band's coefficients, max over l < order of
/// ||b_l - a_l|| / (||a_l|| + floor) (RGB-interleaved coefficients, docs/algorithms.md §1.7). It sees a change of
/// direction that leaves the whole vector's norm, and the low bands, nearly alone (a highlight that moves).
double bandChange(const std::vector<float> &a, const std::vector<float> &b, int order, double floor);

/// Gautron et al. 2007's lifespan n = clamp(floor(a^t / |tau - 1|), 1, delta_t_max) (docs/algorithms.md §1.2),
/// from change = |tau - 1|: no change gives delta_t_max; NaN or negative change gives 1.
int lifespan(double change, double accuracy, int maxLifespan);

} // namespace trc

#include "radiance/temporal/temporal.h"

#include <cmath>
#include <limits>

namespace trc {

const EnumNames<TemporalMode> &temporalModeNames() {
    static const EnumNames<TemporalMode> names("temporal mode", {{TemporalMode::Off, "off"},
                                                                 {TemporalMode::Lifespan, "lifespan"},
                                                                 {TemporalMode::Extrapolated, "extrapolated"},
                                                                 {TemporalMode::Interpolated, "interpolated"},
                                                                 {TemporalMode::Auto, "auto"}});
    return names;
}

const EnumNames<TauKind> &tauKindNames() {
    static const EnumNames<TauKind> names("tau", {{TauKind::Irradiance, "irradiance"}, {TauKind::L2, "l2"}, {TauKind::Band, "band"}});
    return names;
}

// docs/algorithms.md §1.1: one frame is a cache of its own, records never expire where no object or light moves, else
// interpolated.
int maxLifespanFor(const TemporalSettings &s, TemporalMode m) {
    if (s.maxLifespan != kAutoLifespan) return s.maxLifespan;
    return m == TemporalMode::Interpolated ? kInterpolatedLifespan : kNever;
}

TemporalPlan planTemporal(TemporalMode requested, bool lightingChanges, int frameCount) {
    if (requested != TemporalMode::Auto) return {requested, false, std::string("--temporal ") + temporalModeNames().name(requested)};
    if (frameCount <= 1) return {TemporalMode::Off, false, "auto: a single frame, a cache of its own (nothing to keep for later frames)"};
    if (!lightingChanges) return {TemporalMode::Lifespan, true, "auto: no object or light moves (the camera may), records never expire"};
    return {TemporalMode::Interpolated, false, "auto: objects or lights move, interpolated temporal gradients"};
}

double temporalChange(double y0, double y1, double floor) {
    if (std::isnan(y0) || std::isnan(y1)) return std::numeric_limits<double>::quiet_NaN(); // lifespan 1, not "no change"
    // docs/algorithms.md §1.3: tau = (max(0, y1) + f) / (max(0, y0) + f), never divided by E(t0) itself.
    const double a = std::max(0.0, y0) + floor, b = std::max(0.0, y1) + floor;
    if (!(a > 0.0) || !std::isfinite(a) || !std::isfinite(b)) return std::isfinite(a) && std::isfinite(b) ? 0.0 : HUGE_VAL;
    return std::abs(b / a - 1.0);
}

namespace {

// docs/algorithms.md §1.7 (TauKind::L2, Band): ||b - a|| / (||a|| + floor) over coefficients [from, to).
double rangeChange(const std::vector<float> &a, const std::vector<float> &b, size_t from, size_t to, double floor) {
    double d2 = 0.0, a2 = 0.0;
    for (size_t i = from; i < to; ++i) {
        d2 += (double(b[i]) - double(a[i])) * (double(b[i]) - double(a[i]));
        a2 += double(a[i]) * double(a[i]);
    }
    const double denom = std::sqrt(a2) + floor;
    if (!std::isfinite(d2) || !std::isfinite(denom)) return std::numeric_limits<double>::quiet_NaN(); // lifespan 1
    return denom > 0.0 ? std::sqrt(d2) / denom : 0.0;
}

} // namespace

double coefficientChange(const std::vector<float> &a, const std::vector<float> &b, double floor) { return rangeChange(a, b, 0, a.size(), floor); }

double bandChange(const std::vector<float> &a, const std::vector<float> &b, int order, double floor) {
    double worst = 0.0;
    for (int l = 0; l < order; ++l) {
        // Band l holds coefficients l^2 .. (l+1)^2 - 1, three channels each.
        const double c = rangeChange(a, b, size_t(3 * l * l), size_t(3 * (l + 1) * (l + 1)), floor);
        if (!(c <= worst)) worst = c; // NaN wins: lifespan 1
    }
    return worst;
}

int lifespan(double change, double accuracy, int maxLifespan) {
    if (!(change >= 0.0)) return 1; // NaN: recompute next frame
    // Gautron et al. 2007 (reconstructed; docs/algorithms.md §1.2): usable while t - t0 <= a^t / |tau - 1|,
    // n = clamp(floor(a^t / |tau - 1|), 1, delta_t_max); at least the frame of creation.
    if (change * double(maxLifespan) <= accuracy) return maxLifespan;
    return std::max(1, std::min(maxLifespan, int(std::floor(accuracy / change))));
}

} // namespace trc

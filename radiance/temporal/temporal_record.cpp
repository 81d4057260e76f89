#include "radiance/temporal/temporal_record.h"

#include <cmath>

namespace trc {

namespace {

/// Records carried by their object's similarity (docs/algorithms.md §1.6).
void moveSupport(RecordSupport &r, const Similarity &d) {
    r.p = d.point(r.p);
    r.n = d.normal(r.n);
    for (float *len : {&r.radius, &r.unclampedRadius, &r.rMin, &r.rMax, &r.harmonicMeanDistance, &r.minHitDistance}) *len *= d.scale;
}

} // namespace

Frame movedFrame(const Frame &f, const Similarity &d) { return Frame(d.normal(f.s), d.normal(f.t), d.normal(f.n)); }

IrradianceRecord moved(IrradianceRecord r, const Similarity &d) {
    moveSupport(r, d);
    const Matrix3f R = d.rotation.toRotationMatrix();
    r.rotationalGradient = R * r.rotationalGradient;
    r.translationalGradient = R * r.translationalGradient / d.scale;
    return r;
}

RadianceRecord moved(RadianceRecord r, const Similarity &d) {
    moveSupport(r, d);
    r.frame = movedFrame(r.frame, d); // the coefficients stay: they live in the record's frame
    for (float &g : r.gradS) g /= d.scale;
    for (float &g : r.gradT) g /= d.scale;
    return r;
}

/// a's geometry with values a + s (b - a) (Gautron et al. 2007 temporal gradients, reconstructed; per SH coefficient;
/// docs/algorithms.md §1.4, 1.7).
IrradianceRecord blend(const IrradianceRecord &a, const IrradianceRecord &b, float s) {
    IrradianceRecord r = a;
    r.E = (a.E + s * (b.E - a.E)).max(0.0f);
    r.rotationalGradient = a.rotationalGradient + s * (b.rotationalGradient - a.rotationalGradient);
    r.translationalGradient = a.translationalGradient + s * (b.translationalGradient - a.translationalGradient);
    return r;
}

namespace {

void blendInto(std::vector<float> &out, const std::vector<float> &a, const std::vector<float> &b, float s) {
    for (size_t i = 0; i < out.size(); ++i) out[i] = a[i] + s * (b[i] - a[i]);
}

} // namespace

RadianceRecord blend(const RadianceRecord &a, const RadianceRecord &b, float s) {
    RadianceRecord r = a;
    blendInto(r.lambda, a.lambda, b.lambda, s);
    blendInto(r.gradS, a.gradS, b.gradS, s);
    blendInto(r.gradT, a.gradT, b.gradT, s);
    return r;
}

/// The size of a record's light that its change is measured against (luminance or coefficient norm).
double magnitude(const IrradianceRecord &r, TauKind) { return luminance(r.E); }
double magnitude(const RadianceRecord &r, TauKind kind) {
    if (kind == TauKind::Irradiance) return luminance(impliedIrradiance(r.lambda.data(), r.order));
    double s = 0.0;
    for (float v : r.lambda) s += double(v) * double(v);
    return std::sqrt(s);
}

/// |tau - 1| between a record and its estimate at the next frame (docs/algorithms.md §1.2, 1.3, 1.7).
double change(const IrradianceRecord &a, const IrradianceRecord &b, TauKind, double floor) { return temporalChange(luminance(a.E), luminance(b.E), floor); }
double change(const RadianceRecord &a, const RadianceRecord &b, TauKind kind, double floor) {
    if (kind == TauKind::L2) return coefficientChange(a.lambda, b.lambda, floor);
    if (kind == TauKind::Band) return bandChange(a.lambda, b.lambda, a.order, floor);
    return temporalChange(magnitude(a, kind), magnitude(b, kind), floor);
}

} // namespace trc

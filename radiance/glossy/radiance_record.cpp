#include "radiance/glossy/radiance_record.h"

#include "core/sh/gauss_legendre.h"
#include "core/sh/sh_basis.h"
#include "core/util/binary_io.h"

#include <algorithm>
#include <cmath>

namespace trc {

// z_l = 2 pi int_0^1 mu Pbar_l^0(mu) d mu, the clamped cosine's zonal coefficients (docs/algorithms.md §2.5).
const std::vector<double> &clampedCosineZonal() {
    // Built once for every band trc supports; Gauss-Legendre on [0, 1] with 64 nodes is exact for
    // the polynomial mu Pbar_l0(mu) of degree <= kShMaxBand + 1.
    static const std::vector<double> z = [] {
        std::vector<double> nodes, weights, out(kShMaxBand + 1, 0.0), p(shCount(kShMaxBand));
        gaussLegendre(64, nodes, weights);
        for (size_t i = 0; i < nodes.size(); ++i) {
            const double mu = 0.5 * (nodes[i] + 1.0);
            shLegendre(kShMaxBand, mu, std::sqrt(std::max(0.0, 1.0 - mu * mu)), p.data());
            for (int l = 0; l <= kShMaxBand; ++l) out[l] += 2.0 * M_PI * 0.5 * weights[i] * mu * p[shIndex(l, 0)];
        }
        return out;
    }();
    return z;
}

Color3f impliedIrradiance(const float *lambda, int order) {
    const std::vector<double> &z = clampedCosineZonal();
    Eigen::Array3d E = Eigen::Array3d::Zero();
    for (int l = 0; l < order; ++l)
        for (int c = 0; c < 3; ++c) E[c] += z[l] * double(lambda[shIndex(l, 0) * 3 + c]);
    return E.cast<float>();
}

void RadianceRecord::write(BinaryWriter &w) const {
    RecordSupport::write(w);
    frame.write(w);
    w.put(int32_t(order));
    w.putVector(lambda);
    w.putVector(gradS);
    w.putVector(gradT);
}

RadianceRecord RadianceRecord::read(BinaryReader &in) {
    RadianceRecord r;
    static_cast<RecordSupport &>(r) = RecordSupport::read(in);
    r.frame = Frame::read(in);
    r.order = in.get<int32_t>();
    if (r.order < 1 || r.order > 30) in.fail("SH order " + std::to_string(r.order) + " out of range");
    for (std::vector<float> *v : {&r.lambda, &r.gradS, &r.gradT}) {
        *v = in.getVector<float>();
        if (v->size() != size_t(3 * r.order * r.order)) in.fail("a radiance record of order " + std::to_string(r.order) + " with " + std::to_string(v->size()) + " values");
    }
    return r;
}

bool finiteValue(const RadianceRecord &r) {
    const auto finite = [](const std::vector<float> &v) { return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); }); };
    return finite(r.lambda) && finite(r.gradS) && finite(r.gradT);
}

} // namespace trc

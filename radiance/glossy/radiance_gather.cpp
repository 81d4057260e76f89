#include "radiance/glossy/radiance_gather.h"

#include "core/sh/sh_basis.h"
#include "core/util/binary_io.h"
#include "core/util/timer.h"

#include <chrono>

namespace trc {

void RadianceRecordTimes::write(BinaryWriter &w) const {
    w.put(projection);
    w.put(gradients);
}

RadianceRecordTimes RadianceRecordTimes::read(BinaryReader &in) {
    RadianceRecordTimes t;
    in.get(t.projection);
    in.get(t.gradients);
    return t;
}

StrataLayout radianceStrata(const GatherSettings &settings, int order) {
    const int M = std::max(settings.hemisphere, order);
    return StrataLayout{M, phiDivisions(M), StrataKind::UniformSolidAngle};
}

RadianceRecord radianceRecordFromStrata(const HemisphereStrata &h, const ShBorderTable &table, const Frame &frame, const RecordPlacement &at,
                                        const GatherSettings &settings, float sceneExtent, RadianceRecordTimes *times) {
    const Timer t0;
    RadianceRecord r;
    r.p = at.p;
    r.n = frame.n;
    r.frame = frame;
    r.order = table.order;
    const int n2 = r.order * r.order;
    // Krivanek et al. 2005 eq. 2 (numbering unverified; docs/algorithms.md §2.1): lambda_lm = int L(w) Y_lm(w) dw,
    // by the strata (each 2 pi / (M N) sr).
    const double cellWeight = 2.0 * M_PI / double(h.M * h.N);
    std::vector<double> acc(static_cast<size_t>(n2) * 3, 0.0), y(static_cast<size_t>(n2));
    for (size_t i = 0; i < h.dirs.size(); ++i) {
        if (!(h.radiance[i] != 0.0f).any()) continue;
        shEvalBasis<double>(r.order - 1, h.dirs[i].cast<double>(), y.data());
        const Eigen::Array3d L = h.radiance[i].cast<double>() * cellWeight;
        for (int k = 0; k < n2; ++k)
            for (int c = 0; c < 3; ++c) acc[size_t(k) * 3 + c] += y[k] * L[c];
    }
    r.lambda.assign(acc.begin(), acc.end());
    const double projectionSeconds = t0.seconds();
    const Timer t1;
    shTranslationalGradients(table, h, r.gradS, r.gradT);
    if (times) {
        times->projection += projectionSeconds;
        times->gradients += t1.seconds();
    }
    hemisphereDistances(h, r.harmonicMeanDistance, r.minHitDistance);
    // The irradiance cache's radius rules on the irradiance the record implies and its gradient (docs/algorithms.md §2.5).
    const Color3f E = impliedIrradiance(r.lambda.data(), r.order);
    const Color3f dEs = impliedIrradiance(r.gradS.data(), r.order), dEt = impliedIrradiance(r.gradT.data(), r.order);
    const Color3f gradNorm = (dEs * dEs + dEt * dEt).sqrt();
    const float damping = setRecordRadius(r, E, gradNorm, at.footprint, settings, sceneExtent);
    for (size_t i = 0; i < r.gradS.size(); ++i) {
        r.gradS[i] *= damping;
        r.gradT[i] *= damping;
    }
    return r;
}

RadianceRecord computeRadianceRecord(const GatherContext &g, const ShBorderTable &table, const RecordPlacement &at, PCG32 &rng, RayCounters &rays,
                                     const RadianceGatherExtras &extras) {
    HemisphereStrata h(table.layout.M, table.layout.N, StrataKind::UniformSolidAngle);
    const Frame frame = extras.frame ? *extras.frame : Frame(at.n);
    gatherStrata(g, at, frame, h, rng, rays, extras.trace);
    if (extras.trace) extras.trace->strata = h;
    return radianceRecordFromStrata(h, table, frame, at, g.settings, sceneExtent(g.accel), extras.times);
}

} // namespace trc

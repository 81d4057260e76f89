#include "radiance/glossy/radiance_cache.h"

#include "core/sh/sh_basis.h"
#include "core/sh/sh_rotation.h"
#include "core/util/binary_io.h"
#include "core/util/timer.h"

#include <chrono>

namespace trc {

void ShRotationCounters::write(BinaryWriter &w) const {
    w.put(rotations);
    w.put(seconds);
}

ShRotationCounters ShRotationCounters::read(BinaryReader &in) {
    ShRotationCounters c;
    in.get(c.rotations);
    in.get(c.seconds);
    return c;
}

namespace {

Eigen::Matrix3d frameMatrix(const Frame &f) {
    Eigen::Matrix3d m;
    m.col(0) = f.s.cast<double>();
    m.col(1) = f.t.cast<double>();
    m.col(2) = f.n.cast<double>();
    return m;
}

std::vector<float> rotated(const ShZyzRotation<float> &rot, const std::vector<float> &c) {
    std::vector<float> out(c.size());
    shApply(rot, c.data(), out.data(), 3);
    return out;
}

} // namespace

// The world-space copy D(F_k) lambda_k (and its gradients): one rotation per lookup (docs/algorithms.md §2.4).
uint32_t RadianceCache::insert(RadianceRecord record, bool clamp) {
    const ShZyzRotation<float> toWorld = makeShZyzRotation<float>(frameMatrix(record.frame), record.order - 1);
    WorldRecord w{rotated(toWorld, record.lambda),
                  rotated(toWorld, record.gradS),
                  rotated(toWorld, record.gradT),
                  record.frame.s,
                  record.frame.t,
                  impliedIrradiance(record.lambda.data(), record.order),
                  impliedIrradiance(record.gradS.data(), record.order),
                  impliedIrradiance(record.gradT.data(), record.order)};
    const uint32_t id = RecordCache::insert(std::move(record), clamp);
    if (world_.size() <= id) world_.resize(size_t(id) + 1);
    world_[id] = std::move(w);
    return id;
}

// Krivanek et al. 2005 eq. 11 (numbering unverified; docs/algorithms.md §2.4):
// D(F^T) sum_k w_k D(F_k) [L_k + (s_k.dp) dL_k/ds + (t_k.dp) dL_k/dt] / sum_k w_k.
RadianceInterpolation RadianceCache::interpolate(const Point3f &p, const Frame &F, int order, float *local, float *scratch,
                                                 ShRotationCounters &counters) const {
    RadianceInterpolation out;
    const int count = order * order * 3;
    std::fill(local, local + count, 0.0f);
    std::fill(scratch, scratch + count, 0.0f);
    auto rotate = [&](const Eigen::Matrix3d &R, const float *in, float *to) {
        const Timer t0;
        shApply(makeShZyzRotation<float>(R, order - 1), in, to, 3);
        counters.seconds += t0.seconds();
        ++counters.rotations;
    };
    // The sum stays in F (local) while every record has F itself; from the first record that does not,
    // it goes on in world space (scratch), the local part so far rotated there.
    bool sameFrame = true;
    forEachUsable(p, F.n, [&](uint32_t id, const RadianceRecord &r, float w) {
        const WorldRecord &k = world_[id];
        const Vector3f d = p - r.p;
        const float ds = k.s.dot(d), dt = k.t.dot(d);
        // Krivanek et al. 2005 eq. 11 translational term; dropped where it would turn the record's irradiance negative
        // or not finite (trc's sign test, docs/algorithms.md §2.4): a NaN never passes as non-negative.
        const Color3f withGradients = k.E + ds * k.dEs + dt * k.dEt;
        const bool gradients = isFinite(withGradients) && (withGradients >= 0.0f).all();
        if (sameFrame && !(r.frame.n == F.n && r.frame.s == F.s && r.frame.t == F.t)) {
            sameFrame = false;
            if (out.records > 0) rotate(frameMatrix(F), local, scratch);
        }
        const std::vector<float> &L = sameFrame ? r.lambda : k.lambda, &gS = sameFrame ? r.gradS : k.gradS, &gT = sameFrame ? r.gradT : k.gradT;
        float *acc = sameFrame ? local : scratch;
        for (int i = 0; i < count; ++i) acc[i] += w * (gradients ? L[size_t(i)] + ds * gS[size_t(i)] + dt * gT[size_t(i)] : L[size_t(i)]);
        out.weightSum += w;
        ++out.records;
    });
    if (!(out.weightSum > 0.0f)) return out;
    if (!sameFrame) rotate(frameMatrix(F).transpose(), scratch, local); // the world sum into F
    const float inv = 1.0f / out.weightSum;
    for (int i = 0; i < count; ++i) local[i] *= inv;
    return out;
}

// Krivanek et al. 2005 eq. 4 (numbering unverified; docs/algorithms.md §2.3): L_o = sum_lm lambda_lm f_lm(wo), clamped >= 0.
Color3f outgoingRadiance(const float *local, const BrdfShTable &table, const Vector3f &woLocal, float *scratch) {
    // A view below the shading hemisphere (smooth normals) reflects nothing, as eval (docs/algorithms.md §7).
    if (!(woLocal.z() > 0.0f)) return Color3f::Zero();
    const int n2 = table.order * table.order;
    brdfShCoefficients(table, std::acos(std::clamp(double(woLocal.z()), -1.0, 1.0)), std::atan2(double(woLocal.y()), double(woLocal.x())), scratch);
    Eigen::Array3d L = Eigen::Array3d::Zero();
    for (int i = 0; i < n2; ++i)
        for (int c = 0; c < 3; ++c) L[c] += double(local[i * 3 + c]) * double(scratch[i * 3 + c]);
    return L.max(0.0).cast<float>();
}

// Krivanek et al. 2005 eq. 4 with f_lm = d L_lm + s S_lm(alpha) (docs/algorithms.md §2.3.1), clamped >= 0.
Color3f outgoingRadiance(const float *local, const RoughnessShTable &table, int order, const GGX &ggx, const Vector3f &woLocal, float *scratch) {
    if (!(woLocal.z() > 0.0f)) return Color3f::Zero();
    const double thetaO = std::acos(std::clamp(double(woLocal.z()), -1.0, 1.0)), phiO = std::atan2(double(woLocal.y()), double(woLocal.x()));
    return roughnessShReflect(table, local, order, ggx.diffuseReflectance(), ggx.specularReflectance(), ggx.alpha(), thetaO, phiO, scratch).max(0.0f);
}

} // namespace trc

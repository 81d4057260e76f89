#include "core/render/aov.h"

namespace trc {

SampleAov firstHitAov(const ShadingPoint *sp) {
    SampleAov aov;
    if (!sp) return aov; // nothing behind the scene: no surface, no normal (docs/algorithms.md §8.4)
    aov.normal = sp->frame.n;
    aov.material = int(sp->materialIndex);
    // An emitter's pixel is its own radiance, nothing reflected: albedo 1, as OIDN takes a background (docs/algorithms.md §8.4).
    aov.albedo = sp->material->isEmitter() ? Color3f(Color3f::Ones()) : sp->bsdf->directionalAlbedo(sp->woLocal);
    return aov;
}

void MaterialVote::add(int material) {
    for (auto &v : votes_)
        if (v.first == material) {
            ++v.second;
            return;
        }
    votes_.emplace_back(material, 1);
}

int MaterialVote::winner() const {
    // M(x, y) = argmax_m #{s : m(h_s) = m}, ties to the first voted for (docs/algorithms.md §8.4).
    int best = -1, most = 0;
    for (const auto &v : votes_)
        if (v.second > most) best = v.first, most = v.second;
    return best;
}

} // namespace trc

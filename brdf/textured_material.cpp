#include "brdf/textured_material.h"

#include "brdf/diffuse.h"
#include "brdf/ggx.h"
#include "brdf/phong.h"

#include <algorithm>
#include <new>

namespace trc {

static_assert(sizeof(GGX) <= BsdfStorage::kBytes && sizeof(Phong) <= BsdfStorage::kBytes && sizeof(Diffuse) <= BsdfStorage::kBytes,
              "a per-point BSDF must fit the shading point's storage");

Color3f SurfaceParameter::at(const Point2f &uv) const {
    if (!texture) return factor;
    // value = factor x the texture's bilinear value (docs/algorithms.md §7.8).
    return factor * texture->sample(uv, sampler).head<3>();
}

Color3f SurfaceParameter::minimum() const { return texture ? Color3f(factor * texture->minimum().head<3>()) : factor; }
Color3f SurfaceParameter::maximum() const { return texture ? Color3f(factor * texture->maximum().head<3>()) : factor; }

namespace {

/// The lobe parameter as the BSDF takes it: GGX alpha and Phong exponent > 0 (a texel of 0 gives the smallest that is).
float lobeParameter(float p) { return std::isfinite(p) ? std::max(p, 1e-4f) : 1e-4f; }

/// The specular lobe's albedo grid over the lobe parameters `lobes` holds: nodes evenly spaced in log p, neighbours at
/// most kGridRatio apart (docs/algorithms.md §7.8).
LobeAlbedoGrid albedoGrid(const TexturedLobes &lobes) {
    constexpr float kGridRatio = 1.25f;
    if (lobes.model == LobeModel::Diffuse) return {};
    const float lo = lobeParameter(lobes.lobe.minimum()[0]), hi = std::max(lo, lobeParameter(lobes.lobe.maximum()[0]));
    const float span = std::log(hi) - std::log(lo);
    const int intervals = std::max(1, int(std::ceil(span / std::log(kGridRatio))));
    const float step = std::max(span / float(intervals), 1e-6f);
    std::vector<std::shared_ptr<const Bsdf>> nodes;
    for (int k = 0; k <= intervals; ++k) {
        const float p = std::exp(std::log(lo) + float(k) * step);
        if (lobes.model == LobeModel::GGX) nodes.push_back(std::make_shared<GGX>(Color3f::Zero(), Color3f::Ones(), p));
        else nodes.push_back(std::make_shared<Phong>(Color3f::Zero(), Color3f::Ones(), p));
    }
    return LobeAlbedoGrid(std::move(nodes), std::log(lo), step);
}

} // namespace

TexturedMaterial::TexturedMaterial(const TexturedLobes &lobes) : lobes_(lobes), albedo_(albedoGrid(lobes)) {}

const Bsdf *TexturedMaterial::at(const Point2f &uv, BsdfStorage &storage) const {
    const Color3f d = lobes_.diffuse.at(uv);
    switch (lobes_.model) {
    case LobeModel::Diffuse: return new (storage.bytes) Diffuse(d);
    case LobeModel::Phong: {
        const float e = lobeParameter(lobes_.lobe.at(uv)[0]);
        auto *b = new (storage.bytes) Phong(d, lobes_.specular.at(uv), e);
        b->shareAlbedo(&albedo_, e);
        return b;
    }
    case LobeModel::GGX: {
        const float a = lobeParameter(lobes_.lobe.at(uv)[0]);
        auto *b = new (storage.bytes) GGX(d, lobes_.specular.at(uv), a);
        b->shareAlbedo(&albedo_, a);
        return b;
    }
    }
    return new (storage.bytes) Diffuse(d);
}

std::shared_ptr<const Bsdf> makeBsdf(LobeModel model, const Color3f &diffuse, const Color3f &specular, float p) {
    switch (model) {
    case LobeModel::Diffuse: break;
    case LobeModel::Phong: return std::make_shared<Phong>(diffuse, specular, p);
    case LobeModel::GGX: return std::make_shared<GGX>(diffuse, specular, p);
    }
    return std::make_shared<Diffuse>(diffuse);
}

std::shared_ptr<const Bsdf> TexturedMaterial::planningBsdf() const {
    // The sharpest lobe: GGX's smallest alpha, Phong's largest exponent.
    const SurfaceParameter &p = lobes_.lobe;
    const float sharpest = lobeParameter(lobes_.model == LobeModel::GGX ? p.minimum()[0] : p.maximum()[0]);
    return makeBsdf(lobes_.model, lobes_.diffuse.maximum(), lobes_.specular.maximum(), sharpest);
}

} // namespace trc

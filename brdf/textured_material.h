// A material whose diffuse colour, specular colour and lobe parameter (GGX alpha, Phong exponent) may each
// come from a texture (docs/algorithms.md §7.8): at every surface point it builds the trc BSDF of the
// values its textures hold there (brdf/diffuse.h, phong.h, ggx.h), in the shading point's storage.
// A texture's value is multiplied by the parameter's factor; scalar parameters read the red channel.
#pragma once

#include "brdf/lobe_albedo.h"
#include "core/image/texture.h"
#include "core/scene/textured_bsdf.h"

#include <memory>
#include <mutex>
#include <vector>

namespace trc {

/// One BSDF parameter over the surface: `factor` times a texture's filtered value, or `factor` alone.
struct SurfaceParameter {
    Color3f factor = Color3f::Ones();
    std::shared_ptr<const Texture> texture; ///< null: the factor everywhere
    TextureSampler sampler;
    Color3f at(const Point2f &uv) const;
    Color3f minimum() const; ///< over the surface (the texture's smallest texel, times the factor)
    Color3f maximum() const;
};

enum class LobeModel : uint8_t { Diffuse, Phong, GGX };

struct TexturedLobes {
    LobeModel model = LobeModel::Diffuse;
    SurfaceParameter diffuse, specular; ///< specular unused by Diffuse
    SurfaceParameter lobe;              ///< alpha (GGX) or exponent (Phong), red channel
};

/// The BSDF of `model` with these values (brdf/diffuse.h, phong.h, ggx.h); p is alpha or exponent, unused by Diffuse.
std::shared_ptr<const Bsdf> makeBsdf(LobeModel model, const Color3f &diffuse, const Color3f &specular, float p);

class TexturedMaterial final : public TexturedBsdf {
public:
    explicit TexturedMaterial(const TexturedLobes &lobes);
    const Bsdf *at(const Point2f &uv, BsdfStorage &storage) const override;
    /// The material's planning BSDF: its brightest colours with its sharpest lobe (Material::bsdf).
    std::shared_ptr<const Bsdf> planningBsdf() const;
    const TexturedLobes &lobes() const { return lobes_; }

private:
    TexturedLobes lobes_;
    LobeAlbedoGrid albedo_; ///< the specular lobe's albedo over the parameters the textures hold
};

} // namespace trc

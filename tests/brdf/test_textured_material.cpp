// A textured material (brdf/textured_material.h, docs/algorithms.md §7.8) against the uniform BSDFs of its texels' values.
#include "brdf/ggx.h"
#include "brdf/phong.h"
#include "brdf/textured_material.h"
#include "core/util/rng.h"
#include "core/util/sampling.h"

#include <catch2/catch.hpp>

#include <memory>

using namespace trc;

namespace {

/// A w x 1 texture of these RGB texels (alpha 1).
std::shared_ptr<const Texture> row(const std::vector<Color3f> &c) {
    std::vector<Texel> t;
    for (const Color3f &x : c) t.emplace_back(x[0], x[1], x[2], 1.0f);
    return std::make_shared<const Texture>(int(c.size()), 1, std::move(t));
}

SurfaceParameter textured(const Color3f &factor, std::shared_ptr<const Texture> tex, TextureFilter filter) {
    SurfaceParameter p;
    p.factor = factor;
    p.texture = std::move(tex);
    p.sampler.filter = filter;
    p.sampler.wrapS = p.sampler.wrapT = TextureWrap::ClampToEdge;
    return p;
}

/// A GGX whose diffuse, specular and alpha each come from a 2 x 1 texture.
TexturedLobes ggxLobes(TextureFilter filter) {
    TexturedLobes l;
    l.model = LobeModel::GGX;
    l.diffuse = textured(Color3f(0.5f, 1.0f, 1.0f), row({Color3f(0.8f, 0.2f, 0.1f), Color3f(0.1f, 0.3f, 0.6f)}), filter);
    l.specular = textured(Color3f::Ones(), row({Color3f(0.04f, 0.04f, 0.04f), Color3f(0.9f, 0.6f, 0.3f)}), filter);
    l.lobe = textured(Color3f::Ones(), row({Color3f::Constant(0.1f), Color3f::Constant(0.6f)}), filter);
    return l;
}

Vector3f randomDirection(PCG32 &rng) { return squareToCosineHemisphere(Point2f(rng.nextFloat(), rng.nextFloat())); }

} // namespace

TEST_CASE("a textured GGX at a texel is the uniform GGX of the texel's values: eval, pdf and samples", "[brdf][texture]") {
    const TexturedMaterial m(ggxLobes(TextureFilter::Nearest));
    struct Case {
        float u;
        GGX uniform;
    };
    const Case cases[] = {{0.25f, GGX(Color3f(0.4f, 0.2f, 0.1f), Color3f::Constant(0.04f), 0.1f)},
                          {0.75f, GGX(Color3f(0.05f, 0.3f, 0.6f), Color3f(0.9f, 0.6f, 0.3f), 0.6f)}};
    PCG32 rng(7, 1);
    for (const Case &c : cases) {
        BsdfStorage storage;
        const Bsdf *b = m.at(Point2f(c.u, 0.5f), storage);
        REQUIRE(b);
        CHECK(b->isGlossy());
        for (int k = 0; k < 200; ++k) {
            const Vector3f wi = randomDirection(rng), wo = randomDirection(rng);
            float pa = 0, pb = 0;
            const Color3f fa = b->evalPdf(wi, wo, pa), fb = c.uniform.evalPdf(wi, wo, pb);
            CHECK((fa - fb).abs().maxCoeff() <= 1e-6f * std::max(1.0f, fb.maxCoeff()));
            CHECK(pa == Approx(pb).epsilon(1e-6));
            const Point2f u(rng.nextFloat(), rng.nextFloat());
            const float uLobe = rng.nextFloat();
            const BsdfSample sa = b->sample(wo, u, uLobe), sb = c.uniform.sample(wo, u, uLobe);
            CHECK((sa.wi - sb.wi).norm() <= 1e-6f);
            CHECK((sa.weight - sb.weight).abs().maxCoeff() <= 1e-5f * std::max(1.0f, sb.weight.maxCoeff()));
        }
        // At the grid's end nodes (the texture's smallest and largest alpha) the shared albedo is the uniform BSDF's own.
        for (float cosO : {0.05f, 0.5f, 1.0f}) {
            const Vector3f wo(std::sqrt(1 - cosO * cosO), 0, cosO);
            const Color3f a = b->directionalAlbedo(wo), e = c.uniform.directionalAlbedo(wo);
            CHECK((a - e).abs().maxCoeff() <= 1e-4f);
        }
        b->~Bsdf();
    }
}

TEST_CASE("a textured GGX's albedo between the grid's nodes is within 1% of the uniform GGX's own table", "[brdf][texture]") {
    // Bilinear between alpha 0.1 and 0.6: every alpha in between, about 8 grid intervals.
    const TexturedMaterial m(ggxLobes(TextureFilter::Bilinear));
    double worst = 0;
    for (float u = 0.25f; u <= 0.75f; u += 0.0625f) {
        BsdfStorage storage;
        const Bsdf *b = m.at(Point2f(u, 0.5f), storage);
        const auto *g = dynamic_cast<const GGX *>(b);
        REQUIRE(g);
        const GGX uniform(g->diffuseReflectance(), g->specularReflectance(), g->alpha());
        for (float cosO : {0.1f, 0.4f, 0.7f, 1.0f}) {
            const Vector3f wo(std::sqrt(1 - cosO * cosO), 0, cosO);
            const Color3f a = b->directionalAlbedo(wo), e = uniform.directionalAlbedo(wo);
            worst = std::max(worst, double(((a - e).abs() / e).maxCoeff()));
        }
        b->~Bsdf();
    }
    CHECK(worst < 0.01);
    CHECK(worst > 0.0); // the grid interpolates: not the uniform BSDF's table itself
}

TEST_CASE("a textured material plans with its brightest colours and its sharpest lobe", "[brdf][texture]") {
    const TexturedMaterial ggx(ggxLobes(TextureFilter::Bilinear));
    const std::shared_ptr<const Bsdf> planned = ggx.planningBsdf();
    const auto *g = dynamic_cast<const GGX *>(planned.get());
    REQUIRE(g);
    CHECK(g->alpha() == Approx(0.1f));
    CHECK(g->diffuseReflectance().isApprox(Color3f(0.4f, 0.3f, 0.6f)));
    CHECK(g->specularReflectance().isApprox(Color3f(0.9f, 0.6f, 0.3f)));

    TexturedLobes l;
    l.model = LobeModel::Phong;
    l.diffuse.factor = Color3f::Constant(0.5f);
    l.specular.factor = Color3f::Constant(0.2f);
    l.lobe = textured(Color3f::Constant(10.0f), row({Color3f::Constant(2.0f), Color3f::Constant(8.0f)}), TextureFilter::Bilinear);
    const std::shared_ptr<const Bsdf> phong = TexturedMaterial(l).planningBsdf();
    const auto *p = dynamic_cast<const Phong *>(phong.get());
    REQUIRE(p);
    CHECK(p->exponent() == Approx(80.0f));
}

TEST_CASE("a shading point's BSDF copied rebuilds its own, equal to the original", "[brdf][texture]") {
    const TexturedMaterial m(ggxLobes(TextureFilter::Bilinear));
    PointBsdf a;
    a.bind(nullptr, &m, Point2f(0.4f, 0.5f));
    PointBsdf b = a, c;
    c = b;
    const Vector3f wi(0.3f, 0.1f, 0.9f), wo(-0.2f, 0.4f, 0.8f);
    for (const PointBsdf *x : {&b, &c}) {
        CHECK(x->get() != a.get());
        CHECK(x->get()->eval(wi.normalized(), wo.normalized()).isApprox(a->eval(wi.normalized(), wo.normalized())));
    }
    // A uniform material's point BSDF is the material's own.
    const GGX uniform(Color3f::Zero(), Color3f::Ones(), 0.2f);
    PointBsdf u;
    u.bind(&uniform, nullptr, Point2f(0.4f, 0.5f));
    const PointBsdf v = u;
    CHECK(v.get() == &uniform);
}

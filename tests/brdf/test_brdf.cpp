#include "brdf/diffuse.h"
#include "brdf/ggx.h"
#include "brdf/phong.h"
#include "core/util/rng.h"
#include "core/util/sampling.h"

#include <catch2/catch.hpp>

#include <memory>
#include <vector>

using namespace trc;

/// Integral over the hemisphere of g(theta, phi) by the midpoint rule in (cos theta, phi).
template <class G> static double hemisphereIntegral(G g, int nTheta = 800, int nPhi = 400) {
    double sum = 0.0;
    for (int i = 0; i < nTheta; ++i) {
        const double mu = (i + 0.5) / nTheta, sinT = std::sqrt(1 - mu * mu);
        for (int j = 0; j < nPhi; ++j) {
            const double phi = 2 * M_PI * (j + 0.5) / nPhi;
            sum += g(Vector3f(float(sinT * std::cos(phi)), float(sinT * std::sin(phi)), float(mu)));
        }
    }
    return sum * (2 * M_PI) / (double(nTheta) * nPhi);
}

TEST_CASE("diffuse is albedo / pi above the surface and zero below", "[brdf]") {
    const Diffuse d(Color3f(0.5f, 0.25f, 1.0f));
    const Color3f f = d.eval(Vector3f(0, 0.6f, 0.8f), Vector3f(0.8f, 0, 0.6f));
    CHECK(f.x() == Approx(0.5f / kPi));
    CHECK(f.z() == Approx(1.0f / kPi));
    CHECK((d.eval(Vector3f(0, 0.6f, -0.8f), Vector3f(0, 0, 1)) == 0.0f).all());
    CHECK_FALSE(d.isGlossy());
}

TEST_CASE("Phong albedo at normal incidence equals diffuse + specular", "[brdf]") {
    for (float e : {1.0f, 20.0f, 200.0f}) {
        const Phong p(Color3f::Constant(0.3f), Color3f::Constant(0.5f), e);
        const double albedo = hemisphereIntegral([&](const Vector3f &wi) { return p.eval(wi, Vector3f(0, 0, 1)).x() * wi.z(); }, 3000, 64);
        CHECK(albedo == Approx(0.8).epsilon(2e-3));
    }
}

TEST_CASE("directional albedo equals a brute-force quadrature of f cos over the hemisphere", "[brdf][aov]") {
    const Diffuse d(Color3f(0.5f, 0.25f, 1.0f));
    CHECK((d.directionalAlbedo(Vector3f(0.6f, 0.0f, 0.8f)) == Color3f(0.5f, 0.25f, 1.0f)).all());
    const Phong phong(Color3f(0.2f, 0.1f, 0.3f), Color3f(0.5f, 0.7f, 0.2f), 12.0f);
    const GGX smooth(Color3f(0.1f, 0.0f, 0.2f), Color3f(0.8f, 0.5f, 1.0f), 0.15f), rough(Color3f::Zero(), Color3f::Ones(), 0.8f);
    // Cosines between the table's nodes (every 1/32) and on one, from near-normal to grazing.
    for (float cosO : {0.97f, 0.8125f, 0.55f, 0.31f, 0.12f}) {
        const Vector3f wo(std::sqrt(1.0f - cosO * cosO), 0.0f, cosO);
        for (const Bsdf *f : {static_cast<const Bsdf *>(&phong), static_cast<const Bsdf *>(&smooth), static_cast<const Bsdf *>(&rough)}) {
            const Color3f rho = f->directionalAlbedo(wo);
            // rho(wo) by the midpoint rule in (cos theta_i, phi_i), all three channels at once.
            Eigen::Array3d q = Eigen::Array3d::Zero();
            const int nMu = 3000, nPhi = 600;
            for (int i = 0; i < nMu; ++i) {
                const double mu = (i + 0.5) / nMu, sinT = std::sqrt(1 - mu * mu);
                for (int j = 0; j < nPhi; ++j) {
                    const double phi = 2 * M_PI * (j + 0.5) / nPhi;
                    const Vector3f wi(float(sinT * std::cos(phi)), float(sinT * std::sin(phi)), float(mu));
                    q += (f->eval(wi, wo) * wi.z()).cast<double>();
                }
            }
            q *= 2 * M_PI / (double(nMu) * nPhi);
            for (int c = 0; c < 3; ++c) {
                INFO("cos theta_o " << cosO << ", channel " << c << ": table " << rho[c] << ", quadrature " << q[c]);
                CHECK(double(rho[c]) == Approx(q[c]).epsilon(5e-3).margin(1e-4));
            }
        }
    }
    // Phong at normal incidence reflects diffuse + specular exactly (docs/algorithms.md §7.2).
    const Color3f normal = phong.directionalAlbedo(Vector3f(0.0f, 0.0f, 1.0f));
    for (int c = 0; c < 3; ++c) CHECK(normal[c] == Approx(Color3f(0.7f, 0.8f, 0.5f)[c]).epsilon(1e-3));
    // A white lobe of Fresnel 1 never reflects more than arrives; a rough one loses part of it (single scattering).
    for (float cosO : {1.0f, 0.5f, 0.01f}) {
        const Vector3f wo(std::sqrt(1.0f - cosO * cosO), 0.0f, cosO);
        CHECK(rough.directionalAlbedo(wo).maxCoeff() < 0.9f);
        CHECK(GGX(Color3f::Zero(), Color3f::Ones(), 0.01f).directionalAlbedo(wo).maxCoeff() <= 1.0f);
    }
}

TEST_CASE("GGX distribution is normalized: integral of D cos = 1", "[brdf]") {
    for (float alpha : {0.05f, 0.2f, 0.7f}) {
        const GGX g(Color3f::Zero(), Color3f::Ones(), alpha);
        const double integral = hemisphereIntegral([&](const Vector3f &h) { return g.distribution(h) * h.z(); }, 20000, 8);
        INFO("alpha " << alpha);
        CHECK(integral == Approx(1.0).epsilon(5e-3));
    }
}

TEST_CASE("BRDFs are reciprocal and finite in hard cases", "[brdf]") {
    const Phong phong(Color3f::Constant(0.2f), Color3f::Constant(0.5f), 1e5f);
    const GGX ggx(Color3f::Constant(0.1f), Color3f::Constant(0.9f), 1e-3f);
    PCG32 rng(7, 11);
    for (int i = 0; i < 1000; ++i) {
        const Vector3f a = squareToCosineHemisphere(Point2f(rng.nextFloat(), rng.nextFloat()));
        const Vector3f b = squareToCosineHemisphere(Point2f(rng.nextFloat(), rng.nextFloat()));
        for (const Bsdf *f : {static_cast<const Bsdf *>(&phong), static_cast<const Bsdf *>(&ggx)}) {
            const Color3f ab = f->eval(a, b), ba = f->eval(b, a);
            REQUIRE(isFinite(ab));
            CHECK(ab.x() == Approx(ba.x()).epsilon(1e-4));
        }
    }
    // wo at 89.9 degrees, wi in the mirror direction: large but finite.
    const float t = degToRad(89.9f);
    const Vector3f wo(std::sin(t), 0, std::cos(t)), mirror(-std::sin(t), 0, std::cos(t));
    CHECK(isFinite(phong.eval(mirror, wo)));
    CHECK(isFinite(ggx.eval(mirror, wo)));
    CHECK(isFinite(ggx.eval(Vector3f(0, 0, 1), Vector3f(0, 0, 1))));
}

TEST_CASE("lobe masks combine as bit sets", "[brdf]") {
    STATIC_REQUIRE((BsdfLobe::Diffuse | BsdfLobe::Glossy) == BsdfLobe::All);
    STATIC_REQUIRE((BsdfLobe::All & BsdfLobe::Glossy) == BsdfLobe::Glossy);
    STATIC_REQUIRE(hasLobe(BsdfLobe::All, BsdfLobe::Diffuse));
    STATIC_REQUIRE_FALSE(hasLobe(BsdfLobe::Glossy, BsdfLobe::Diffuse));
}

TEST_CASE("diffuse has no glossy lobe: f, pdf and samples with the glossy mask are zero", "[brdf]") {
    const Diffuse d(Color3f(0.5f, 0.25f, 1.0f));
    const Vector3f wi(0, 0.6f, 0.8f), wo(0.8f, 0, 0.6f);
    CHECK((d.eval(wi, wo, BsdfLobe::Glossy) == 0.0f).all());
    CHECK(d.pdf(wi, wo, BsdfLobe::Glossy) == 0.0f);
    CHECK_FALSE(d.sample(wo, Point2f(0.3f, 0.7f), 0.5f, BsdfLobe::Glossy).valid());
    CHECK((d.eval(wi, wo, BsdfLobe::Diffuse) == d.eval(wi, wo)).all());
    CHECK(d.pdf(wi, wo, BsdfLobe::Diffuse) == d.pdf(wi, wo));
}

namespace {

/// A diffuse + specular BSDF with the colours it was made from.
struct TwoLobes {
    const char *name;
    std::shared_ptr<Bsdf> bsdf;
    Color3f diffuse, specular;
    float pSpecular() const { return specularLobeProbability(diffuse, specular); }
};

std::vector<TwoLobes> twoLobeCases() {
    const Color3f d(0.3f, 0.2f, 0.1f), s(0.5f, 0.6f, 0.4f);
    return {{"phong e=20", std::make_shared<Phong>(d, s, 20.0f), d, s},
            {"phong e=1e4", std::make_shared<Phong>(d, s, 1e4f), d, s},
            {"ggx alpha=0.3", std::make_shared<GGX>(d, s, 0.3f), d, s},
            {"ggx alpha=1e-3", std::make_shared<GGX>(d, s, 1e-3f), d, s}};
}

} // namespace

TEST_CASE("the lobes add up: eval(Diffuse) + eval(Glossy) = eval(All), pdf(All) their mixture", "[brdf]") {
    PCG32 rng(3, 9);
    for (const TwoLobes &c : twoLobeCases())
        for (int i = 0; i < 2000; ++i) {
            INFO(c.name);
            const Vector3f wi = squareToUniformSphere(Point2f(rng.nextFloat(), rng.nextFloat()));
            const Vector3f wo = squareToUniformSphere(Point2f(rng.nextFloat(), rng.nextFloat()));
            const Bsdf &b = *c.bsdf;
            // Exact: the glossy-only f adds zero, the diffuse-only f adds zero, in the same float operations.
            REQUIRE((b.eval(wi, wo, BsdfLobe::Diffuse) + b.eval(wi, wo, BsdfLobe::Glossy) == b.eval(wi, wo)).all());
            REQUIRE((b.eval(wi, wo) == b.eval(wi, wo, BsdfLobe::All)).all());
            // One-sample mixture density (Veach 1997, sec. 9.2.4): pdf = (1 - p_s) pdf_diffuse + p_s pdf_glossy.
            const float p = c.pSpecular(), mixture = (1.0f - p) * b.pdf(wi, wo, BsdfLobe::Diffuse) + p * b.pdf(wi, wo, BsdfLobe::Glossy);
            REQUIRE(b.pdf(wi, wo) == Approx(mixture).epsilon(1e-5).margin(1e-30));
            float pdf = 0.0f;
            REQUIRE((b.evalPdf(wi, wo, pdf, BsdfLobe::Glossy) == b.eval(wi, wo, BsdfLobe::Glossy)).all());
            REQUIRE(pdf == b.pdf(wi, wo, BsdfLobe::Glossy));
        }
}

TEST_CASE("the pdf of each lobe mask integrates to 1 over the hemisphere where the lobe stays above it", "[brdf]") {
    const Color3f d = Color3f::Constant(0.3f), s = Color3f::Constant(0.5f);
    const float pS = specularLobeProbability(d, s), alpha = 0.3f;
    // GGX at normal incidence: the visible normals are D(h) cos(theta_h), and wi stays above for theta_h < 45 degrees,
    // probability tan^2 / (alpha^2 + tan^2) at tan = 1 (Walter et al. 2007, eq. 35).
    const double ggxAbove = 1.0 / (1.0 + double(alpha) * alpha);
    struct Expect {
        const char *name;
        std::shared_ptr<Bsdf> bsdf;
        float thetaO;
        double glossy;
    };
    const std::vector<Expect> cases = {{"phong e=20, normal incidence", std::make_shared<Phong>(d, s, 20.0f), 0.0f, 1.0},
                                       {"phong e=50, 30 degrees", std::make_shared<Phong>(d, s, 50.0f), 30.0f, 1.0},
                                       {"ggx alpha=0.3, normal incidence", std::make_shared<GGX>(d, s, alpha), 0.0f, ggxAbove}};
    for (const Expect &e : cases) {
        const float t = degToRad(e.thetaO);
        const Vector3f wo(std::sin(t), 0.0f, std::cos(t));
        const auto integral = [&](BsdfLobe lobes) { return hemisphereIntegral([&](const Vector3f &wi) { return e.bsdf->pdf(wi, wo, lobes); }, 1600, 400); };
        INFO(e.name);
        CHECK(integral(BsdfLobe::Diffuse) == Approx(1.0).epsilon(1e-3));
        CHECK(integral(BsdfLobe::Glossy) == Approx(e.glossy).epsilon(2e-3));
        CHECK(integral(BsdfLobe::All) == Approx((1.0 - pS) + pS * e.glossy).epsilon(2e-3));
    }
    const Diffuse diffuse(d);
    CHECK(hemisphereIntegral([&](const Vector3f &wi) { return diffuse.pdf(wi, Vector3f(0.6f, 0.0f, 0.8f), BsdfLobe::Diffuse); }) == Approx(1.0).epsilon(1e-3));
}

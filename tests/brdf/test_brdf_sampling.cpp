// BRDF importance sampling: sample() agrees with pdf() (chi-square on a
// theta x phi histogram about the lobe axis), for the whole BSDF and for each
// lobe alone, pdf integrates to the share of valid samples, the weight is
// f cos / pdf, glossy-lobe sampling is unbiased, albedo stays <= 1, hard
// parameters stay finite.
#include "brdf/diffuse.h"
#include "brdf/ggx.h"
#include "brdf/phong.h"
#include "tests/support/chi2.h"
#include "core/util/frame.h"
#include "core/util/rng.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <utility>

using namespace trc;

namespace {

struct Case {
    std::string name;
    std::shared_ptr<Bsdf> bsdf;
};

std::vector<Case> cases() {
    return {
        {"diffuse", std::make_shared<Diffuse>(Color3f(0.8f, 0.5f, 0.2f))},
        {"phong e=20", std::make_shared<Phong>(Color3f::Constant(0.3f), Color3f::Constant(0.5f), 20.0f)},
        {"phong e=500 specular only", std::make_shared<Phong>(Color3f::Zero(), Color3f::Constant(0.9f), 500.0f)},
        {"phong e=100 mostly diffuse", std::make_shared<Phong>(Color3f::Constant(0.7f), Color3f::Constant(0.1f), 100.0f)},
        {"ggx alpha=0.2", std::make_shared<GGX>(Color3f::Constant(0.2f), Color3f::Constant(0.7f), 0.2f)},
        {"ggx alpha=0.05 specular only", std::make_shared<GGX>(Color3f::Zero(), Color3f::Constant(1.0f), 0.05f)},
        {"ggx alpha=0.7", std::make_shared<GGX>(Color3f::Zero(), Color3f(0.9f, 0.7f, 0.4f), 0.7f)},
    };
}

Vector3f fromAngle(float thetaDeg) {
    const float t = degToRad(thetaDeg);
    return Vector3f(std::sin(t), 0.0f, std::cos(t));
}

/// The histogram lives in a frame about the lobe's axis (the mirror direction
/// of wo), with theta' bins on a log scale from 1e-4 to pi, so lobes of any
/// width from exponent 1 to 1e4 fall across many bins.
constexpr int kThetaBins = 40, kPhiBins = 16;
constexpr double kThetaMin = 1e-4;

double thetaEdge(int i) { return i == 0 ? 0.0 : kThetaMin * std::pow(M_PI / kThetaMin, double(i - 1) / (kThetaBins - 1)); }

/// The inner theta' edges 1..kThetaBins-1, computed once (binning 400000 samples per case).
const std::vector<double> &innerEdges() {
    static const std::vector<double> edges = [] {
        std::vector<double> e;
        for (int i = 1; i < kThetaBins; ++i) e.push_back(thetaEdge(i));
        return e;
    }();
    return edges;
}

int binOf(const Frame &axis, const Vector3f &w) {
    const Vector3f l = axis.toLocal(w);
    const double theta = std::acos(std::clamp(double(l.z()), -1.0, 1.0));
    // The last bin i with theta >= thetaEdge(i).
    const std::vector<double> &edges = innerEdges();
    const int i = int(std::upper_bound(edges.begin(), edges.end(), theta) - edges.begin());
    double phi = std::atan2(l.y(), l.x());
    if (phi < 0.0) phi += 2.0 * M_PI;
    return i * kPhiBins + std::min(kPhiBins - 1, int(phi / (2.0 * M_PI) * kPhiBins));
}

/// A function of direction integrated over the sphere, in the frame about the lobe axis.
using DirectionFn = std::function<double(const Vector3f &)>;

/// 4x4-point Gauss-Legendre rule for g sin(theta') over [t0,t1] x [p0,p1] in the axis frame.
double gauss4(const DirectionFn &g, const Frame &axis, double t0, double t1, double p0, double p1) {
    static const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
    static const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) {
        const double t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * x[i];
        for (int j = 0; j < 4; ++j) {
            const double p = 0.5 * (p0 + p1) + 0.5 * (p1 - p0) * x[j];
            const Vector3f l(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
            sum += w[i] * w[j] * g(axis.toWorld(l)) * std::sin(t);
        }
    }
    return sum * 0.25 * (t1 - t0) * (p1 - p0);
}

/// Adaptive cubature: split into quarters until the estimate is stable, so sharp lobes are resolved.
double integrateRect(const DirectionFn &g, const Frame &axis, double t0, double t1, double p0, double p1, double whole, int depth) {
    const double tm = 0.5 * (t0 + t1), pm = 0.5 * (p0 + p1);
    const double q[4] = {gauss4(g, axis, t0, tm, p0, pm), gauss4(g, axis, tm, t1, p0, pm), gauss4(g, axis, t0, tm, pm, p1),
                         gauss4(g, axis, tm, t1, pm, p1)};
    const double parts = q[0] + q[1] + q[2] + q[3];
    if (depth >= 10 || std::abs(parts - whole) < 1e-9) return parts;
    return integrateRect(g, axis, t0, tm, p0, pm, q[0], depth + 1) + integrateRect(g, axis, tm, t1, p0, pm, q[1], depth + 1) +
           integrateRect(g, axis, t0, tm, pm, p1, q[2], depth + 1) + integrateRect(g, axis, tm, t1, pm, p1, q[3], depth + 1);
}

/// Integral of g over each histogram bin.
std::vector<double> integrateBins(const DirectionFn &g, const Frame &axis) {
    std::vector<double> out(kThetaBins * kPhiBins, 0.0);
    const double dphi = 2.0 * M_PI / kPhiBins;
    for (int i = 0; i < kThetaBins; ++i)
        for (int j = 0; j < kPhiBins; ++j) {
            const double t0 = thetaEdge(i), t1 = i + 1 < kThetaBins ? thetaEdge(i + 1) : M_PI, p0 = j * dphi;
            out[size_t(i * kPhiBins + j)] = integrateRect(g, axis, t0, t1, p0, p0 + dphi, gauss4(g, axis, t0, t1, p0, p0 + dphi), 0);
        }
    return out;
}

Frame mirrorAxis(const Vector3f &wo) { return Frame(Vector3f(-wo.x(), -wo.y(), wo.z())); }

/// Draws n samples for wo with the mask, checks each weight against eval cos / pdf,
/// the pdf's integral against the share of valid samples, and the sample histogram
/// against the integrated pdf by a chi-square test at significance `level`.
void checkChi2(const Bsdf &b, float thetaDeg, BsdfLobe lobes, double level) {
    const int n = 400000;
    const Vector3f wo = fromAngle(thetaDeg);
    const Frame axis = mirrorAxis(wo);
    PCG32 rng(uint64_t(thetaDeg * 10), 3);
    std::vector<double> observed(kThetaBins * kPhiBins, 0.0);
    int valid = 0;
    for (int k = 0; k < n; ++k) {
        const BsdfSample s = b.sample(wo, Point2f(rng.nextFloat(), rng.nextFloat()), rng.nextFloat(), lobes);
        if (!s.valid()) continue;
        ++valid;
        observed[size_t(binOf(axis, s.wi))] += 1.0;
        // The weight is f cos / pdf of the selected lobes, with pdf() as the density.
        const float pdf = b.pdf(s.wi, wo, lobes);
        REQUIRE(s.pdf == Approx(pdf).epsilon(1e-4));
        const Color3f expect = b.eval(s.wi, wo, lobes) * s.wi.z() / pdf;
        REQUIRE(s.weight.x() == Approx(expect.x()).epsilon(1e-4));
    }
    std::vector<double> expected = integrateBins([&](const Vector3f &wi) { return b.pdf(wi, wo, lobes); }, axis);
    double total = 0.0;
    for (double &e : expected) {
        total += e;
        e *= n;
    }
    // The pdf integrates to the share of samples that land above the surface.
    CHECK(total == Approx(double(valid) / n).epsilon(5e-3));
    const test::Chi2Result r = test::chi2Test(observed, expected);
    INFO("chi2 " << r.statistic << ", dof " << r.dof << ", p " << r.pValue);
    CHECK(r.pValue > level);
}

/// Sidak-corrected significance 1% over `tests` chi-square tests.
double sidakLevel(int tests) { return 1.0 - std::pow(0.99, 1.0 / tests); }

const float kChi2Angles[] = {0.0f, 35.0f, 70.0f, 87.0f};

} // namespace

TEST_CASE("BRDF sample() agrees with pdf() by a chi-square test", "[brdf][sampling]") {
    const std::vector<Case> all = cases();
    const int tests = int(all.size() * std::size(kChi2Angles));
    for (const Case &c : all)
        for (float theta : kChi2Angles) {
            INFO(c.name << ", theta_o " << theta);
            checkChi2(*c.bsdf, theta, BsdfLobe::All, sidakLevel(tests));
        }
    CHECK(tests == 28);
}

TEST_CASE("BRDF sample() with one lobe agrees with pdf() with that lobe by a chi-square test", "[brdf][sampling]") {
    std::vector<std::pair<Case, BsdfLobe>> masked; // every lobe a case has
    for (const Case &c : cases()) {
        if ((c.bsdf->diffuseReflectance() > 0.0f).any()) masked.emplace_back(c, BsdfLobe::Diffuse);
        if (c.bsdf->isGlossy()) masked.emplace_back(c, BsdfLobe::Glossy);
    }
    const int tests = int(masked.size() * std::size(kChi2Angles));
    for (const auto &[c, lobes] : masked)
        for (float theta : kChi2Angles) {
            INFO(c.name << (lobes == BsdfLobe::Glossy ? ", glossy lobe" : ", diffuse lobe") << ", theta_o " << theta);
            checkChi2(*c.bsdf, theta, lobes, sidakLevel(tests));
        }
    CHECK(tests == 40);
}

namespace {

/// Mean and variance of a stream of estimates.
struct Moments {
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    void add(double x) {
        sum += x;
        sum2 += x * x;
        ++n;
    }
    double mean() const { return sum / n; }
    double variance() const { return sum2 / n - mean() * mean(); }
};

/// A smooth incident radiance L(wi) that varies over the lobes.
double incident(const Vector3f &wi) { return 1.0 + 3.0 * double(wi.z()) * wi.z() + 2.0 * std::max(0.0, double(-wi.x())); }

/// Reflected radiance of the glossy lobe: integral of f_glossy L cos over the hemisphere (the rendering equation, Kajiya 1986), by cubature.
double glossyReflection(const Bsdf &b, const Vector3f &wo) {
    const auto integrand = [&](const Vector3f &wi) { return wi.z() > 0.0f ? b.eval(wi, wo, BsdfLobe::Glossy).x() * wi.z() * incident(wi) : 0.0; };
    double total = 0.0;
    for (double e : integrateBins(integrand, mirrorAxis(wo))) total += e;
    return total;
}

/// One-sample estimates of glossyReflection: by glossy-lobe sampling (first) and as radiance mode
/// estimated it before lobe selection, the whole BSDF's sample minus its Lambertian part (second).
std::pair<Moments, Moments> glossyEstimates(const Bsdf &b, const Vector3f &wo, int n, PCG32 &rng) {
    Moments lobe, subtracted;
    for (int k = 0; k < n; ++k) {
        const Point2f u(rng.nextFloat(), rng.nextFloat());
        const float uLobe = rng.nextFloat();
        const BsdfSample s = b.sample(wo, u, uLobe, BsdfLobe::Glossy);
        lobe.add(s.valid() ? s.weight.x() * incident(s.wi) : 0.0);
        const BsdfSample a = b.sample(wo, u, uLobe);
        const double w = a.valid() ? std::max(0.0, double(a.weight.x()) - b.diffuseReflectance().x() * kInvPi * a.wi.z() / a.pdf) : 0.0;
        subtracted.add(w * incident(a.wi));
    }
    return {lobe, subtracted};
}

} // namespace

TEST_CASE("glossy-lobe sampling estimates the glossy reflection without bias, with less variance than subtracting the diffuse part",
          "[brdf][sampling]") {
    for (const Case &c : cases())
        for (float theta : {0.0f, 40.0f, 75.0f}) {
            if (!(c.bsdf->diffuseReflectance() > 0.0f).any() || !c.bsdf->isGlossy()) continue; // both lobes
            const Vector3f wo = fromAngle(theta);
            const double reference = glossyReflection(*c.bsdf, wo);
            PCG32 rng(5, uint64_t(theta));
            const int n = 200000;
            const auto [lobe, subtracted] = glossyEstimates(*c.bsdf, wo, n, rng);
            INFO(c.name << ", theta_o " << theta << ": reference " << reference << ", mean " << lobe.mean() << " (subtracting: "
                        << subtracted.mean() << "), variance " << lobe.variance() << " (subtracting: " << subtracted.variance() << ")");
            CHECK(std::abs(lobe.mean() - reference) <= 4.0 * std::sqrt(lobe.variance() / n) + 1e-4 * reference);
            CHECK(std::abs(subtracted.mean() - reference) <= 4.0 * std::sqrt(subtracted.variance() / n) + 1e-4 * reference);
            CHECK(lobe.variance() < subtracted.variance());
        }
}

TEST_CASE("BRDF directional albedo stays <= 1, also at grazing angles", "[brdf][sampling]") {
    const std::vector<Case> energetic = {
        {"phong full", std::make_shared<Phong>(Color3f::Constant(0.5f), Color3f::Constant(0.5f), 10.0f)},
        {"phong sharp", std::make_shared<Phong>(Color3f::Zero(), Color3f::Ones(), 1000.0f)},
        {"ggx full", std::make_shared<GGX>(Color3f::Zero(), Color3f::Ones(), 0.3f)},
        {"ggx rough", std::make_shared<GGX>(Color3f::Zero(), Color3f::Ones(), 1.0f)},
        {"diffuse white", std::make_shared<Diffuse>(Color3f::Ones())},
    };
    for (const Case &c : energetic)
        for (float theta : {0.0f, 30.0f, 60.0f, 80.0f, 89.0f, 89.9f}) {
            INFO(c.name << ", theta_o " << theta);
            PCG32 rng(11, 5);
            double sum = 0.0, sum2 = 0.0;
            const int n = 100000;
            for (int k = 0; k < n; ++k) {
                const BsdfSample s = c.bsdf->sample(fromAngle(theta), Point2f(rng.nextFloat(), rng.nextFloat()), rng.nextFloat());
                const double w = s.valid() ? s.weight.x() : 0.0;
                REQUIRE(std::isfinite(w));
                sum += w;
                sum2 += w * w;
            }
            const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
            CHECK(mean <= 1.0 + 4.0 * se + 1e-6);
        }
}

TEST_CASE("diffuse albedo estimated by sampling equals the albedo", "[brdf][sampling]") {
    const Diffuse d(Color3f(0.6f, 0.3f, 0.9f));
    PCG32 rng(1, 2);
    for (int k = 0; k < 1000; ++k) {
        const BsdfSample s = d.sample(fromAngle(40.0f), Point2f(rng.nextFloat(), rng.nextFloat()), rng.nextFloat());
        REQUIRE(s.valid());
        CHECK(s.weight.y() == Approx(0.3f)); // cosine sampling: f cos / pdf = albedo exactly
    }
}

TEST_CASE("sampling and pdf stay finite for extreme parameters", "[brdf][sampling]") {
    const std::vector<Case> extreme = {
        {"phong e=1e5", std::make_shared<Phong>(Color3f::Constant(0.1f), Color3f::Constant(0.9f), 1e5f)},
        {"ggx alpha=1e-3", std::make_shared<GGX>(Color3f::Constant(0.1f), Color3f::Constant(0.9f), 1e-3f)},
    };
    for (const Case &c : extreme)
        for (float theta : {0.0f, 45.0f, 89.9f}) {
            INFO(c.name << ", theta_o " << theta);
            PCG32 rng(3, 4);
            int valid = 0;
            for (int k = 0; k < 20000; ++k) {
                const BsdfSample s = c.bsdf->sample(fromAngle(theta), Point2f(rng.nextFloat(), rng.nextFloat()), rng.nextFloat());
                REQUIRE(std::isfinite(s.pdf));
                REQUIRE(isFinite(s.weight));
                REQUIRE(isFinite(c.bsdf->eval(s.wi, fromAngle(theta))));
                valid += s.valid();
            }
            CHECK(valid > 0);
        }
}

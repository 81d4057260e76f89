// The radiance cache (radiance mode): per-coefficient gradients against finite
// differences, rotation-consistent lookups, analytic outgoing radiance,
// agreement with brute-force integration of the same gather rays, ringing.
#include "brdf/diffuse.h"
#include "brdf/material_table.h"
#include "brdf/ggx.h"
#include "brdf/phong.h"
#include "core/util/threads.h"
#include "core/sh/sh_rotation.h"
#include "radiance/plan/cache_plan.h"
#include "radiance/glossy/radiance_cache.h"
#include "radiance/glossy/radiance_gather.h"
#include "core/sh/sh_basis.h"
#include "core/sh/gauss_legendre.h"
#include "core/sh/sh_projection.h"
#include "tests/support/cache_render.h"
#include "tests/support/gradient_scene.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

#include <functional>
#include <limits>
#include <sstream>
#include <tuple>

using namespace trc;

namespace {

/// A record of the given order with M theta strata, the same jitter for every record.
RadianceRecord radianceRecordAt(const Accel &accel, const Emitters &emitters, const Point3f &p, const Normal3f &n, int order, int M) {
    GatherSettings g;
    g.hemisphere = M;
    g.pathTracing.bounces = 0;
    const ShBorderTable table = makeShBorderTable(radianceStrata(g, order), order);
    RayCounters rays;
    PCG32 rng(5, 9);
    return computeRadianceRecord({accel, emitters, g}, table, RecordPlacement{p, n, n, 1e-4f}, rng, rays);
}

double norm(const std::vector<double> &v) {
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s);
}

} // namespace

TEST_CASE("radiance record gradients match finite differences per coefficient", "[radiance][gradients]") {
    const int order = 6;
    for (bool occluder : {false, true}) {
        INFO((occluder ? "corner next to an occluder" : "open plane under a tilted panel"));
        const Scene scene = parseScene(test::gradientScene(occluder), "gradients.json");
        Accel accel(scene);
        const Emitters emitters(accel);
        const Point3f p(0, 0, 0);
        const Normal3f n(0, 1, 0);
        const float delta = 0.02f;
        const RadianceRecord r = radianceRecordAt(accel, emitters, p, n, order, 48);
        REQUIRE(r.lambda[0] > 0.0f);
        for (int axis = 0; axis < 2; ++axis) {
            const Vector3f dir = axis == 0 ? r.frame.s : r.frame.t;
            const RadianceRecord plus = radianceRecordAt(accel, emitters, p + delta * dir, n, order, 240);
            const RadianceRecord minus = radianceRecordAt(accel, emitters, p - delta * dir, n, order, 240);
            const std::vector<float> &g = axis == 0 ? r.gradS : r.gradT;
            std::vector<double> fd, err;
            double worst = 0;
            for (size_t i = 0; i < g.size(); i += 3) { // red channel of every coefficient
                fd.push_back((double(plus.lambda[i]) - double(minus.lambda[i])) / (2.0 * delta));
                err.push_back(double(g[i]) - fd.back());
            }
            for (size_t i = 0; i < fd.size(); ++i) worst = std::max(worst, std::abs(err[i]));
            const double rel = norm(err) / norm(fd);
            INFO("axis " << axis << ": relative L2 error over the " << fd.size() << " coefficients " << rel << ", worst coefficient error " << worst
                         << " of max |fd| " << *std::max_element(fd.begin(), fd.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }));
            for (size_t i = 0; i < fd.size(); ++i) UNSCOPED_INFO("  coefficient " << i << ": gradient " << g[i * 3] << " fd " << fd[i]);
            CHECK(rel < 0.05);
        }
    }
}

namespace {

Eigen::Matrix3d frameMatrixD(const Frame &f) {
    Eigen::Matrix3d m;
    m << f.s.cast<double>(), f.t.cast<double>(), f.n.cast<double>();
    return m;
}

/// The record's L_o toward world direction wo seen from shading frame F, evaluated directly:
/// lambda' = D(F^T F_k) lambda_k by the dense Ivanic-Ruedenberg rotation, dotted with the table at (theta_o, phi_o) in F.
Eigen::Array3d directOutgoingUnclamped(const RadianceRecord &r, const BrdfShTable &table, const Frame &F, const Vector3f &wo) {
    const int lmax = table.order - 1, n2 = table.order * table.order;
    const ShRotationMatrix<double> D = shRotationIvanicRuedenberg(frameMatrixD(F).transpose() * frameMatrixD(r.frame), lmax);
    std::vector<double> in(size_t(n2) * 3), out(size_t(n2) * 3);
    for (size_t i = 0; i < in.size(); ++i) in[i] = r.lambda[i];
    shApply(D, in.data(), out.data(), 3);
    const Vector3f w = F.toLocal(wo);
    const std::vector<float> f = brdfShCoefficients(table, std::acos(double(w.z())), std::atan2(double(w.y()), double(w.x())));
    Eigen::Array3d L = Eigen::Array3d::Zero();
    for (int i = 0; i < n2; ++i)
        for (int c = 0; c < 3; ++c) L[c] += out[size_t(i) * 3 + c] * double(f[size_t(i) * 3 + c]);
    return L;
}

Color3f directOutgoing(const RadianceRecord &r, const BrdfShTable &table, const Frame &F, const Vector3f &wo) {
    return directOutgoingUnclamped(r, table, F, wo).max(0.0).cast<float>();
}

/// A cache holding one record, with no clamping of its radius.
RadianceCache singleRecordCache(RadianceRecord r) {
    r.radius = r.unclampedRadius = 1.0f;
    r.rMin = 0.0f;
    r.rMax = 1e30f;
    RadianceCache cache(Eigen::AlignedBox3f(Point3f(-10, -10, -10), Point3f(10, 10, 10)), CacheSettings());
    cache.insert(r);
    return cache;
}

/// The cache's L_o at (p, F) toward wo.
Color3f cachedOutgoing(const RadianceCache &cache, const BrdfShTable &table, const Point3f &p, const Frame &F, const Vector3f &wo,
                       uint64_t *rotations = nullptr) {
    std::vector<float> local(size_t(table.order * table.order) * 3), scratch(local.size());
    ShRotationCounters counters;
    const RadianceInterpolation in = cache.interpolate(p, F, table.order, local.data(), scratch.data(), counters);
    REQUIRE(in.weightSum > 0.0f);
    if (rotations) *rotations = counters.rotations;
    return outgoingRadiance(local.data(), table, F.toLocal(wo), scratch.data());
}

/// A record whose strata see the given radiance at distance 1 (no gradients: every stratum the same distance).
RadianceRecord syntheticRecord(const Frame &frame, int order, int M, const std::function<Color3f(const Vector3f &)> &radiance) {
    GatherSettings g;
    g.hemisphere = M;
    const ShBorderTable table = makeShBorderTable(radianceStrata(g, order), order);
    HemisphereStrata h(table.layout.M, table.layout.N, StrataKind::UniformSolidAngle);
    PCG32 rng(1, 2);
    stratifiedDirections(h, rng);
    for (size_t i = 0; i < h.dirs.size(); ++i) {
        h.radiance[i] = radiance(h.dirs[i]);
        h.distance[i] = 1.0f;
    }
    return radianceRecordFromStrata(h, table, frame, RecordPlacement{Point3f::Zero(), frame.n, frame.n, 1e-3f}, g, 10.0f);
}

std::shared_ptr<Bsdf> phong(float exponent) { return std::make_shared<Phong>(Color3f(0.2f, 0.3f, 0.1f), Color3f(0.5f, 0.4f, 0.6f), exponent); }
std::shared_ptr<Bsdf> ggx(float alpha) { return std::make_shared<GGX>(Color3f(0.1f, 0.1f, 0.1f), Color3f(0.9f, 0.7f, 0.5f), alpha); }

} // namespace

TEST_CASE("a radiance record whose gather ray hits at distance 0 has finite coefficient gradients", "[radiance][gradients]") {
    // Hit distances are floored at the pixel footprint, which is 0 at the camera's eye: a border at distance 0 would divide
    // the coefficient gradients by zero (docs/algorithms.md §2.2).
    GatherSettings g;
    g.hemisphere = 8;
    const int order = 4;
    const ShBorderTable table = makeShBorderTable(radianceStrata(g, order), order);
    HemisphereStrata h(table.layout.M, table.layout.N, StrataKind::UniformSolidAngle);
    PCG32 rng(3, 7);
    stratifiedDirections(h, rng);
    for (size_t i = 0; i < h.dirs.size(); ++i) {
        h.radiance[i] = Color3f::Constant(1.0f + h.dirs[i].x() + 2.0f * h.dirs[i].y());
        h.distance[i] = i == h.index(table.layout.M / 2, 3) ? 0.0f : 1.0f;
    }
    const Frame frame(Vector3f(0, 0, 1));
    const RadianceRecord r = radianceRecordFromStrata(h, table, frame, RecordPlacement{Point3f::Zero(), frame.n, frame.n, 0.0f}, g, 10.0f);
    size_t nonFinite = 0;
    for (const std::vector<float> *v : {&r.lambda, &r.gradS, &r.gradT})
        for (float x : *v) nonFinite += std::isfinite(x) ? 0 : 1;
    CHECK(nonFinite == 0);
}

TEST_CASE("a radiance record with NaN or Inf gradients: the lookup drops the gradient term instead of letting it through", "[radiance][gradients][nan]") {
    // docs/algorithms.md §2.4: the translational term is used only where the record's irradiance with it is finite and >= 0.
    const int order = 4;
    const Frame frame(Vector3f(0.1f, 0.2f, 1.0f).normalized());
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        RadianceRecord r = syntheticRecord(frame, order, 8, [](const Vector3f &d) { return Color3f::Constant(1.0f + d.x()); });
        std::fill(r.gradS.begin(), r.gradS.end(), bad);
        const RadianceCache cache = singleRecordCache(r);
        std::vector<float> local(size_t(order * order) * 3), scratch(local.size());
        ShRotationCounters counters;
        const RadianceInterpolation in = cache.interpolate(r.p + 0.1f * frame.s, frame, order, local.data(), scratch.data(), counters);
        REQUIRE(in.records == 1);
        INFO("gradient " << bad << ": first coefficients " << local[0] << ", " << local[1] << ", " << local[2]);
        for (size_t i = 0; i < local.size(); ++i) CHECK(local[i] == Approx(r.lambda[i]).epsilon(1e-6).margin(1e-7)); // its own coefficients
    }
}

TEST_CASE("radiance lookups are rotation-consistent: a record seen from a rotated frame equals the record rotated directly", "[radiance][rotation]") {
    const Scene scene = parseScene(test::gradientScene(true), "gradients.json");
    Accel accel(scene);
    const Emitters emitters(accel);
    const int order = 8;
    const RadianceRecord r = radianceRecordAt(accel, emitters, Point3f(0, 0, 0), Normal3f(0, 1, 0), order, 12);
    const RadianceCache cache = singleRecordCache(r);
    const BrdfShTable table = buildBrdfShTable(*phong(20.0f), order);
    const Vector3f wo = Vector3f(0.3f, 0.8f, -0.4f).normalized();
    // Tangent rotations about n (any angle: the weight only sees the normal) and normals tilted within the weight's tolerance.
    for (float spin : {0.0f, 0.7f, 2.5f, -1.9f})
        for (float tilt : {0.0f, 0.05f, 0.1f}) {
            const Normal3f n = (Eigen::AngleAxisf(tilt, Vector3f(0.6f, 0.0f, 0.8f)) * r.n).normalized();
            const Frame base(n);
            const Frame F(Eigen::AngleAxisf(spin, n) * base.s, Eigen::AngleAxisf(spin, n) * base.t, n);
            uint64_t rotations = 0;
            const Color3f viaCache = cachedOutgoing(cache, table, r.p, F, wo, &rotations), direct = directOutgoing(r, table, F, wo);
            // The record's own frame needs no rotation; any other frame exactly one (of the world-space sum).
            CHECK(rotations == (spin == 0.0f && tilt == 0.0f ? 0u : 1u));
            INFO("spin " << spin << " tilt " << tilt << ": cache " << viaCache.transpose() << ", direct " << direct.transpose());
            REQUIRE(direct.maxCoeff() > 0.0f);
            CHECK((viaCache - direct).abs().maxCoeff() <= 2e-5f * direct.maxCoeff());
        }
}

namespace {

/// Records about the query point p = 0 (normal +z within 6 degrees, radius 1) with random coefficients, l = 0 large
/// enough that no gradient term is ever dropped: `same` of them in the query frame F itself, then `other` in
/// frames tilted and spun away from it, at different positions, all with per-coefficient gradients.
std::vector<RadianceRecord> recordsAround(const Frame &F, int order, int same, int other) {
    PCG32 rng(21, 8);
    const int count = order * order * 3;
    std::vector<RadianceRecord> out;
    for (int k = 0; k < same + other; ++k) {
        RadianceRecord r;
        if (k < same) {
            r.frame = F;
        } else {
            const Vector3f axis(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, 0.0f);
            const Normal3f n = (Eigen::AngleAxisf(0.1f * rng.nextFloat(), axis.normalized()) * F.n).normalized();
            const Frame base(n);
            const Eigen::AngleAxisf spin(6.28f * rng.nextFloat(), n);
            r.frame = Frame(spin * base.s, spin * base.t, n);
        }
        r.n = r.frame.n;
        r.p = Point3f(0.6f * (rng.nextFloat() - 0.5f), 0.6f * (rng.nextFloat() - 0.5f), 0.0f);
        r.order = order;
        r.radius = r.unclampedRadius = r.rMax = 1.0f;
        for (int i = 0; i < count; ++i) {
            r.lambda.push_back(i < 3 ? 2.0f + rng.nextFloat() : 0.6f * (rng.nextFloat() - 0.5f));
            r.gradS.push_back(0.4f * (rng.nextFloat() - 0.5f));
            r.gradT.push_back(0.4f * (rng.nextFloat() - 0.5f));
        }
        out.push_back(r);
    }
    return out;
}

/// Brute force of Krivanek et al. 2005 eq. 11 over every record (no octree): each usable record's coefficients with
/// its gradient term, lambda + ds dL/ds + dt dL/dt, rotated into F by projecting the function they describe onto F's
/// basis with a sphere quadrature exact to band 2 (order - 1) (no SH rotation code), weighted by the cache's weight.
std::vector<double> bruteForceLookup(const RadianceCache &cache, const Point3f &p, const Frame &F, int order) {
    const int n2 = order * order;
    const ShSampleSet q = sphereQuadrature(order + 1, 2 * order + 1);
    std::vector<double> sum(size_t(n2) * 3, 0.0);
    double weightSum = 0.0;
    for (const RadianceRecord &r : cache.records()) {
        const double w = cache.weight(p, F.n, r, cache.settings().lookupSpread);
        if (!(w > 0.0)) continue;
        const double ds = r.frame.s.dot(p - r.p), dt = r.frame.t.dot(p - r.p);
        std::vector<double> x(r.lambda.size());
        for (size_t i = 0; i < x.size(); ++i) x[i] = double(r.lambda[i]) + ds * double(r.gradS[i]) + dt * double(r.gradT[i]);
        REQUIRE((impliedIrradiance(std::vector<float>(x.begin(), x.end()).data(), order) > 0.0f).all()); // no gradient drop
        for (size_t d = 0; d < q.dirs.size(); ++d) {
            const Eigen::Vector3d &wd = q.dirs[d];
            const Eigen::Vector3d inRecord(r.frame.s.cast<double>().dot(wd), r.frame.t.cast<double>().dot(wd), r.frame.n.cast<double>().dot(wd));
            const Eigen::Vector3d inF(F.s.cast<double>().dot(wd), F.t.cast<double>().dot(wd), F.n.cast<double>().dot(wd));
            const std::vector<double> yr = shEvalBasis<double>(order - 1, inRecord), yf = shEvalBasis<double>(order - 1, inF);
            for (int c = 0; c < 3; ++c) {
                double L = 0.0;
                for (int i = 0; i < n2; ++i) L += x[size_t(i) * 3 + c] * yr[size_t(i)];
                for (int j = 0; j < n2; ++j) sum[size_t(j) * 3 + c] += w * q.weights[d] * L * yf[size_t(j)];
            }
        }
        weightSum += w;
    }
    for (double &v : sum) v /= weightSum;
    return sum;
}

} // namespace

TEST_CASE("radiance lookups summing many records in many frames, with gradients, equal a brute-force sum rotated by projection", "[radiance][rotation][interpolation]") {
    // Krivanek et al. 2005 eq. 11 (docs/algorithms.md §2.4): the sum in F itself while every record has F, in world
    // space from the first that does not (the local part so far rotated there), rotated once into F at the end.
    const int order = 5;
    const Frame F(Vector3f(1, 0, 0), Vector3f(0, 1, 0), Vector3f(0, 0, 1));
    const Point3f p(0.05f, -0.03f, 0.0f);
    const struct {
        int same, other;
        uint64_t rotations; // 0: all in F; 1: none in F (world sum, one rotation); 2: F's records first, then the switch
    } cases[] = {{4, 0, 0}, {0, 8, 1}, {3, 8, 2}};
    for (const auto &c : cases) {
        RadianceCache cache(Eigen::AlignedBox3f(Point3f(-10, -10, -10), Point3f(10, 10, 10)), CacheSettings());
        for (const RadianceRecord &r : recordsAround(F, order, c.same, c.other)) cache.insert(r, false);
        std::vector<float> local(size_t(order * order) * 3), scratch(local.size());
        ShRotationCounters counters;
        const RadianceInterpolation in = cache.interpolate(p, F, order, local.data(), scratch.data(), counters);
        const std::vector<double> brute = bruteForceLookup(cache, p, F, order);
        double worst = 0.0, scale = 0.0;
        for (size_t i = 0; i < brute.size(); ++i) {
            worst = std::max(worst, std::abs(double(local[i]) - brute[i]));
            scale = std::max(scale, std::abs(brute[i]));
        }
        INFO(c.same << " records in F, " << c.other << " in other frames: " << in.records << " used, " << counters.rotations
                    << " rotations; worst coefficient difference " << worst << " of " << scale);
        CHECK(in.records == c.same + c.other);
        CHECK(counters.rotations == c.rotations);
        CHECK(worst <= 2e-5 * scale);
    }
}

namespace {

/// ||L - P_n L|| for L = 1 on the upper hemisphere and 0 below (a record's white environment): by Parseval
/// ||L||^2 = 2 pi less the energy of bands l < n, whose only coefficients are c_l0 = 2 pi int_0^1 Y_l0(mu) d mu
/// (Gauss-Legendre on [0, 1], exact for the polynomial Y_l0).
double hemisphereResidual(int order) {
    std::vector<double> x, w;
    gaussLegendre(order, x, w);
    std::vector<double> c(size_t(order), 0.0);
    for (size_t i = 0; i < x.size(); ++i) {
        const double mu = 0.5 * (x[i] + 1.0);
        const std::vector<double> y = shEvalBasis<double>(order - 1, Eigen::Vector3d(std::sqrt(1.0 - mu * mu), 0.0, mu));
        for (int l = 0; l < order; ++l) c[size_t(l)] += 2.0 * M_PI * 0.5 * w[i] * y[size_t(shIndex(l, 0))];
    }
    double energy = 0.0;
    for (double v : c) energy += v * v;
    return std::sqrt(2.0 * M_PI - energy);
}

} // namespace

TEST_CASE("radiance records in a uniform white environment give each BRDF's directional albedo within the band-limit bound", "[radiance][furnace]") {
    const int order = 10;
    const Frame frame(Vector3f(0.2f, -0.3f, 0.9f).normalized());
    const RadianceRecord r = syntheticRecord(frame, order, 64, [](const Vector3f &) { return Color3f(1.0f, 1.0f, 1.0f); });
    const RadianceCache cache = singleRecordCache(r);
    const double residual = hemisphereResidual(order);
    for (const std::shared_ptr<Bsdf> &bsdf : {std::shared_ptr<Bsdf>(std::make_shared<Diffuse>(Color3f(0.8f, 0.5f, 0.2f))), phong(4.0f), phong(12.0f), ggx(0.5f)}) {
        const BrdfShTable table = buildBrdfShTable(*bsdf, order);
        for (double thetaDeg : {0.0, 30.0, 60.0, 80.0}) {
            const double t = thetaDeg * M_PI / 180.0;
            const Vector3f woLocal(float(std::sin(t)), 0.0f, float(std::cos(t)));
            // The albedo by brute-force quadrature of eval (independent of the SH tables).
            Eigen::Array3d albedo = Eigen::Array3d::Zero(), normG2 = Eigen::Array3d::Zero();
            const int nt = 400, np = 800;
            for (int i = 0; i < nt; ++i)
                for (int k = 0; k < np; ++k) {
                    const double th = (i + 0.5) * 0.5 * M_PI / nt, ph = (k + 0.5) * 2.0 * M_PI / np;
                    const Vector3f wi(float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)), float(std::cos(th)));
                    const Eigen::Array3d g = bsdf->eval(wi, woLocal).cast<double>() * std::cos(th), dw = Eigen::Array3d::Constant(std::sin(th) * (0.5 * M_PI / nt) * (2.0 * M_PI / np));
                    albedo += g * dw;
                    normG2 += g * g * dw;
                }
            const Color3f L = cachedOutgoing(cache, table, r.p, frame, frame.toWorld(woLocal));
            // |sum lambda f - int L g| <= ||L - P_n L|| ||g - P_n g|| = ||L - P_n L|| e_n ||g|| (docs/algorithms.md §2.6).
            const Eigen::Array3d e = bandLimitError(table, order, t);
            for (int c = 0; c < 3; ++c) {
                const double truncation = residual * e[c] * std::sqrt(normG2[c]), bound = truncation + 2e-3; // + the strata's quadrature error
                INFO("theta_o " << thetaDeg << " channel " << c << ": L_o " << L[c] << ", albedo " << albedo[c] << ", bound " << bound << " (||L - P_n L|| "
                                << residual << " of ||L|| " << std::sqrt(2.0 * M_PI) << ")");
                CHECK(std::abs(L[c] - albedo[c]) <= bound);
                CHECK(bound < albedo[c]); // below the value it bounds: a lookup that returned 0 would fail
            }
        }
    }
}

TEST_CASE("a radiance record reproduces brute-force integration of its own gather rays with the BRDF within the band-limit bound", "[radiance][bandlimit]") {
    const Scene scene = parseScene(test::gradientScene(true), "gradients.json");
    Accel accel(scene);
    const Emitters emitters(accel);
    const int order = 10;
    GatherSettings g;
    g.hemisphere = 24;
    g.pathTracing.bounces = 0;
    const ShBorderTable borders = makeShBorderTable(radianceStrata(g, order), order);
    const Frame frame(Normal3f(0, 1, 0));
    const RecordPlacement at{Point3f(0.1f, 0, 0.1f), frame.n, frame.n, 1e-3f};
    HemisphereStrata h(borders.layout.M, borders.layout.N, StrataKind::UniformSolidAngle);
    PCG32 rng(3, 4);
    RayCounters rays;
    gatherStrata({accel, emitters, g}, at, frame, h, rng, rays);
    const RadianceRecord r = radianceRecordFromStrata(h, borders, frame, at, g, sceneExtent(accel));
    const RadianceCache cache = singleRecordCache(r);
    const double w = 2.0 * M_PI / double(h.M * h.N);
    // ||L - P_n L|| on the strata: the gathered radiance less the record's own band-limited reconstruction there.
    Eigen::Array3d residual2 = Eigen::Array3d::Zero(), normL2 = Eigen::Array3d::Zero();
    for (size_t i = 0; i < h.dirs.size(); ++i) {
        const std::vector<double> y = shEvalBasis<double>(order - 1, h.dirs[i].cast<double>());
        for (int c = 0; c < 3; ++c) {
            double reconstructed = 0.0;
            for (int k = 0; k < order * order; ++k) reconstructed += double(r.lambda[size_t(k) * 3 + c]) * y[size_t(k)];
            residual2[c] += w * (double(h.radiance[i][c]) - reconstructed) * (double(h.radiance[i][c]) - reconstructed);
            normL2[c] += w * double(h.radiance[i][c]) * double(h.radiance[i][c]);
        }
    }
    for (const std::shared_ptr<Bsdf> &bsdf : {phong(8.0f), phong(20.0f), ggx(0.3f)}) {
        const BrdfShTable table = buildBrdfShTable(*bsdf, order);
        for (double thetaDeg : {0.0, 35.0, 70.0})
            for (double phiDeg : {0.0, 120.0}) {
                const double t = thetaDeg * M_PI / 180.0, ph = phiDeg * M_PI / 180.0;
                const Vector3f woLocal(float(std::sin(t) * std::cos(ph)), float(std::sin(t) * std::sin(ph)), float(std::cos(t)));
                Eigen::Array3d brute = Eigen::Array3d::Zero(), normG2 = Eigen::Array3d::Zero();
                for (size_t i = 0; i < h.dirs.size(); ++i) {
                    const Eigen::Array3d L = h.radiance[i].cast<double>(), gi = bsdf->eval(h.dirs[i], woLocal).cast<double>() * double(h.dirs[i].z());
                    brute += w * L * gi;
                    normG2 += w * gi * gi;
                }
                const Color3f sh = cachedOutgoing(cache, table, r.p, frame, frame.toWorld(woLocal));
                const Eigen::Array3d e = bandLimitError(table, order, t);
                for (int c = 0; c < 3; ++c) {
                    // Cauchy-Schwarz on the strata: |sum w (L - P_n L)(P_n g - g)| <= ||L - P_n L|| ||g - P_n g|| ~ ||L - P_n L|| e_n ||g||.
                    const double bound = std::sqrt(residual2[c]) * e[c] * std::sqrt(normG2[c]) * 1.1 + 1e-4 * brute[c];
                    INFO("theta_o " << thetaDeg << " phi_o " << phiDeg << " channel " << c << ": SH " << sh[c] << ", brute force " << brute[c] << ", bound "
                                    << bound << " (e_n " << e[c] << ", ||L - P_n L|| " << std::sqrt(residual2[c]) << " of ||L|| " << std::sqrt(normL2[c]) << ")");
                    CHECK(std::abs(double(sh[c]) - brute[c]) <= bound);
                    CHECK(bound < brute[c]); // below the value it bounds: a lookup that returned 0 would fail
                }
            }
    }
}

namespace {

/// A glossy floor under a small diffuse patch lit by a point light just below it: the records on the floor
/// see one tiny, very bright source, which rings in SH where the order is too low for the floor's lobe.
std::string brightPatchScene() {
    return R"({"camera": {"keys": [{"eye": [0, 1.2, 2.5], "target": [0, 0, 0]}]},
      "materials": {"floor": {"type": "phong", "diffuse": [0.1, 0.1, 0.1], "specular": [0.6, 0.6, 0.6], "exponent": 60},
                    "patch": {"type": "diffuse", "albedo": [0.9, 0.9, 0.9]}},
      "objects": [
        {"name": "floor", "quad": {"origin": [-3, 0, 3], "edge_u": [6, 0, 0], "edge_v": [0, 0, -6]}, "material": "floor"},
        {"name": "patch", "quad": {"origin": [-0.04, 0.6, 0.04], "edge_u": [0.08, 0, 0], "edge_v": [0, 0, -0.08]}, "material": "patch"}],
      "lights": [{"type": "point", "position": [0, 0.55, 0], "intensity": [2000, 2000, 2000]}]})";
}

} // namespace

TEST_CASE("a bright, small source seen by a glossy record: the SH reconstruction rings negative and the lookup clamps it", "[radiance][ringing]") {
    const Scene scene = parseScene(brightPatchScene(), "bright.json");
    Accel accel(scene);
    const Emitters emitters(accel);
    const int order = 6; // too low for the floor's Phong 60 lobe (checked below), as --sh-order-policy fixed allows
    REQUIRE(worstBandLimitErrors(*phong(60.0f), order, 60.0).back() > 0.05);
    const RadianceRecord r = radianceRecordAt(accel, emitters, Point3f(0.3f, 0, 0), Normal3f(0, 1, 0), order, 12);
    const RadianceCache cache = singleRecordCache(r);
    const BrdfShTable table = buildBrdfShTable(*phong(60.0f), order);
    double mostNegative = 0.0;
    for (int i = 0; i < 12; ++i)
        for (int k = 0; k < 24; ++k) {
            const double t = (i + 0.5) * 0.5 * M_PI / 12, ph = k * 2.0 * M_PI / 24;
            const Vector3f wo = r.frame.toWorld(Vector3f(float(std::sin(t) * std::cos(ph)), float(std::sin(t) * std::sin(ph)), float(std::cos(t))));
            mostNegative = std::min(mostNegative, directOutgoingUnclamped(r, table, r.frame, wo).minCoeff());
            const Color3f L = cachedOutgoing(cache, table, r.p, r.frame, wo);
            CHECK(isFinite(L));
            CHECK(L.minCoeff() >= 0.0f);
        }
    INFO("most negative unclamped L_o " << mostNegative);
    CHECK(mostNegative < 0.0); // the case is hard: without the clamp the image would go negative
    // The whole pipeline: radiance mode gives finite, non-negative pixels and no invalid samples.
    CacheModeSettings cs;
    cs.plan.maxOrder = order;
    cs.plan.policy = ShOrderPolicy::Fixed;
    const FrameResult f = test::renderCacheMode(scene, true, 0, test::smallSettings(32, 32, 2, 2), cs);
    CHECK(f.invalidSamples == 0);
    for (const Color3f &c : f.image.pixels) {
        CHECK(isFinite(c));
        CHECK(c.minCoeff() >= 0.0f);
    }
}

TEST_CASE("radiance mode: the shading plan follows the cache plan, and records take the highest order", "[radiance][plan]") {
    const Scene s = parseScene(R"({"camera": {"keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
      "materials": {"matte": {"type": "diffuse"}, "broad": {"type": "phong", "diffuse": [0.3, 0.3, 0.3], "specular": [0.3, 0.3, 0.3], "exponent": 2},
                    "medium": {"type": "phong", "diffuse": [0.3, 0.3, 0.3], "specular": [0.3, 0.3, 0.3], "exponent": 8},
                    "mirror": {"type": "ggx", "diffuse": [0.2, 0.2, 0.2], "specular": [0.9, 0.9, 0.9], "alpha": 0.01},
                    "metal": {"type": "ggx", "diffuse": [0, 0, 0], "specular": [0.9, 0.9, 0.9], "alpha": 0.01}},
      "objects": [{"name": "a", "sphere": {"radius": 1}, "material": "matte"}, {"name": "b", "sphere": {"radius": 1}, "material": "broad"},
                  {"name": "c", "sphere": {"radius": 1}, "material": "medium"}, {"name": "d", "sphere": {"radius": 1}, "material": "mirror"},
                  {"name": "e", "sphere": {"radius": 1}, "material": "metal"}]})",
                               "plan.json");
    PlanSettings settings;
    settings.policy = ShOrderPolicy::Lowest; // the lowest policy under test
    settings.maxOrder = 10;
    const std::vector<MaterialPlan> plan = planMaterials(s, settings);
    GatherSettings g;
    const ShadingPlan sp = radianceShadingPlan(s, plan, g);
    int highest = 0;
    for (const MaterialPlan &p : plan) {
        INFO(p.material);
        CHECK(sp.kind[size_t(p.materialIndex)] == p.kind);
        CHECK(s.materials[size_t(p.materialIndex)].name == p.material);
        // Each radiance material's BRDF table has its own (lowest adequate) order; the others have none.
        CHECK(sp.tables[size_t(p.materialIndex)].order == (p.kind == CacheKind::Radiance ? p.order : 0));
        if (p.kind == CacheKind::Radiance) highest = std::max(highest, p.order);
    }
    CHECK(highest > 0);
    CHECK(sp.radianceOrder == highest);
    CHECK(radianceRecordOrder(plan) == highest);
    CHECK(sp.borders.order == highest);
    CHECK(sp.borders.layout.M >= highest);
    // Diffuse mode: irradiance everywhere, no SH.
    const ShadingPlan d = diffuseShadingPlan(s);
    CHECK_FALSE(d.any(CacheKind::Radiance));
    CHECK_FALSE(d.any(CacheKind::Sampled));
    CHECK(d.radianceOrder == 0);
    // Sampled materials: the mirror has a diffuse term (irradiance records), the metal none; neither gets radiance records.
    CHECK(sp.any(CacheKind::Sampled));
}

TEST_CASE("radiance lookups toward a direction below the shading hemisphere reflect nothing, as eval", "[radiance][grazing]") {
    // With smooth normals the view can fall below the shading normal's hemisphere (wo.n_s < 0); every BRDF is 0 there
    // (docs/algorithms.md §7), so the reflected radiance is 0 whatever the incoming light.
    const int order = 8;
    const Frame frame(Vector3f(0.2f, -0.3f, 0.9f).normalized());
    const RadianceRecord r = syntheticRecord(frame, order, 32, [](const Vector3f &) { return Color3f(1.0f, 1.0f, 1.0f); });
    const RadianceCache cache = singleRecordCache(r);
    for (const std::shared_ptr<Bsdf> &bsdf : {phong(12.0f), ggx(0.3f)}) {
        const BrdfShTable table = buildBrdfShTable(*bsdf, order);
        for (double deg : {90.5, 95.0, 100.0, 120.0, 150.0, 180.0}) {
            const double t = deg * M_PI / 180.0;
            const Vector3f woLocal(float(std::sin(t)), 0.0f, float(std::cos(t)));
            REQUIRE((bsdf->eval(Vector3f(0.3f, 0.1f, 0.95f).normalized(), woLocal) == 0.0f).all());
            const Color3f L = cachedOutgoing(cache, table, r.p, frame, frame.toWorld(woLocal));
            INFO("theta_o " << deg << " deg: L_o " << L.transpose());
            CHECK((L == 0.0f).all());
        }
    }
}

namespace {

/// OBJ text of a UV sphere of lon x lat facets about c (no vertex normals), every triangle facing outward.
std::string lowPolySphereObj(int lon, int lat, const Point3f &c, float radius) {
    std::vector<Point3f> v;
    for (int i = 0; i <= lat; ++i)
        for (int j = 0; j < (i == 0 || i == lat ? 1 : lon); ++j) {
            const double theta = M_PI * i / lat, phi = 2 * M_PI * j / lon;
            v.push_back(c + radius * Vector3f(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)), float(std::sin(theta) * std::sin(phi))));
        }
    std::ostringstream obj;
    for (const Point3f &p : v) obj << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    const auto at = [&](int i, int j) { return i == 0 ? 0 : i == lat ? int(v.size()) - 1 : 1 + (i - 1) * lon + (j % lon); };
    const auto triangle = [&](int a, int b, int d) {
        if (a == b || b == d || a == d) return;
        const Vector3f n = (v[size_t(b)] - v[size_t(a)]).cross(v[size_t(d)] - v[size_t(a)]);
        if (n.dot(v[size_t(a)] + v[size_t(b)] + v[size_t(d)] - 3 * c) < 0) std::swap(b, d);
        obj << "f " << a + 1 << " " << b + 1 << " " << d + 1 << "\n";
    };
    for (int i = 0; i < lat; ++i)
        for (int j = 0; j < lon; ++j) {
            triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    return obj.str();
}

/// A glossy (GGX) coarse sphere mesh with smooth normals on a diffuse floor before a red wall, lit by a point light.
Scene grazingSphereScene(const std::string &objPath) {
    return parseScene(R"({"camera": {"resolution": [48, 48], "fov": 24, "keys": [{"eye": [0.3, 0.7, 3.2], "target": [0, 0.45, 0]}]},
      "materials": {"wall": {"type": "diffuse", "albedo": [0.7, 0.7, 0.7]}, "red": {"type": "diffuse", "albedo": [0.7, 0.2, 0.2]},
                    "glossy": {"type": "ggx", "diffuse": [0.1, 0.1, 0.1], "specular": [0.8, 0.8, 0.8], "alpha": 0.3}},
      "objects": [
        {"name": "floor", "quad": {"origin": [-2, 0, 2], "edge_u": [4, 0, 0], "edge_v": [0, 0, -4]}, "material": "wall"},
        {"name": "back", "quad": {"origin": [-2, 0, -1.5], "edge_u": [4, 0, 0], "edge_v": [0, 3, 0]}, "material": "red"},
        {"name": "sphere", "mesh": ")" + objPath + R"(", "material": "glossy", "smooth": true, "keys": [{"frame": 0, "rotate": [0, 1, 0, 20]}]}],
      "lights": [{"type": "point", "position": [0.8, 2.0, 1.5], "intensity": [6, 6, 6]}]})",
                      "grazing.json");
}

/// The pixels whose centre's camera ray sees a surface from below its shading hemisphere (wo.n_s < 0).
size_t pixelsSeenFromBelow(const Scene &scene, const RenderSettings &rs) {
    Accel accel(scene);
    accel.setFrame(0.0f);
    const Camera camera = frameCamera(scene, 0, rs);
    size_t below = 0;
    for (int y = 0; y < rs.height; ++y)
        for (int x = 0; x < rs.width; ++x) {
            const Ray ray = camera.generateRay(float(x) + 0.5f, float(y) + 0.5f);
            Hit hit;
            below += accel.intersect(ray, hit) && makeShadingPoint(scene, hit, -ray.d).frame.n.dot(-ray.d) < 0.0f ? 1 : 0;
        }
    return below;
}

/// Per-pixel luminance mean and (unbiased) variance of K pt renders with seeds 1..K.
struct PixelStatistics {
    std::vector<double> mean, var;
};
PixelStatistics ptStatistics(const Scene &scene, const RenderSettings &rs, int K) {
    const size_t n = size_t(rs.width) * size_t(rs.height);
    PixelStatistics s{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
    std::vector<Image> renders;
    for (int k = 1; k <= K; ++k) renders.push_back(test::renderPt(scene, test::smallSettings(rs.width, rs.height, rs.spp, rs.pt.bounces, uint64_t(k))));
    for (const Image &im : renders)
        for (size_t i = 0; i < n; ++i) s.mean[i] += luminance(im.pixels[i]) / K;
    for (const Image &im : renders)
        for (size_t i = 0; i < n; ++i) s.var[i] += std::pow(luminance(im.pixels[i]) - s.mean[i], 2) / (K - 1);
    return s;
}

} // namespace

TEST_CASE("radiance mode on a smooth-normal sphere mesh at grazing view is nowhere brighter than pt beyond its noise", "[radiance][grazing]") {
    // With smooth normals on a coarse mesh the view falls below the shading hemisphere near the silhouette (here at 75 of
    // the sphere's 839 pixel centres): pt (eval) reflects nothing there, and neither must the radiance lookup
    // (docs/algorithms.md §2.3).
    test::TempDir dir;
    const Scene scene = grazingSphereScene(test::writeFile(dir.file("sphere.obj"), lowPolySphereObj(4, 4, Point3f(0, 0.5f, 0), 0.5f)));
    const RenderSettings rs = test::smallSettings(48, 48, 16, 3);
    const size_t below = pixelsSeenFromBelow(scene, rs);
    INFO(below << " pixel centres see the sphere from below the shading hemisphere");
    REQUIRE(below >= 50);
    const int K = 16;
    const PixelStatistics pt = ptStatistics(scene, rs, K);
    const Image rad = test::renderCacheMode(scene, true, 0, rs).image;
    size_t brighter = 0, worst = 0;
    double worstOver = -1e30;
    for (size_t i = 0; i < rad.pixels.size(); ++i) {
        // Noise: rad - mean has variance var(rad) + var(pt)/K, and rad's noise (sub-pixel jitter over the same deterministic
        // direct light, plus a cached indirect term) is at most one pt render's: sd <= sqrt(1 + 1/K) sd(pt); 6 sd, with sd
        // estimated from 16 renders (t with 15 degrees of freedom: P(t > 6) ~ 1e-5 a pixel). Bias: the cache's interpolation
        // error is not noise; 10% of pt (measured after the fix: at most 2.5% where pt's noise is below 2%).
        const double excess = luminance(rad.pixels[i]) - pt.mean[i], bound = 6.0 * std::sqrt(pt.var[i] * (1.0 + 1.0 / K)) + 0.1 * pt.mean[i];
        if (excess - bound > worstOver) std::tie(worstOver, worst) = std::make_pair(excess - bound, i);
        brighter += excess > bound ? 1 : 0;
    }
    INFO(brighter << " pixels brighter than pt beyond the bound; the worst, pixel " << worst << ": " << luminance(rad.pixels[worst]) << " against pt "
                  << pt.mean[worst] << ", " << worstOver << " over the bound");
    CHECK(brighter == 0);
}

TEST_CASE("radiance mode is bit-identical with 1 and 2 threads", "[radiance][determinism]") {
    const Scene scene = loadScene(test::sourcePath("scenes/glossy-spheres.json"));
    const RenderSettings rs = test::smallSettings(40, 40, 2, 2);
    CacheFrameStats stats;
    const FrameResult one = test::renderCacheMode(scene, true, 0, rs, CacheModeSettings(), 1);
    const FrameResult two = test::renderCacheMode(scene, true, 0, rs, CacheModeSettings(), 2, nullptr, &stats);
    CHECK(stats.radianceRecordsCreated > 0);
    CHECK(stats.lookups.samplesRadiance > 0);
    REQUIRE(one.image.pixels.size() == two.image.pixels.size());
    size_t differing = 0;
    for (size_t i = 0; i < one.image.pixels.size(); ++i) differing += (one.image.pixels[i] != two.image.pixels[i]).any() ? 1 : 0;
    CHECK(differing == 0);
}

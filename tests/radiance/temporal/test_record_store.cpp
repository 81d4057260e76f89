// The records of a temporal sequence (radiance/temporal/record_store.h): what a frame shades from a record over
// its life (valueAt) against a brute-force reconstruction of each value's linear path, on both record kinds and
// on records riding a moving object; replacements with a non-finite value and records at the camera's eye; the
// dark floor of the lifespans with a non-finite record among those born.
#include "radiance/temporal/record_store.h"
#include "tests/support/gradient_scene.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace trc;

namespace {

/// A record's values on a linear path in its object's space: value(T) = a + T b for every value it holds.
struct LinearPath {
    Color3f Ea = Color3f(1.0f, 2.0f, 0.5f), Eb = Color3f(0.05f, -0.1f, 0.02f);
    Eigen::Matrix3f rotA, rotB, transA, transB;     ///< irradiance gradients (object space)
    std::vector<float> lambdaA, lambdaB, gSA, gSB, gTA, gTB; ///< radiance coefficients and their gradients, order 3
    Point3f x = Point3f(0.3f, -0.2f, 0.5f);         ///< the point (object space), its normal and tangent
    Vector3f n = Vector3f(0.0f, 0.6f, 0.8f), s = Vector3f(1.0f, 0.0f, 0.0f);
    float radius = 0.25f;

    LinearPath() {
        PCG32 rng(11, 5);
        auto fill = [&](Eigen::Matrix3f &m) { m = m.NullaryExpr([&](Eigen::Index, Eigen::Index) { return rng.nextFloat() - 0.5f; }); };
        fill(rotA), fill(rotB), fill(transA), fill(transB);
        for (std::vector<float> *v : {&lambdaA, &lambdaB, &gSA, &gSB, &gTA, &gTB})
            for (int i = 0; i < 27; ++i) v->push_back(rng.nextFloat() - 0.5f);
    }
};

/// The path's values at time T (double, computed coefficient by coefficient).
double at(float a, float b, double T) { return double(a) + T * double(b); }

/// The record of the path at time T placed by the object's pose P (world = P.point(object)); a gradient with respect
/// to position is a covector: under x' = s R x + t it becomes R g / s, one with respect to rotation R g.
IrradianceRecord irradianceAt(const LinearPath &l, double T, const Similarity &P) {
    IrradianceRecord r;
    const Eigen::Matrix3d R = P.rotation.toRotationMatrix().cast<double>();
    r.p = P.point(l.x);
    r.n = (R * l.n.cast<double>()).cast<float>();
    r.radius = r.unclampedRadius = r.rMax = l.radius * P.scale;
    for (int c = 0; c < 3; ++c) r.E[c] = float(at(l.Ea[c], l.Eb[c], T));
    Eigen::Matrix3d rot, trans;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) rot(i, j) = at(l.rotA(i, j), l.rotB(i, j), T), trans(i, j) = at(l.transA(i, j), l.transB(i, j), T);
    r.rotationalGradient = (R * rot).cast<float>();
    r.translationalGradient = (R * trans / double(P.scale)).cast<float>();
    return r;
}

/// The same for a radiance record: the coefficients live in the record's frame (they do not rotate with it), the
/// frame rotates, and the gradients per unit length scale by 1/s.
RadianceRecord radianceAt(const LinearPath &l, double T, const Similarity &P) {
    RadianceRecord r;
    const Eigen::Matrix3d R = P.rotation.toRotationMatrix().cast<double>();
    const Vector3f n = (R * l.n.cast<double>()).cast<float>(), s = (R * l.s.cast<double>()).cast<float>();
    r.p = P.point(l.x);
    r.frame = Frame(s, n.cross(s), n);
    r.n = n;
    r.order = 3;
    r.radius = r.unclampedRadius = r.rMax = l.radius * P.scale;
    for (size_t i = 0; i < l.lambdaA.size(); ++i) {
        r.lambda.push_back(float(at(l.lambdaA[i], l.lambdaB[i], T)));
        r.gradS.push_back(float(at(l.gSA[i], l.gSB[i], T) / double(P.scale)));
        r.gradT.push_back(float(at(l.gTA[i], l.gTB[i], T) / double(P.scale)));
    }
    return r;
}

IrradianceRecord recordAt(const LinearPath &l, double T, const Similarity &P, const IrradianceRecord *) { return irradianceAt(l, T, P); }
RadianceRecord recordAt(const LinearPath &l, double T, const Similarity &P, const RadianceRecord *) { return radianceAt(l, T, P); }

bool close(float a, float b) { return std::abs(a - b) <= 2e-5f * (1.0f + std::abs(b)); }
bool close(const Eigen::MatrixXf &a, const Eigen::MatrixXf &b) { return ((a - b).array().abs() <= 2e-5f * (1.0f + b.array().abs())).all(); }

/// Every value and the geometry of a shaded record against the brute-force one.
bool same(const IrradianceRecord &a, const IrradianceRecord &b) {
    return close(a.p, b.p) && close(a.n, b.n) && close(a.radius, b.radius) && close(a.E.matrix(), b.E.matrix()) &&
           close(a.rotationalGradient, b.rotationalGradient) && close(a.translationalGradient, b.translationalGradient);
}
bool same(const RadianceRecord &a, const RadianceRecord &b) {
    bool ok = close(a.p, b.p) && close(a.frame.s, b.frame.s) && close(a.frame.t, b.frame.t) && close(a.frame.n, b.frame.n) && close(a.radius, b.radius);
    for (size_t i = 0; i < b.lambda.size(); ++i) ok = ok && close(a.lambda[i], b.lambda[i]) && close(a.gradS[i], b.gradS[i]) && close(a.gradT[i], b.gradT[i]);
    return ok;
}

/// A scene of one object, static or moving (translation, rotation about a tilted axis and scale over frames 0..10).
Scene oneObject(bool moves) {
    Scene scene;
    scene.objects.resize(1);
    if (moves) {
        Similarity end;
        end.translate = Vector3f(1.0f, 2.0f, -0.5f);
        end.rotation = Quaternionf(Eigen::AngleAxisf(1.2f, Vector3f(0.3f, 1.0f, 0.2f).normalized()));
        end.scale = 2.0f;
        scene.objects[0].track.keys = {TransformKey{0.0f, Similarity()}, TransformKey{10.0f, end}};
    }
    return scene;
}

/// R0 born at t0 = 2 with n = 4 and its successor R1 born at 6 (n = 3), both on the path, placed as the object
/// stood at their birth; R0's estimate is the path at t0 + 1 at R0's birth pose (what reprojection predicts).
template <class R> Store<R> chain(const Scene &scene, const LinearPath &l) {
    Store<R> store;
    const bool moves = scene.objects[0].track.animated();
    for (int t0 : {2, 6}) {
        Persistent<R> p;
        p.moves = moves;
        p.bornPose = scene.objects[0].track.eval(float(t0));
        p.t0 = t0;
        p.n = t0 == 2 ? 4 : 3;
        p.born = recordAt(l, t0, p.bornPose, (const R *)nullptr);
        p.at = RecordPlacement{p.born.p, p.born.n, p.born.n, 1e-3f, 0};
        p.estimate = recordAt(l, t0 + 1, p.bornPose, (const R *)nullptr);
        store.add(std::move(p));
    }
    store.records[0].successor = 1;
    return store;
}

template <class R> void checkValueAt() {
    const LinearPath l;
    for (bool moves : {false, true}) {
        const Scene scene = oneObject(moves);
        const Store<R> store = chain<R>(scene, l);
        const Persistent<R> &r0 = store.records[0], &r1 = store.records[1];
        for (int t = 2; t <= 6; ++t) {
            const Similarity pose = scene.objects[0].track.eval(float(t));
            INFO((moves ? "moving" : "static") << " object, frame " << t);
            // Lifespan: the born values, carried to frame t's pose.
            CHECK(same(store.valueAt(scene, r0, t, TemporalMode::Lifespan), recordAt(l, 2, pose, (const R *)nullptr)));
            // Extrapolated and interpolated: a light linear in t is reproduced exactly at every frame of R0's life
            // (s = t - t0 toward the estimate, s = (t - t0)/n toward the successor moved into R0's pose).
            const R expect = recordAt(l, t, pose, (const R *)nullptr);
            CHECK(same(store.valueAt(scene, r0, t, TemporalMode::Extrapolated), expect));
            CHECK(same(store.valueAt(scene, r0, t, TemporalMode::Interpolated), expect));
        }
        // Continuity at t0 + n = 6: R0's value there is the value R1 is born with (placed at frame 6), and R1,
        // which has no successor, keeps it in interpolated mode.
        const R r1At6 = store.valueAt(scene, r1, 6, TemporalMode::Interpolated);
        CHECK(same(store.valueAt(scene, r0, 6, TemporalMode::Interpolated), r1At6));
        CHECK(same(r1At6, r1.born));
        CHECK(same(store.valueAt(scene, r1, 8, TemporalMode::Interpolated), recordAt(l, 6, scene.objects[0].track.eval(8.0f), (const R *)nullptr)));
    }
}

/// A small scene with the camera somewhere, its frame-t step context and what that needs.
struct Step {
    Scene scene;
    Accel accel;
    Emitters emitters;
    Camera camera;
    ShadingPlan plan;
    TemporalJob job;
    Step(Scene s, const CameraKey &eye, int frame)
        : scene(std::move(s)), accel(scene), emitters((accel.setFrame(float(frame)), accel)), camera(Camera::lookAt(eye, 60.0f, 16, 16)),
          plan(diffuseShadingPlan(scene)) {
        job.render = test::smallSettings(16, 16, 1, 2);
        job.cache.gather.pathTracing.bounces = 1;
        job.cache.gather.hemisphere = 4;
        job.mode = TemporalMode::Lifespan;
    }
    StepContext at(int frame) const { return {accel, emitters, camera, plan, job, frame}; }
};

/// One irradiance record on the floor of test::gradientScene at p, born at frame 0 with lifespan 1.
Store<IrradianceRecord> oneRecordAt(const Point3f &p) {
    Store<IrradianceRecord> store;
    Persistent<IrradianceRecord> r;
    r.born.p = p;
    r.born.n = Normal3f(0, 1, 0);
    r.born.radius = r.born.unclampedRadius = r.born.rMax = 0.5f;
    r.born.E = Color3f::Constant(1.0f);
    r.at = RecordPlacement{p, r.born.n, r.born.n, 1e-3f, 0};
    r.t0 = 0;
    r.n = 1;
    store.add(std::move(r));
    return store;
}

} // namespace

TEST_CASE("valueAt: irradiance records shade a light linear in t exactly over their life, static and on a moving object", "[temporal][valueAt]") {
    checkValueAt<IrradianceRecord>();
}

TEST_CASE("valueAt: radiance records shade every coefficient's linear path exactly over their life, static and on a moving object", "[temporal][valueAt]") {
    checkValueAt<RadianceRecord>();
}

TEST_CASE("valueAt: a record shrunk by neighbour clamping at frame 4 has its birth radii before 4 and the new ones from 4 on, in every mode", "[temporal][valueAt][radii]") {
    // docs/algorithms.md §1.6: pass 2 of interpolated shades frame 3 after pass 1 has clamped the record at frame 4.
    const LinearPath l;
    for (bool moves : {false, true}) {
        const Scene scene = oneObject(moves);
        Store<IrradianceRecord> store = chain<IrradianceRecord>(scene, l);
        Persistent<IrradianceRecord> &r0 = store.records[0];
        const float born = r0.born.radius, bornUnclamped = r0.born.unclampedRadius;
        r0.setRadii(4, 0.1f, 0.2f);
        r0.setRadii(4, 0.1f, 0.2f); // the same again: no second entry
        CHECK(r0.narrowed.size() == 1);
        for (TemporalMode mode : {TemporalMode::Lifespan, TemporalMode::Extrapolated, TemporalMode::Interpolated})
            for (int t = 2; t <= 5; ++t) {
                const float scale = scene.objects[0].track.eval(float(t)).scale / r0.bornPose.scale;
                const IrradianceRecord v = store.valueAt(scene, r0, t, mode);
                INFO((moves ? "moving, " : "static, ") << temporalModeNames().name(mode) << ", frame " << t << ": radius " << v.radius << ", unclamped "
                                                       << v.unclampedRadius);
                CHECK(close(v.radius, (t < 4 ? born : 0.1f) * scale));
                CHECK(close(v.unclampedRadius, (t < 4 ? bornUnclamped : 0.2f) * scale));
            }
    }
}

TEST_CASE("a replacement gathered with a NaN or Inf light is rejected and counted: the old record's life ends without a successor", "[temporal][nan]") {
    const CameraKey view{0.0f, Point3f(0, 3, 3), Point3f(0, 0, 0), Vector3f(0, 1, 0)};
    for (float bad : {1.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        Scene scene = parseScene(test::gradientScene(false), "gradients.json");
        scene.lights[0].intensity = Color3f::Constant(bad);
        const Step step(std::move(scene), view, 1);
        Store<IrradianceRecord> store = oneRecordAt(Point3f(0.1f, 0, 0.2f));
        TemporalFrameStats stats;
        store.expire(step.at(1), stats);
        INFO("light intensity " << bad << ": replaced " << stats.replaced << ", rejected " << stats.cache.rejectedRecords);
        CHECK(stats.expired == 1);
        CHECK(stats.replaced == (std::isfinite(bad) ? 1u : 0u));
        CHECK(stats.cache.rejectedRecords == (std::isfinite(bad) ? 0u : 1u));
        CHECK(store.records.size() == (std::isfinite(bad) ? 2u : 1u));
        CHECK((store.records[0].successor >= 0) == std::isfinite(bad));
    }
}

TEST_CASE("a reprojection estimate that is not finite (a light gone NaN at t + 1) is not kept: lifespan 1, and extrapolation shades the born value", "[temporal][nan]") {
    const CameraKey view{0.0f, Point3f(0, 3, 3), Point3f(0, 0, 0), Vector3f(0, 1, 0)};
    Step now(parseScene(test::gradientScene(false), "gradients.json"), view, 1);
    now.job.lightsMove = true; // the estimate re-shades its hits' direct light with frame t + 1's lights
    now.job.mode = TemporalMode::Extrapolated; // the one mode that keeps estimates
    Scene nanLight = parseScene(test::gradientScene(false), "gradients.json");
    nanLight.lights[0].intensity = Color3f::Constant(std::numeric_limits<float>::quiet_NaN());
    const Step next(std::move(nanLight), view, 2);
    Store<IrradianceRecord> store = oneRecordAt(Point3f(0.1f, 0, 0.2f));
    TemporalFrameStats stats;
    store.expire(now.at(1), stats); // the replacement, born at 1 with its gather trace
    REQUIRE(store.records.size() == 2);
    const StepContext then = next.at(2);
    store.estimate(now.at(1), &then, stats);
    const Persistent<IrradianceRecord> &r = store.records[1];
    CHECK(r.n == 1);
    CHECK_FALSE(r.estimate.has_value());
    CHECK(finiteValue(store.valueAt(now.scene, r, 1, TemporalMode::Extrapolated)));
}

TEST_CASE("only extrapolation keeps a record's reprojection estimate: the other modes never shade from it", "[temporal][memory]") {
    const CameraKey view{0.0f, Point3f(0, 3, 3), Point3f(0, 0, 0), Vector3f(0, 1, 0)};
    for (const TemporalMode mode : {TemporalMode::Lifespan, TemporalMode::Extrapolated, TemporalMode::Interpolated}) {
        Step now(parseScene(test::gradientScene(false), "gradients.json"), view, 1);
        now.job.mode = mode;
        const Step next(parseScene(test::gradientScene(false), "gradients.json"), view, 2);
        Store<IrradianceRecord> store = oneRecordAt(Point3f(0.1f, 0, 0.2f));
        TemporalFrameStats stats;
        store.expire(now.at(1), stats);
        REQUIRE(store.records.size() == 2);
        const StepContext then = next.at(2);
        store.estimate(now.at(1), &then, stats);
        CHECK(store.records[1].estimate.has_value() == (mode == TemporalMode::Extrapolated));
    }
}

TEST_CASE("a record at the camera's eye is not still seen: it is dropped at the end of its life, not replaced", "[temporal][eye]") {
    // The eye at the origin looks down -z over a floor at y = -1; a record 1e-30 in front of it is inside the image,
    // but |p - eye| underflows to 0 (the direction to it would be 0/0). Nothing hides the control, 2 m away.
    const std::string scene = R"({"camera": {"keys": [{"eye": [0, 0, 0], "target": [0, 0, -1]}]},
      "materials": {"d": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}},
      "objects": [{"name": "floor", "quad": {"origin": [-5, -1, 5], "edge_u": [10, 0, 0], "edge_v": [0, 0, -10]}, "material": "d"}],
      "lights": [{"type": "point", "position": [0, 1, -1], "intensity": [3, 3, 3]}]})";
    const Step step(parseScene(scene, "eye.json"), CameraKey{0.0f, Point3f(0, 0, 0), Point3f(0, 0, -1), Vector3f(0, 1, 0)}, 1);
    for (const Point3f &p : {Point3f(0, 0, -1e-30f), Point3f(0, 0.5f, -2.0f)}) {
        Store<IrradianceRecord> store = oneRecordAt(p);
        TemporalFrameStats stats;
        store.expire(step.at(1), stats);
        const bool atEye = p.z() > -1.0f;
        INFO("record at " << p.transpose() << ": expired " << stats.expired << ", replaced " << stats.replaced);
        CHECK(stats.expired == 1);
        CHECK(stats.replaced == (atEye ? 0u : 1u));
    }
}

TEST_CASE("the lifespan floor is 1e-3 x the mean over the records born this frame, and a NaN or Inf record among them does not poison it", "[temporal][floor][nan]") {
    // docs/algorithms.md §1.3. Irradiance records: magnitude = luminance of E.
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::vector<Persistent<IrradianceRecord>> irr;
    for (const auto &[t0, e] : {std::pair{3, 1.0f}, std::pair{3, 3.0f}, std::pair{3, nan}, std::pair{3, inf}, std::pair{2, 100.0f}}) {
        Persistent<IrradianceRecord> p{};
        p.t0 = t0;
        p.born.E = Color3f::Constant(e);
        irr.push_back(p);
    }
    const double expect = 1e-3 * 0.5 * (double(luminance(Color3f::Constant(1.0f))) + double(luminance(Color3f::Constant(3.0f))));
    CHECK(lifespanFloor(irr, 3, TauKind::Irradiance) == Approx(expect).epsilon(1e-12));
    CHECK(lifespanFloor(irr, 2, TauKind::Irradiance) == Approx(1e-3 * double(luminance(Color3f::Constant(100.0f)))).epsilon(1e-12));
    irr.erase(irr.begin(), irr.begin() + 2); // only the NaN and Inf records are born at 3: the absolute floor
    CHECK(lifespanFloor(irr, 3, TauKind::Irradiance) == 1e-12);
    // Radiance records, TauKind::L2: magnitude = ||Lambda||.
    std::vector<Persistent<RadianceRecord>> rad(2);
    rad[0].born.lambda = {3.0f, 4.0f};
    rad[1].born.lambda = {nan, 1.0f};
    CHECK(lifespanFloor(rad, 0, TauKind::L2) == Approx(5e-3).epsilon(1e-12));
}

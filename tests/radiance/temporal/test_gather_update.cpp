// Followed records (radiance/temporal/gather_update.h, docs/algorithms.md §1.9): a record's gather brought to a
// later frame by tracing again the strata that moving sources can cross and re-shading the hits whose light they can
// change, against a fresh gather at that frame; a record under a moving light replaced by its re-shaded update; and a
// glossy record beside a steadily moving sphere whose life ends before its light has changed by more than a^t.
#include "brdf/material_table.h"
#include "core/render/emitters.h"
#include "radiance/glossy/radiance_gather.h"
#include "radiance/plan/shading_plan.h"
#include "radiance/temporal/gather_update.h"
#include "radiance/temporal/record_store.h"
#include "radiance/temporal/temporal_record.h"
#include "tests/support/cache_render.h"
#include "tests/support/render_util.h"

#include <catch2/catch.hpp>

#include <iomanip>

using namespace trc;

namespace {

constexpr int kFrames = 12;

/// A GGX floor y = 0 in a closed diffuse room, a glossy sphere moving steadily along x over it by `sphereTravel` over
/// the sequence, and a point light moving steadily by `lightTravel`. Point lights only: with no bounce after the hit
/// (gather bounces 0) a stratum's radiance is exactly its hit's direct light.
Scene movingScene(float sphereTravel, float lightTravel) {
    nlohmann::json light = {{"type", "point"}, {"position", {0.0, 1.6, 0.0}}, {"intensity", {2, 2, 2}}};
    if (lightTravel > 0.0f)
        light["keys"] = {{{"frame", 0}, {"translate", {-0.5 * lightTravel, 0, 0}}}, {{"frame", kFrames - 1}, {"translate", {0.5 * lightTravel, 0, 0}}}};
    nlohmann::json sphere = {{"name", "ball"}, {"sphere", {{"center", {0, 0.3, -0.4}}, {"radius", 0.3}}}, {"material", "chrome"}};
    if (sphereTravel > 0.0f)
        sphere["keys"] = {{{"frame", 0}, {"translate", {-0.5 * sphereTravel, 0, 0}}}, {{"frame", kFrames - 1}, {"translate", {0.5 * sphereTravel, 0, 0}}}};
    auto quad = [](const std::string &n, std::vector<float> o, std::vector<float> u, std::vector<float> v, const std::string &m) {
        return nlohmann::json{{"name", n}, {"quad", {{"origin", o}, {"edge_u", u}, {"edge_v", v}}}, {"material", m}};
    };
    const nlohmann::json objects = {quad("floor", {-2, 0, 2}, {4, 0, 0}, {0, 0, -4}, "floor"), quad("ceiling", {-2, 2, -2}, {4, 0, 0}, {0, 0, 4}, "white"),
                                    quad("back", {-2, 0, -2}, {4, 0, 0}, {0, 2, 0}, "white"),  quad("front", {2, 0, 2}, {-4, 0, 0}, {0, 2, 0}, "white"),
                                    quad("left", {-2, 0, 2}, {0, 0, -4}, {0, 2, 0}, "white"),  quad("right", {2, 0, -2}, {0, 0, 4}, {0, 2, 0}, "white"),
                                    sphere};
    const nlohmann::json j = {
        {"frames", kFrames},
        {"camera", {{"keys", {{{"frame", 0}, {"eye", {0, 1, 1.9}}, {"target", {0, 0.2, 0}}}}}}},
        {"materials",
         {{"white", {{"type", "diffuse"}, {"albedo", {0.7, 0.7, 0.7}}}},
          {"floor", {{"type", "ggx"}, {"diffuse", {0.2, 0.2, 0.2}}, {"specular", {0.6, 0.6, 0.6}}, {"alpha", 0.1}}},
          {"chrome", {{"type", "ggx"}, {"diffuse", {0.0, 0.0, 0.0}}, {"specular", {0.9, 0.9, 0.9}}, {"alpha", 0.1}}}}},
        {"objects", objects},
        {"lights", {light}}};
    return parseScene(j.dump(), "moving.json");
}

/// One frame of a scene as the record store sees it.
struct Frame3 {
    Accel accel;
    std::optional<Emitters> emitters;
    Camera camera;
    Frame3(const Scene &scene, int t) : accel(scene), camera(Camera::lookAt(scene.camera.keys[0], 60.0f, 32, 32)) {
        accel.setFrame(float(t));
        emitters.emplace(accel);
    }
};

/// Everything a store needs over the sequence: the job, the plan, the sources of change, one Frame3 per frame.
struct Sequence {
    Scene scene;
    TemporalJob job;
    ShadingPlan plan;
    ChangeSources sources;
    std::vector<std::unique_ptr<Frame3>> frames;
    Sequence(Scene s, int gatherBounces, bool follow)
        : scene(std::move(s)), plan(), sources(scene, 0, kFrames - 1), follow_(follow) {
        job.firstFrame = 0;
        job.lastFrame = kFrames - 1;
        job.render = test::smallSettings(32, 32, 1, gatherBounces + 1);
        job.cache.gather.pathTracing = job.render.pt;
        job.cache.gather.pathTracing.bounces = gatherBounces;
        job.cache.gather.hemisphere = 10;
        job.mode = TemporalMode::Lifespan;
        job.temporal.tau = TauKind::Band;
        job.temporal.accuracy = 0.1f;
        plan = radianceShadingPlan(scene, planMaterials(scene, job.cache.plan), job.cache.gather);
        for (int t = 0; t < kFrames; ++t) frames.push_back(std::make_unique<Frame3>(scene, t));
    }
    StepContext at(int t) const {
        const Frame3 &f = *frames[size_t(t)];
        return {f.accel, *f.emitters, f.camera, plan, job, t, follow_ ? &sources : nullptr};
    }
    GatherContext gather(int t) const { return {frames[size_t(t)]->accel, *frames[size_t(t)]->emitters, job.cache.gather}; }

private:
    bool follow_;
};

/// The floor point under the sphere's path, looking up.
RecordPlacement floorPoint(float x) { return RecordPlacement{Point3f(x, 0, -0.1f), Normal3f(0, 1, 0), Normal3f(0, 1, 0), 2e-3f, 0}; }

/// A radiance record gathered at `at` at frame t with its trace, by the record stream of `pixel`.
RadianceRecord gatherRecord(const Sequence &s, const RecordPlacement &at, int t, uint64_t pixel, GatherTrace *trace) {
    PCG32 rng = recordRng(s.job.render, t, pixel);
    RayCounters rays;
    return computeRadianceRecord(s.gather(t), s.plan.borders, at, rng, rays, {nullptr, trace, nullptr});
}

/// A store holding one followed record gathered at `at` at frame 0.
Store<RadianceRecord> oneFollowed(const Sequence &s, const RecordPlacement &at, uint64_t pixel) {
    Store<RadianceRecord> store;
    Persistent<RadianceRecord> p;
    p.at = at;
    p.pixel = pixel;
    p.born = gatherRecord(s, at, 0, pixel, &p.trace);
    p.followed = true;
    p.checkAt = 1;
    p.n = kNever;
    store.add(std::move(p));
    return store;
}

} // namespace

TEST_CASE("a followed gather brought to a later frame equals a fresh gather there, stratum for stratum, when its hits reflect no indirect light",
          "[temporal][follow]") {
    // Gather bounces 0 and point lights: each stratum's radiance is its hit's direct light, so an update is exact:
    // strata traced again draw the fresh gather's numbers, re-shaded hits its light samples, and a kept stratum is
    // one nothing that moved can change. A stratum wrongly kept, or re-shaded where it should be traced, differs.
    for (const auto &[sphereMoves, lightMoves] : {std::pair{true, false}, std::pair{false, true}, std::pair{true, true}}) {
        const Sequence s(movingScene(sphereMoves ? 2.4f : 0.0f, lightMoves ? 1.6f : 0.0f), 0, true);
        const RecordPlacement at = floorPoint(-0.3f);
        GatherTrace born;
        gatherRecord(s, at, 0, 77, &born);
        for (int t : {1, 4, 8, 11}) {
            RayCounters rays;
            const UpdatedGather u = updateGather(s.gather(t), s.sources, born, at, Frame(at.n), 0, t, rays);
            GatherTrace now = born;
            u.applyTo(now);
            GatherTrace fresh;
            gatherRecord(s, at, 0, 77, nullptr); // the same stream at frame 0 and t: static noise
            PCG32 rng = recordRng(s.job.render, t, 77);
            RayCounters freshRays;
            HemisphereStrata h(born.strata.M, born.strata.N, born.strata.kind);
            gatherStrata(s.gather(t), at, Frame(at.n), h, rng, freshRays, &fresh);
            size_t differing = 0;
            for (size_t i = 0; i < h.dirs.size(); ++i) differing += (now.strata.radiance[i] != h.radiance[i]).any() || now.strata.distance[i] != h.distance[i];
            INFO("sphere " << (sphereMoves ? "moves" : "rests") << ", light " << (lightMoves ? "moves" : "rests") << ", frame " << t << ": " << u.retraced
                           << " traced again, " << u.reshaded << " re-shaded of " << h.dirs.size() << ", " << differing << " differ from a fresh gather");
            CHECK(differing == 0);
            CHECK(u.retraced + u.reshaded > 0);
            if (!sphereMoves) CHECK(u.retraced == 0);           // a point light moving changes no ray's hit
            if (!lightMoves) CHECK(u.reshaded < h.dirs.size() / 2); // only the hits whose shadow rays the sphere can cross
            if (!sphereMoves) CHECK(rays.indirect == 0);        // re-shading costs shadow rays only
        }
    }
}

TEST_CASE("a record under a steadily moving light is re-shaded, not gathered anew, and its value is a fresh gather's within noise",
          "[temporal][follow]") {
    for (int bounces : {0, 2}) {
        const Sequence s(movingScene(0.0f, 0.1f), bounces, true);
        const RecordPlacement at = floorPoint(0.2f);
        Store<RadianceRecord> store = oneFollowed(s, at, 5);
        int ended = -1;
        uint64_t indirectRays = 0, updated = 0, retraced = 0;
        for (int t = 1; t < kFrames && ended < 0; ++t) {
            TemporalFrameStats stats;
            store.expire(s.at(t), stats);
            if (store.records[0].successor >= 0) {
                ended = t;
                indirectRays = stats.cache.recordRays.indirect;
                updated = stats.updated;
                retraced = stats.strataRetraced;
            }
        }
        INFO("gather bounces " << bounces << ": the life ended at frame " << ended);
        REQUIRE(ended > 1); // it lived on while its light changed by less than a^t
        CHECK(updated == 1);
        CHECK(retraced == 0);
        CHECK(indirectRays == 0); // no gather ray: shadow rays alone (and the camera ray that sees it is still seen)
        // The successor took its predecessor's trace and changed it in place (docs/algorithms.md §1.10): one trace, not two.
        const Persistent<RadianceRecord> &successor = *store.find(store.records[0].successor);
        CHECK(store.records[0].trace.hits.empty());
        CHECK(successor.trace.hits.size() == size_t(successor.trace.strata.M * successor.trace.strata.N));
        CHECK((successor.traceChanges && !successor.traceChanges->empty()));
        const RadianceRecord &next = successor.born;
        GatherTrace unused;
        const RadianceRecord fresh = gatherRecord(s, at, ended, 5, &unused);
        // Noise of the fresh gather's lambda_00: its strata's radiance spread, sqrt(sum (L_i - mean)^2) 2 pi / (MN) Y_00.
        double mean = 0.0, spread = 0.0;
        for (const Color3f &L : unused.strata.radiance) mean += luminance(L);
        mean /= double(unused.strata.radiance.size());
        for (const Color3f &L : unused.strata.radiance) spread += (luminance(L) - mean) * (luminance(L) - mean);
        const double w = 2.0 * M_PI / double(unused.strata.M * unused.strata.N) * 0.5 / std::sqrt(M_PI);
        const double sigma = std::sqrt(spread) * w;
        const double a = luminance(Color3f(next.lambda[0], next.lambda[1], next.lambda[2])), b = luminance(Color3f(fresh.lambda[0], fresh.lambda[1], fresh.lambda[2]));
        INFO(std::setprecision(6) << "lambda_00 luminance: re-shaded " << a << ", fresh gather " << b << ", noise " << sigma);
        if (bounces == 0) CHECK(next.lambda == fresh.lambda); // no indirect light at the hits: exact
        CHECK(std::abs(a - b) <= 3.0 * sigma);
    }
}

TEST_CASE("a glossy record beside a steadily moving sphere ends its life before its light has changed by more than a^t", "[temporal][follow]") {
    // docs/algorithms.md §1.9: a life holds while the change c(t) of its update from its birth value stays within a^t
    // and would at t + 1 at the rate it grew; the next update comes half way to a^t at that rate. For a change that
    // grows at most linearly the record so never serves a frame whose true value (a fresh gather's, exact here: gather
    // bounces 0) is more than a^t from the value it shades. The same record with its lifespan from the birth estimate
    // alone (no following: the seed's reprojection, with the irradiance tau that was the default) lives on past it.
    const Scene scene = movingScene(0.3f, 0.0f);
    for (bool follow : {true, false}) {
        Sequence s(Scene(scene), 0, follow);
        if (!follow) s.job.temporal.tau = TauKind::Irradiance;
        const RecordPlacement at = floorPoint(-0.5f);
        Store<RadianceRecord> store = oneFollowed(s, at, 9);
        store.records[0].followed = follow;
        if (!follow) {
            TemporalFrameStats stats;
            store.estimate(s.at(0), &static_cast<const StepContext &>(s.at(1)), stats);
        }
        const double floor = 1e-3 * magnitude(store.records[0].born, TauKind::Band);
        double worst = 0.0;
        int life = kFrames;
        for (int t = 1; t < kFrames; ++t) {
            TemporalFrameStats stats;
            store.expire(s.at(t), stats);
            if (store.records[0].endsAt(t)) {
                life = t;
                break;
            }
            GatherTrace unused;
            const RadianceRecord fresh = gatherRecord(s, at, t, 9, &unused);
            worst = std::max(worst, change(store.records[0].born, fresh, TauKind::Band, floor));
        }
        INFO((follow ? "followed" : "birth estimate alone") << ": life " << life << " frames, largest change of a frame it served " << worst);
        if (follow) {
            CHECK(life > 1); // it lived on while its light changed by less than a^t,
            CHECK(life < kFrames); // and ended
            CHECK(worst <= s.job.temporal.accuracy);
        } else {
            CHECK(worst > s.job.temporal.accuracy); // the control: without following the bound is broken
        }
    }
}


TEST_CASE("a gather's strata traced together in waves equal the same strata traced one at a time", "[gather][packets]") {
    // traceStrata's waves (docs/algorithms.md §8.6) against PathBatching::Single, traceStratum one stratum at a time,
    // from the same streams: they agree stratum for stratum (radiance, distance, hit, the first vertex's direct light),
    // with paths that bounce (2 gather bounces) and a moving sphere between keys.
    for (int bounces : {0, 2}) {
        const Sequence s(movingScene(2.4f, 1.6f), bounces, true);
        for (int t : {0, 5}) {
            GatherSettings single = s.job.cache.gather;
            single.pathTracing.batching = PathBatching::Single;
            const GatherContext waves = s.gather(t), oneByOne{waves.accel, waves.emitters, single};
            const RecordPlacement at = floorPoint(-0.3f);
            HemisphereStrata a(12, phiDivisions(12)), b(12, phiDivisions(12));
            GatherTrace ta, tb;
            PCG32 ra = recordRng(s.job.render, t, 31), rb = ra;
            RayCounters waveRays, singleRays;
            gatherStrata(waves, at, Frame(at.n), a, ra, waveRays, &ta);
            gatherStrata(oneByOne, at, Frame(at.n), b, rb, singleRays, &tb);
            size_t hits = 0, lit = 0;
            for (size_t i = 0; i < a.dirs.size(); ++i) {
                INFO("bounces " << bounces << ", frame " << t << ", stratum " << i);
                CHECK(((a.radiance[i] - b.radiance[i]).abs() <= 1e-5f * b.radiance[i].abs() + 1e-9f).all());
                CHECK(a.distance[i] == Approx(b.distance[i]).epsilon(1e-5));
                CHECK(ta.hits[i].object == tb.hits[i].object);
                CHECK(((ta.direct[i] - tb.direct[i]).abs() <= 1e-5f * tb.direct[i].abs() + 1e-9f).all());
                hits += std::isfinite(b.distance[i]);
                lit += (b.radiance[i] > 0.0f).any();
            }
            CHECK(hits > a.dirs.size() / 2);
            CHECK(lit > a.dirs.size() / 4);
            CHECK(waveRays.indirect == singleRays.indirect);
            CHECK(waveRays.shadow == singleRays.shadow);
        }
    }
}

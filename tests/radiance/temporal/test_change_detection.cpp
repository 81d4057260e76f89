// Change detection during a record's life (radiance/temporal/change_detection.h, docs/algorithms.md §1.8): the
// views of real gathers in two closed rooms, a lamp that appears in one of them, an occluder that moves under the
// other's lamp, an object that moves outside both; a spot that turns in place; and whole sequences where an object
// enters the view, or only the camera moves.
#include "core/render/emitters.h"
#include "core/util/rng.h"
#include "radiance/temporal/change_detection.h"
#include "brdf/material_table.h"
#include "tests/support/cache_render.h"
#include "tests/support/render_util.h"

#include <catch2/catch.hpp>

#include <set>

using namespace trc;

namespace {

/// The six walls of the closed box [x0, x1] x [0, 2] x [-1, 1], in `material`.
nlohmann::json closedBox(const std::string &name, float x0, float x1, const std::string &material) {
    const float w = x1 - x0;
    auto quad = [&](const std::string &n, std::vector<float> o, std::vector<float> u, std::vector<float> v) {
        return nlohmann::json{{"name", name + "-" + n}, {"quad", {{"origin", o}, {"edge_u", u}, {"edge_v", v}}}, {"material", material}};
    };
    return nlohmann::json::array({quad("floor", {x0, 0, 1}, {w, 0, 0}, {0, 0, -2}), quad("ceiling", {x0, 2, -1}, {w, 0, 0}, {0, 0, 2}),
                                  quad("back", {x0, 0, -1}, {w, 0, 0}, {0, 2, 0}), quad("front", {x1, 0, 1}, {-w, 0, 0}, {0, 2, 0}),
                                  quad("left", {x0, 0, 1}, {0, 0, -2}, {0, 2, 0}), quad("right", {x1, 0, -1}, {0, 0, 2}, {0, 2, 0})});
}

/// A lamp facing down under the ceiling of the room centred at x, with optional keys.
nlohmann::json lamp(const std::string &name, float x, nlohmann::json keys = nlohmann::json::array()) {
    nlohmann::json j = {{"name", name}, {"quad", {{"origin", {x - 0.25f, 1.98f, -0.25f}}, {"edge_u", {0.5, 0, 0}}, {"edge_v", {0, 0, 0.5}}}}, {"material", "lamp"}};
    if (!keys.empty()) j["keys"] = keys;
    return j;
}

/// Two closed rooms side by side: A (x in [-2.1, -0.1]) is dark until its lamp comes in from far away at frame 5;
/// B (x in [0.1, 2.1]) has a lamp throughout and a ball that rests in a corner until frame 6, then hangs under the lamp.
/// A third ball moves outside both rooms over the whole sequence.
Scene twoRooms() {
    nlohmann::json objects = closedBox("a", -2.1f, -0.1f, "white");
    for (const auto &o : closedBox("b", 0.1f, 2.1f, "white")) objects.push_back(o);
    objects.push_back(lamp("lamp-a", -1.1f, {{{"frame", 0}, {"translate", {30, 0, 0}}}, {{"frame", 4}, {"translate", {30, 0, 0}}}, {{"frame", 5}, {"translate", {0, 0, 0}}}}));
    objects.push_back(lamp("lamp-b", 1.1f));
    objects.push_back({{"name", "occluder"}, {"sphere", {{"center", {1.1, 1.5, 0}}, {"radius", 0.2}}}, {"material", "white"},
                       {"keys", {{{"frame", 0}, {"translate", {0.7, -1.25, 0.7}}}, {{"frame", 5}, {"translate", {0.7, -1.25, 0.7}}}, {{"frame", 6}, {"translate", {0, 0, 0}}}}}});
    objects.push_back({{"name", "outside"}, {"sphere", {{"center", {0, 5, 0}}, {"radius", 0.5}}}, {"material", "white"},
                       {"keys", {{{"frame", 0}, {"translate", {-3, 0, 0}}}, {{"frame", 9}, {"translate", {3, 0, 0}}}}}});
    const nlohmann::json j = {{"frames", 10},
                              {"camera", {{"keys", {{{"frame", 0}, {"eye", {-1.1, 1, 0.9}}, {"target", {-1.1, 1, 0}}}}}}},
                              {"materials", {{"white", {{"type", "diffuse"}, {"albedo", {0.7, 0.7, 0.7}}}}, {"lamp", {{"type", "emitter"}, {"radiance", {10, 10, 10}}}}}},
                              {"objects", objects}};
    return parseScene(j.dump(), "two-rooms.json");
}

/// The view of a real gather at p (normal n) at frame t, with the sources touching it over its birth step.
RecordView gatheredView(Accel &accel, const ChangeSources &sources, const Point3f &p, const Normal3f &n, int t) {
    accel.setFrame(float(t));
    const Emitters emitters(accel);
    GatherSettings g;
    g.pathTracing.bounces = 0;
    RayCounters rays;
    PCG32 rng(7, 3);
    GatherTrace trace;
    computeIrradianceRecord({accel, emitters, g}, RecordPlacement{p, n, n, 1e-3f, 0}, rng, rays, &trace);
    RecordView v = recordView(trace, Frame(n), p, accel.bounds());
    v.touched = sources.touching(v, t);
    return v;
}

/// Whether a record born at t0 with view v is ended over step t -> t + 1 (accel at t).
bool ends(Accel &accel, const ChangeSources &sources, const RecordView &v, int t0, int t) {
    accel.setFrame(float(t));
    RayCounters rays;
    return sources.changed(accel, v, t0, t, rays);
}

} // namespace

TEST_CASE("change detection: a lamp that comes in ends exactly the lives of records whose gather hits it lights, at that frame", "[temporal][change]") {
    const Scene scene = twoRooms();
    Accel accel(scene);
    const ChangeSources sources(scene, 0, 9);
    // Born at frame 0: on the floor of A (the lamp will light what it sees) and on the floor and back wall of B (sealed off).
    const RecordView inA = gatheredView(accel, sources, Point3f(-1.1f, 0, 0.3f), Normal3f(0, 1, 0), 0);
    const RecordView inB = gatheredView(accel, sources, Point3f(0.6f, 0, 0.5f), Normal3f(0, 1, 0), 0);
    const RecordView onB = gatheredView(accel, sources, Point3f(1.6f, 1.0f, -1.0f), Normal3f(0, 0, 1), 0);
    // By hand: a record whose view is a patch of A's floor (it does not see the ceiling), whose hits the lamp will light.
    RecordView patchA;
    patchA.view = Box3f(Point3f(-1.6f, 0, 0.2f), Point3f(-0.6f, 0.2f, 0.8f));
    patchA.hits = Box3f(Point3f(-1.6f, 0, 0.2f), Point3f(-0.6f, 0, 0.8f));
    patchA.samples = {Point3f(-1.5f, 1e-3f, 0.3f), Point3f(-0.7f, 1e-3f, 0.7f)};
    patchA.touched = sources.touching(patchA, 0);
    for (int t = 0; t < 9; ++t) {
        INFO("step " << t << " -> " << t + 1);
        // The lamp arrives over step 4 -> 5: A's lives end at frame 5, and at no other step before. The floor record sees
        // it come in; the patch's view does not meet it, but its shadow rays from the patch reach it.
        if (t < 5) CHECK(ends(accel, sources, inA, 0, t) == (t == 4));
        if (t < 5) CHECK(sources.touching(patchA, t) == 0);
        if (t < 5) CHECK(ends(accel, sources, patchA, 0, t) == (t == 4));
        // B's records: their rooms' walls keep the lamp out. The occluder leaves its corner over step 5 -> 6 and hangs
        // under B's lamp: its shadow falls on both records' hits (and the floor record sees it), so both end there.
        CHECK(ends(accel, sources, inB, 0, t) == (t == 5));
        CHECK(ends(accel, sources, onB, 0, t) == (t == 5));
    }
}

TEST_CASE("change detection: the views of records in closed rooms do not meet an object moving outside them", "[temporal][change]") {
    const Scene scene = twoRooms();
    Accel accel(scene);
    const ChangeSources sources(scene, 0, 9);
    const RecordView inA = gatheredView(accel, sources, Point3f(-1.1f, 0, 0.3f), Normal3f(0, 1, 0), 0);
    // Over step 1 -> 2 only the outside ball moves (the lamp and the occluder rest): no source touches A's record, and
    // none ends it, although the ball's bounds lie inside the scene's and its motion never stops.
    CHECK(sources.touching(inA, 1) == 0);
    CHECK(sources.size() == 3);
    for (int t = 1; t < 4; ++t) CHECK_FALSE(ends(accel, sources, inA, 0, t));
    // Its view is inside room A, and its sample hits are on A's walls.
    CHECK(inA.view.min().x() >= -2.1f - 1e-4f);
    CHECK(inA.view.max().x() <= -0.1f + 1e-4f);
    CHECK(inA.samples.size() == kViewSamples);
}

TEST_CASE("change detection: an occluder entering the shadow rays of a record's hits, out of its view, touches it", "[temporal][change]") {
    const Scene scene = twoRooms();
    Accel accel(scene);
    const ChangeSources sources(scene, 0, 9);
    // A view by hand: a record looking at a patch of B's floor only, far from where the occluder hangs (x 1.1, y 1.3..1.7).
    RecordView floorPatch;
    floorPatch.view = Box3f(Point3f(0.2f, 0, 0.4f), Point3f(0.6f, 0.3f, 0.9f));
    floorPatch.hits = Box3f(Point3f(0.2f, 0, 0.4f), Point3f(0.6f, 0, 0.9f));
    floorPatch.samples = {Point3f(0.3f, 0, 0.5f), Point3f(0.5f, 0, 0.8f)};
    CHECK_FALSE(floorPatch.view.intersects(Box3f(Point3f(0.9f, 1.3f, -0.2f), Point3f(1.3f, 1.7f, 0.2f))));
    const uint64_t occluder = ChangeSources::bit(1); // lamp-a, occluder, outside: in the scene's order
    CHECK(sources.touching(floorPatch, 5) == occluder);
    CHECK(sources.touching(floorPatch, 6) == 0); // it hangs still from frame 6
    CHECK(ends(accel, sources, floorPatch, 0, 5));
}

namespace {

/// One room, lit from its ceiling, seen from inside, with a ball outside it that comes in at frame `enters`, or
/// (enters < 0) with nothing moving but the camera.
Scene oneRoom(int enters) {
    nlohmann::json objects = closedBox("room", -1, 1, "white");
    objects.push_back(lamp("lamp", 0));
    nlohmann::json camera = {{{"frame", 0}, {"eye", {0, 1, 0.9}}, {"target", {0, 0.8, 0}}}};
    if (enters >= 0)
        objects.push_back({{"name", "ball"}, {"sphere", {{"center", {0.3, 0.3, -0.3}}, {"radius", 0.3}}}, {"material", "white"},
                           {"keys", {{{"frame", 0}, {"translate", {30, 0, 0}}}, {{"frame", enters - 1}, {"translate", {30, 0, 0}}}, {{"frame", enters}, {"translate", {0, 0, 0}}}}}});
    else
        camera.push_back({{"frame", 7}, {"eye", {0.5, 1.2, 0.9}}, {"target", {-0.2, 0.7, 0}}});
    const nlohmann::json j = {{"frames", 8},
                              {"camera", {{"keys", camera}}},
                              {"materials", {{"white", {{"type", "diffuse"}, {"albedo", {0.7, 0.7, 0.7}}}}, {"lamp", {{"type", "emitter"}, {"radiance", {10, 10, 10}}}}}},
                              {"objects", objects}};
    return parseScene(j.dump(), "one-room.json");
}

std::set<uint32_t> ids(const std::vector<RecordLife> &lives) {
    std::set<uint32_t> out;
    for (const RecordLife &r : lives) out.insert(r.id);
    return out;
}

} // namespace

TEST_CASE("change detection: an object that enters the room ends the lives of the records that see it, at the frame it enters", "[temporal][change]") {
    constexpr int kEnters = 4;
    const Scene scene = oneRoom(kEnters);
    for (bool detect : {true, false})
        for (TemporalMode mode : {TemporalMode::Lifespan, TemporalMode::Interpolated}) {
            TemporalSettings ts;
            ts.detectChanges = detect;
            const auto frames = test::renderTemporal(scene, false, 0, scene.frames - 1, test::smallSettings(16, 16, 1, 2), mode, 2, ts);
            const std::set<uint32_t> before = ids(frames[kEnters - 1].lives), after = ids(frames[kEnters].lives);
            size_t kept = 0;
            for (uint32_t id : before) kept += after.count(id);
            INFO(temporalModeNames().name(mode) << ", change detection " << (detect ? "on" : "off") << ": " << kept << " of " << before.size()
                                                << " records alive at frame " << kEnters - 1 << " still alive at " << kEnters);
            REQUIRE(before.size() >= 10);
            // Every record of the closed room sees the ball come in, or the lamp's light on its hits change.
            if (detect) CHECK(kept == 0);
            if (detect) CHECK(frames[kEnters - 1].stats.changeEnded == before.size());
            // Blind to it, the records of the still room live on (no delta_t_max).
            if (!detect) CHECK(kept == before.size());
            for (int f = 0; f < scene.frames; ++f)
                if (f != kEnters - 1) CHECK(frames[size_t(f)].stats.changeEnded == 0);
        }
}

TEST_CASE("change detection: camera motion alone ends no life", "[temporal][change]") {
    const Scene scene = oneRoom(-1);
    TemporalSettings ts;
    const auto frames = test::renderTemporal(scene, true, 0, scene.frames - 1, test::smallSettings(16, 16, 1, 2), TemporalMode::Interpolated, 2, ts);
    for (const test::SequenceFrame &f : frames) {
        CHECK(f.stats.changeEnded == 0);
        CHECK(f.stats.expired == 0); // no delta_t_max, and nothing changes the light: every record lives on
    }
    CHECK(frames.back().stats.alive >= frames.front().stats.alive);
}

TEST_CASE("change detection: a spot that turns in place moves at a rate, so a faster turn is a new motion, where a point light's is not", "[temporal][change]") {
    // Both lights are at the origin of their keys, which hold them at (0, 2, 0) (as a glTF light's keys do) and turn them
    // about the y axis: 5 degrees a frame over frames 0-2, 15 a frame over 2-4. The spot's light sweeps the floor (a rate
    // of angle x scene size); the point light's stays where it was.
    const std::string keys = R"("keys": [{"frame": 0, "translate": [0, 2, 0]}, {"frame": 2, "translate": [0, 2, 0], "rotate": [0, 1, 0, 10]},
                                         {"frame": 4, "translate": [0, 2, 0], "rotate": [0, 1, 0, 40]}])";
    const Scene scene = parseScene(R"({"camera": {"keys": [{"eye": [0, 1, 3], "target": [0, 1, 0]}]},
        "materials": {"d": {"type": "diffuse"}},
        "objects": [{"name": "floor", "quad": {"origin": [-2, 0, 2], "edge_u": [4, 0, 0], "edge_v": [0, 0, -4]}, "material": "d"}],
        "lights": [{"type": "spot", "position": [0, 0, 0], "intensity": [1, 1, 1], "direction": [1, -1, 0], )" + keys + R"(},
                   {"type": "point", "position": [0, 0, 0], "intensity": [1, 1, 1], )" + keys + "}]}",
                                   "turning-spot.json");
    const ChangeSources sources(scene, 0, 4);
    REQUIRE(sources.size() == 2); // the spot, then the point light: the moving sources in the scene's order
    CHECK(!sources.motionChanged(0, 0, 1));
    CHECK(sources.motionChanged(0, 0, 2)); // 15 degrees a frame against 5: not alike
    CHECK(!sources.motionChanged(0, 2, 3));
    CHECK(!sources.motionChanged(1, 0, 2)); // a point light that turns about itself sends the same light
}

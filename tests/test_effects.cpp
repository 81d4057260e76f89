#include "radiance/effects.h"
#include "test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

static Effects effectsOf(const std::string &scene) { return analyzeEffects(loadScene(test::sourcePath("scenes/" + scene + ".json"))); }

TEST_CASE("effects of the shipped scenes", "[effects]") {
    const Effects cbox = effectsOf("cornell-box");
    CHECK(cbox.glossy());
    CHECK_FALSE(cbox.lightingChanges());
    CHECK_FALSE(cbox.cameraMoves);
    CHECK(cbox.hasLight());

    const Effects room = effectsOf("diffuse-room");
    CHECK_FALSE(room.glossy());
    CHECK(room.lightingChanges());
    CHECK(room.movingObjects.size() == 1);

    const Effects fly = effectsOf("flythrough");
    CHECK(fly.glossy());
    CHECK(fly.cameraMoves);
    CHECK_FALSE(fly.lightingChanges());

    const Effects light = effectsOf("moving-light");
    CHECK(light.lightsMove());
    CHECK(light.movingEmitters.size() == 1);
}

TEST_CASE("a Phong or GGX material without specular is not glossy, and unused materials do not count", "[effects]") {
    const Scene s = parseScene(R"({"camera": {"keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
      "materials": {"p": {"type": "phong", "specular": [0, 0, 0]}, "unused": {"type": "ggx"}},
      "objects": [{"name": "b", "sphere": {"radius": 1}, "material": "p"}]})",
                               "e.json");
    const Effects e = analyzeEffects(s);
    CHECK_FALSE(e.glossy());
    CHECK_FALSE(e.hasLight());
}

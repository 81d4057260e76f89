// Record placement (radiance/modes/placement.cpp, docs/algorithms.md §6.3): the overture's passes gather few
// records in vain.
#include "brdf/material_table.h"
#include "tests/support/cache_render.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

TEST_CASE("placement: at most 10% of the gathered records are found redundant and thrown away", "[placement]") {
    for (const char *name : {"scenes/glossy-spheres.json", "scenes/moving-light.json", "scenes/diffuse-room.json"}) {
        const Scene scene = loadScene(test::sourcePath(name));
        for (bool radiance : {false, true}) {
            CacheFrameStats stats;
            test::renderCacheMode(scene, radiance, 0, test::smallSettings(96, 96, 1, 2), {}, 2, nullptr, &stats);
            const uint64_t kept = stats.recordsCreated + stats.radianceRecordsCreated;
            INFO(name << (radiance ? " radiance" : " diffuse") << ": " << stats.candidatesComputed << " gathered, " << kept << " kept");
            REQUIRE(kept > 100);
            CHECK(double(stats.candidatesComputed - kept) <= 0.10 * double(stats.candidatesComputed));
        }
    }
}

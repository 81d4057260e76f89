// trc render's option table (apps/render/render_options.h) and the name tables of its enumerated options.
#include "apps/render/render_options.h"
#include "core/util/error.h"

#include <catch2/catch.hpp>

#include <set>

using namespace trc;

namespace {

std::set<std::string> keysOf(const nlohmann::json &j) {
    std::set<std::string> keys;
    for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
    return keys;
}

/// Every value of the table parses back from its name.
template <class E> void checkRoundTrip(const EnumNames<E> &names, std::initializer_list<E> values) {
    for (E v : values) CHECK(names.parse(names.name(v), "test") == v);
}

} // namespace

TEST_CASE("render options: stats.json's settings, the checkpoint key and --help's defaults come from the table", "[options]") {
    const RenderJob job;
    const nlohmann::json settings = job.toJson(3);
    CHECK(keysOf(settings) == std::set<std::string>{"mode", "spp", "bounces", "mis", "rr_depth", "light_samples", "frames", "resolution", "threads",
                                                    "seed", "noise", "exposure", "accuracy", "hemisphere", "min_spacing", "max_spacing", "weight",
                                                    "lookup_spread", "lookups", "sh_order", "sh_tolerance", "sh_order_policy", "temporal", "temporal_accuracy", "max_lifespan", "change_detection",
                                                    "temporal_tau", "fps", "camera", "default_camera", "default_light", "out", "quiet"});
    CHECK(settings["threads"] == 3);
    CHECK(settings["mode"] == "auto");
    CHECK(settings["max_lifespan"] == "auto"); // resolved per mode: maxLifespanFor
    CHECK(settings["change_detection"] == "on");
    CHECK(settings["mis"] == "on");
    CHECK(settings["noise"] == "static");
    nlohmann::json result = settings;
    for (const char *k : {"threads", "out", "quiet"}) result.erase(k);
    CHECK(job.resultSettings() == result);
    // --help's defaults: RenderJob{}'s values, numbers in their short form, special defaults as text, none for flags.
    CHECK(optionSpec(renderOption("spp")).defaultText == "16");
    CHECK(optionSpec(renderOption("sh-tolerance")).defaultText == "0.05");
    CHECK(optionSpec(renderOption("temporal-accuracy")).defaultText == "0.1");
    CHECK(optionSpec(renderOption("sh-order-policy")).defaultText == "fixed");
    CHECK(optionSpec(renderOption("out")).defaultText == "out/<scene name>");
    CHECK(optionSpec(renderOption("debug-records")).defaultText.empty());
    CHECK(optionSpec(renderOption("quiet")).defaultText.empty());
    CHECK(renderCommandSpec().options.size() == renderOptions().size());
}

TEST_CASE("enum name tables: each value parses from its name, an unknown name's error lists the known ones", "[options]") {
    checkRoundTrip(renderModeNames(), {RenderMode::Pt, RenderMode::Diffuse, RenderMode::Radiance, RenderMode::Auto});
    checkRoundTrip(onOffNames(), {true, false});
    checkRoundTrip(weightKindNames(), {WeightKind::KappaMax, WeightKind::Ward});
    checkRoundTrip(shOrderPolicyNames(), {ShOrderPolicy::Fixed, ShOrderPolicy::Lowest});
    checkRoundTrip(temporalModeNames(), {TemporalMode::Off, TemporalMode::Lifespan, TemporalMode::Extrapolated, TemporalMode::Interpolated, TemporalMode::Auto});
    checkRoundTrip(tauKindNames(), {TauKind::Irradiance, TauKind::L2, TauKind::Band});
    checkRoundTrip(noiseKindNames(), {NoiseKind::Static, NoiseKind::PerFrame});
    checkRoundTrip(lookupRateNames(), {LookupRate::PerPixel, LookupRate::PerSample});
    CHECK(renderModeNames().list(" | ") == "pt | diffuse | radiance | auto");
    CHECK_THROWS_WITH(renderModeNames().parse("fast", "trc render: --mode"), "trc render: --mode: unknown mode 'fast' (known: pt, diffuse, radiance, auto)");
    CHECK_THROWS_AS(onOffNames().parse("yes", "x"), InputError);
}

TEST_CASE("auto mode: radiance where the scene has glossy materials, else diffuse", "[options]") {
    Effects glossy, matte;
    glossy.glossyMaterials = {"metal"};
    CHECK(concreteMode(RenderMode::Auto, glossy) == RenderMode::Radiance);
    CHECK(concreteMode(RenderMode::Auto, matte) == RenderMode::Diffuse);
    CHECK(concreteMode(RenderMode::Pt, glossy) == RenderMode::Pt);
    CHECK(concreteMode(RenderMode::Diffuse, glossy) == RenderMode::Diffuse);
    CHECK_FALSE(isCacheMode(RenderMode::Pt));
}

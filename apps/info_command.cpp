#include "apps/cli/commands.h"
#include "brdf/material_table.h"
#include "apps/cli/options.h"
#include "apps/render/render_options.h"
#include "apps/render/render_settings.h"

#include "radiance/plan/cache_plan.h"
#include "radiance/plan/effects.h"
#include "radiance/temporal/temporal.h"

#include "core/util/error.h"

#include <iostream>
#include <map>

namespace trc {

/// trc render's options of the cache plan, which trc info takes too.
static const char *const kPlanOptions[] = {"sh-order", "sh-tolerance", "sh-order-policy"};

static const CommandSpec &infoSpec() {
    static const CommandSpec spec = [] {
        CommandSpec s{"info",
                      "SCENE.json|SCENE.gltf|SCENE.glb [--json] [--fps F] [--camera NAME] [--default-camera] [--default-light] [--sh-order N] [--sh-tolerance T] [--sh-order-policy " + shOrderPolicyNames().list("|") + "]",
                      "Describes a scene: objects, materials, lights, frames, the effects it calls for\n"
                      "(glossy materials, what moves, emitters), and the cache plan: per material,\n"
                      "irradiance records, radiance records of the lowest SH order within the band-limit\n"
                      "tolerance, or per-pixel sampling of its glossy term.",
                      {{"json", "", "", "print JSON instead of text"}},
                      1};
        for (const char *name : kPlanOptions) s.options.push_back(optionSpec(renderOption(name)));
        for (const char *name : kSceneLoadOptions) s.options.push_back(optionSpec(renderOption(name)));
        return s;
    }();
    return spec;
}

static nlohmann::json describe(const Scene &scene, const std::vector<MaterialPlan> &plan) {
    nlohmann::json objects = nlohmann::json::array();
    for (const Object &o : scene.objects) {
        std::vector<std::string> mats;
        for (size_t p = 0; p < o.primitiveCount(); ++p) {
            const std::string &n = scene.materials[size_t(o.materialOf(p))].name;
            if (std::find(mats.begin(), mats.end(), n) == mats.end()) mats.push_back(n);
        }
        objects.push_back({{"name", o.name},
                           {"shape", o.isSphere ? "sphere" : "mesh"},
                           {"triangles", o.isSphere ? 0 : o.mesh.triangles.size()},
                           {"material", mats.size() == 1 ? nlohmann::json(mats[0]) : nlohmann::json(mats)},
                           {"animated", o.track.animated()}});
    }
    std::map<std::string, std::vector<std::string>> byType;
    for (const Material &m : scene.materials) byType[m.type].push_back(m.name);
    nlohmann::json lights = nlohmann::json::array();
    for (const PointLight &l : scene.lights) {
        nlohmann::json j = lightToJson(l, Similarity{}); // in model space, as the scene gives it
        j["animated"] = l.track.animated();
        lights.push_back(j);
    }
    return {{"scene", scene.path},
            {"frames", scene.frames},
            {"resolution", {scene.width, scene.height}},
            {"fov", scene.fov},
            {"triangles", scene.triangleCount()},
            {"skipped_degenerate_triangles", scene.skippedDegenerateTriangles},
            {"objects", objects},
            {"materials", byType},
            {"lights", lights},
            {"effects", analyzeEffects(scene).toJson()},
            {"cache_plan", planToJson(plan)},
            {"temporal_auto", [&] {
                 const TemporalPlan t = planTemporal(TemporalMode::Auto, analyzeEffects(scene).lightingChanges(), scene.frames);
                 return nlohmann::json{{"mode", temporalModeNames().name(t.mode)}, {"never_expire", t.neverExpire}, {"why", t.why}};
             }()}};
}

static std::string joined(const std::vector<std::string> &v) {
    std::string s;
    for (const std::string &x : v) s += (s.empty() ? "" : ", ") + x;
    return s.empty() ? "none" : s;
}

static void printPlan(const std::vector<MaterialPlan> &plan, const PlanSettings &settings) {
    std::cout << "\ncache plan (radiance mode, --sh-order " << settings.maxOrder << ", band-limit tolerance " << settings.tolerance * 100.0 << "%):\n";
    for (const MaterialPlan &p : plan) {
        std::cout << "  " << p.material << ": ";
        if (p.kind == CacheKind::Irradiance) std::cout << "irradiance records (diffuse)\n";
        if (p.kind == CacheKind::Radiance) std::cout << "radiance records, order " << p.order << " (band-limit error " << p.bandLimitError * 100.0 << "%)\n";
        if (p.kind == CacheKind::Sampled)
            std::cout << "glossy term sampled per pixel (band-limit error " << p.bandLimitError * 100.0 << "% at order " << p.order << "), diffuse term from irradiance records\n";
    }
}

static void printText(const Scene &scene, const nlohmann::json &d) {
    const Effects e = analyzeEffects(scene);
    std::cout << "scene      " << scene.path << "\n"
              << "frames     " << scene.frames << "\n"
              << "resolution " << scene.width << "x" << scene.height << ", fov " << scene.fov << " (horizontal)\n"
              << "triangles  " << scene.triangleCount() << "\n\nobjects:\n";
    for (const auto &o : d["objects"])
        std::cout << "  " << o["name"].get<std::string>() << ": " << o["shape"].get<std::string>()
                  << (o["shape"] == "mesh" ? ", " + std::to_string(o["triangles"].get<size_t>()) + " triangles" : std::string()) << ", material "
                  << (o["material"].is_string() ? o["material"].get<std::string>() : o["material"].dump()) << (o["animated"].get<bool>() ? ", animated" : ", static")
                  << "\n";
    std::cout << "\nmaterials:\n";
    for (const auto &kv : d["materials"].items()) std::cout << "  " << kv.key() << ": " << joined(kv.value().get<std::vector<std::string>>()) << "\n";
    std::cout << "\nlights: " << scene.lights.size() - size_t(e.spotLights) << " point light(s), " << e.spotLights << " spot light(s), " << e.areaEmitters
              << " area emitter object(s)\n"
              << "\neffects the scene calls for:\n"
              << "  glossy materials:  " << joined(e.glossyMaterials) << (e.glossy() ? " -> radiance (SH) records" : " -> irradiance records only") << "\n"
              << "  moving objects:    " << joined(e.movingObjects) << "\n"
              << "  moving lights:     " << (e.lightsMove() ? "yes" : "no") << " (" << e.movingEmitters.size() << " emitter object(s), "
              << e.movingPointLights << " point or spot light(s))\n"
              << "  moving camera:     " << (e.cameraMoves ? "yes" : "no") << "\n"
              << "  lighting changes:  " << (e.lightingChanges() ? "yes -> temporal record updates" : "no -> records never expire") << "\n"
              << "  temporal (auto):   " << temporalModeNames().name(planTemporal(TemporalMode::Auto, e.lightingChanges(), scene.frames).mode) << " -- "
              << planTemporal(TemporalMode::Auto, e.lightingChanges(), scene.frames).why << "\n"
              << "  emitters:          " << (e.hasLight() ? "yes" : "none (the image is black)") << "\n";
}

int infoCommand(const std::vector<std::string> &argv) {
    const ParsedArgs args = parseArgs(infoSpec(), argv);
    if (printHelpIfAsked(infoSpec(), args)) return 0;
    const Scene scene = loadScene(args.positionals[0], sceneOptions(args, "trc info"));
    printSceneMessages(scene);
    RenderJob job;
    for (const char *name : kPlanOptions)
        if (auto t = commandLineText(args, name, "trc info")) renderOption(name).value.parse(*t, scene, job);
    const PlanSettings &settings = job.cache.plan;
    const std::vector<MaterialPlan> plan = planMaterials(scene, settings);
    const nlohmann::json d = describe(scene, plan);
    if (args.has("json")) {
        std::cout << d.dump(2) << "\n";
    } else {
        printText(scene, d);
        printPlan(plan, settings);
    }
    return 0;
}

} // namespace trc

#include "apps/render/render_settings.h"

#include "apps/render/render_options.h"
#include "core/util/error.h"

#include <algorithm>
#include <iostream>

namespace trc {

const CommandSpec &renderCommandSpec() {
    static const CommandSpec spec = [] {
        CommandSpec s{"render",
                      "SCENE.json|SCENE.gltf|SCENE.glb [options]",
                      "Renders the frames of an animated scene to OUT/frame_NNNN.exr (linear RGB float, with\n"
                      "the denoiser layers albedo.R/G/B and normal.X/Y/Z), OUT/frame_NNNN.png (sRGB preview)\n"
                      "and OUT/stats.json. Options not given on the\n"
                      "command line come from the scene's \"render\" block, then from the defaults below.",
                      {},
                      1};
        for (const RenderOption &o : renderOptions()) s.options.push_back(optionSpec(o));
        return s;
    }();
    return spec;
}

namespace {

/// The options a scene's "render" block may set, in the table's order.
std::vector<std::string> sceneKeys() {
    std::vector<std::string> keys;
    for (const RenderOption &o : renderOptions())
        if (o.origin == OptionOrigin::CommandLineOrScene) keys.push_back(o.name);
    return keys;
}

/// Throws InputError for a key of the scene's "render" block that is not one of sceneKeys().
void checkSceneKeys(const Scene &scene) {
    const std::vector<std::string> keys = sceneKeys();
    for (auto it = scene.renderDefaults.begin(); it != scene.renderDefaults.end(); ++it) {
        if (std::find(keys.begin(), keys.end(), it.key()) != keys.end()) continue;
        std::string known;
        for (const std::string &k : keys) known += (known.empty() ? "" : ", ") + k;
        throw InputError(scene.path + ": render." + it.key() + ": unknown key (known: " + known + ")");
    }
}

/// The option's text from the command line, else (where the scene may set it) from the scene's render block.
std::optional<OptionText> lookup(const Scene &scene, const ParsedArgs &args, const RenderOption &option) {
    if (auto t = commandLineText(args, option.name, "trc render")) return t;
    const auto &block = scene.renderDefaults;
    if (option.origin != OptionOrigin::CommandLineOrScene || !block.contains(option.name)) return std::nullopt;
    const nlohmann::json &v = block.at(option.name);
    const std::string where = scene.path + ": render." + option.name;
    if (v.is_string()) return OptionText{v.get<std::string>(), where};
    if (v.is_number_integer() || v.is_number_float()) return OptionText{v.dump(), where};
    throw InputError(where + ": expected a number or a string, got " + std::string(v.type_name()));
}

/// The job before any option: the scene's resolution and frames, out/<scene name>.
RenderJob sceneJob(const Scene &scene) {
    RenderJob job;
    job.render.width = scene.width;
    job.render.height = scene.height;
    job.lastFrame = scene.frames - 1;
    job.outDir = "out/" + scene.name;
    job.render.pt.lightSamples = 0; // --light-samples auto until finish()
    return job;
}

/// The checks across options, and the settings that follow from others.
void finish(RenderJob &job) {
    CacheModeSettings &d = job.cache;
    if (d.gather.maxSpacing < d.gather.minSpacing) throw InputError("trc render: --max-spacing must be >= --min-spacing");
    d.radianceCache = d.cache;
    if (job.render.pt.lightSamples == 0) job.render.pt.lightSamples = job.mode == RenderMode::Pt ? 1 : cacheLightSamples(d.cache.accuracy);
    // Gather rays see B - 1 further bounces, so diffuse mode with B bounces matches pt with B.
    d.gather.pathTracing = job.render.pt;
    d.gather.pathTracing.bounces = std::max(0, job.render.pt.bounces - 1);
}

} // namespace

SceneOptions sceneOptions(const ParsedArgs &args, const char *command) {
    RenderJob job;
    const Scene none;
    for (const char *name : kSceneLoadOptions)
        if (auto t = commandLineText(args, name, command)) renderOption(name).value.parse(*t, none, job);
    return SceneOptions{job.fps, job.camera, job.defaultCamera, job.defaultLight};
}

void printSceneMessages(const Scene &scene) {
    for (const std::string &w : scene.warnings) std::cerr << "trc: warning: " << w << "\n";
    for (const std::string &n : scene.notes) std::cerr << "trc: note: " << n << "\n";
}

RenderJob resolveRenderJob(const Scene &scene, const ParsedArgs &args) {
    checkSceneKeys(scene);
    RenderJob job = sceneJob(scene);
    for (const RenderOption &o : renderOptions())
        if (auto t = lookup(scene, args, o)) o.value.parse(*t, scene, job);
    finish(job);
    return job;
}

nlohmann::json RenderJob::toJson(int effectiveThreads) const {
    RenderJob shown = *this;
    shown.threads = effectiveThreads;
    return optionsJson(shown);
}

nlohmann::json RenderJob::resultSettings() const { return optionsJson(*this, OptionEffect::Result); }

} // namespace trc

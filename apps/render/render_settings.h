// The effective settings of `trc render`: command-line options win over the
// scene's "render" block, which wins over the built-in defaults.
#pragma once

#include "apps/cli/options.h"
#include "core/render/renderer.h"
#include "core/scene/scene.h"
#include "radiance/modes/cache_frame.h"
#include "radiance/plan/render_mode.h"
#include "radiance/temporal/temporal.h"

#include <nlohmann/json.hpp>

#include <string>

namespace trc {

struct RenderJob {
    RenderMode mode = RenderMode::Auto; ///< --mode, default auto: simulate only what the scene calls for
    RenderSettings render;
    CacheModeSettings cache;           ///< settings of the cache modes (diffuse, radiance)
    TemporalSettings temporal;         ///< record reuse across frames in the cache modes
    std::string debugRecords;          ///< PNG path for record positions, empty = none
    int firstFrame = 0, lastFrame = 0; ///< inclusive
    int threads = 0;          ///< 0 = all hardware threads
    std::string outDir;
    float exposure = 0.0f;    ///< PNG preview exposure in stops
    bool quiet = false;
    bool resume = false;      ///< continue OUT/checkpoint.trc
    std::string recordsOut;   ///< interpolated temporal: run pass 1 only and write its records file here
    std::string recordsIn;    ///< interpolated temporal: shade --frames from this records file (pass 2 only)
    bool dryRun = false;      ///< print what the job is (JSON) and render nothing
    double fps = 24.0;        ///< glTF scenes: the rate their animations are sampled at (SceneOptions::fps)
    std::string camera;       ///< glTF scenes: the camera by name, empty = the first perspective one
    bool defaultCamera = false; ///< glTF scenes: frame the bounds where the file has no perspective camera
    bool defaultLight = false;  ///< glTF scenes: add a point light where the file has no light and no emitter

    /// stats.json's "settings": every option the table gives a key there, with the threads the job runs on.
    nlohmann::json toJson(int effectiveThreads) const;
    /// The settings that change the pixels (the table's OptionEffect::Result): a checkpoint's key.
    nlohmann::json resultSettings() const;
};

/// trc render's command line: the option table's (apps/render/render_options.h).
const CommandSpec &renderCommandSpec();

/// The render options that loading a scene takes (glTF: --fps, --camera, --default-camera, --default-light): trc info,
/// compare and export take them too.
inline const char *const kSceneLoadOptions[] = {"fps", "camera", "default-camera", "default-light"};

/// What loading the scene takes from the command line (kSceneLoadOptions), read before the scene is; errors name command.
SceneOptions sceneOptions(const ParsedArgs &args, const char *command = "trc render");

/// The scene's warnings ("trc: warning: ...") and notes ("trc: note: ...") on stderr, one line each.
void printSceneMessages(const Scene &scene);

/// Resolves and validates every setting; throws InputError naming the option
/// ("trc render: --spp: ...") or the scene key ("scene.json: render.spp: ...").
RenderJob resolveRenderJob(const Scene &scene, const ParsedArgs &args);

/// The stats.json fields a cache mode adds to a frame.
nlohmann::json cacheFrameJson(const CacheFrameStats &s);

/// The shading plan of a cache mode (diffuse or radiance); radiance builds the BRDF SH tables.
ShadingPlan shadingPlanFor(RenderMode mode, const Scene &scene, const CacheModeSettings &cs);

} // namespace trc

// The effective settings of `trc render`: command-line options win over the
// scene's "render" block, which wins over the built-in defaults.
#pragma once

#include "apps/options.h"
#include "core/renderer.h"
#include "core/scene.h"
#include "radiance/diffuse_mode.h"

#include <nlohmann/json.hpp>

#include <string>

namespace trc {

struct RenderJob {
    std::string mode = "pt";  ///< pt | diffuse | radiance | auto
    RenderSettings render;
    DiffuseModeSettings diffuse;       ///< cache settings of --mode diffuse
    std::string debugRecords;          ///< PNG path for record positions, empty = none
    int firstFrame = 0, lastFrame = 0; ///< inclusive
    int threads = 0;          ///< 0 = all hardware threads
    std::string outDir;
    float exposure = 0.0f;    ///< PNG preview exposure in stops
    bool quiet = false;

    nlohmann::json toJson(int effectiveThreads) const;
};

const CommandSpec &renderCommandSpec();

/// Resolves and validates every setting; throws InputError naming the option
/// ("trc render: --spp: ...") or the scene key ("scene.json: render.spp: ...").
RenderJob resolveRenderJob(const Scene &scene, const ParsedArgs &args);

} // namespace trc

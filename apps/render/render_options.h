// The options of `trc render`, each declared once (as pbrt's GetOneInt(name, default) and Tungsten's
// fromJson/toJson pair a setting's name with its parsing and printing): its name, placeholder and help,
// whether a scene's "render" block may set it, its key in stats.json, and how its value goes into a
// RenderJob and comes back out. --help, the scene's render keys, resolveRenderJob, RenderJob::toJson and
// RenderJob::resultSettings all come from this table; the defaults --help shows are RenderJob{}'s values.
#pragma once

#include "apps/render/render_settings.h"

#include <functional>
#include <optional>

namespace trc {

/// A setting's text and where it came from, for messages ("trc render: --spp" or "scene.json: render.spp").
struct OptionText {
    std::string text, where;
};

/// How an option's value goes into a RenderJob and back out of it.
struct OptionValue {
    /// Reads text.text into the job; throws InputError naming text.where. The scene bounds --frames.
    std::function<void(const OptionText &text, const Scene &scene, RenderJob &job)> parse;
    /// The job's value as stats.json has it; RenderJob{}'s is --help's default.
    std::function<nlohmann::json(const RenderJob &job)> print;
};

enum class OptionOrigin {
    CommandLine,        ///< the command line only
    CommandLineOrScene, ///< the command line, else the scene's "render" block
};

enum class OptionEffect {
    Result, ///< it changes the pixels: part of a checkpoint's key (RenderJob::resultSettings)
    Run,    ///< how or where the job runs
};

struct RenderOption {
    std::string name;    ///< --name on the command line, render.name in a scene
    std::string metavar; ///< the value's placeholder in --help; empty for a flag
    std::string help;
    OptionOrigin origin;
    const char *json; ///< its key in stats.json's "settings"; nullptr: not there
    OptionEffect effect;
    OptionValue value;
    std::string specialDefault = {}; ///< --help's default where RenderJob{}'s value is not it (the scene's, the machine's)
};

/// Every option of trc render, in --help's order.
const std::vector<RenderOption> &renderOptions();

/// The option called name; std::logic_error (a bug) when there is none.
const RenderOption &renderOption(const std::string &name);

/// The option's --help line; its default is its special default, else RenderJob{}'s value (none for a flag).
OptionSpec optionSpec(const RenderOption &option);

/// The option's text on the command line of `command` ("trc render"), if it was given.
std::optional<OptionText> commandLineText(const ParsedArgs &args, const std::string &name, const std::string &command);

/// stats.json's "settings" of the job: every option with a key there, or only those that change the pixels.
nlohmann::json optionsJson(const RenderJob &job, OptionEffect only);
/// delta_t_max as the settings write it: frames, "inf" (kNever) or "auto" (kAutoLifespan).
nlohmann::json maxLifespanJson(int maxLifespan);
nlohmann::json optionsJson(const RenderJob &job);

} // namespace trc

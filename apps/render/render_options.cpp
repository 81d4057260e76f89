#include "apps/render/render_options.h"

#include "core/util/error.h"

#include <cstdio>
#include <stdexcept>

namespace trc {

namespace {

// A field is a generic lambda giving a reference into a job, const or not: [](auto &j) -> auto & { return j.render.spp; }.

/// A field's value, parsed from the text alone, and printed as it is.
template <class Field, class Parse> OptionValue value(Field field, Parse parse) {
    return {[=](const OptionText &t, const Scene &, RenderJob &j) { field(j) = parse(t); }, [=](const RenderJob &j) -> nlohmann::json { return field(j); }};
}

template <class Field> OptionValue integer(int minValue, int maxValue, Field field) {
    return value(field, [=](const OptionText &t) { return parseInt(t.text, t.where, minValue, maxValue); });
}

/// A positive finite number.
template <class Field> OptionValue positive(Field field) {
    return value(field, [](const OptionText &t) {
        const float v = parseFloat(t.text, t.where);
        if (!(v > 0.0f)) throw InputError(t.where + ": must be > 0 (got '" + t.text + "')");
        return v;
    });
}

/// A number in (0, 1).
template <class Field> OptionValue fraction(Field field) {
    return value(field, [](const OptionText &t) {
        const double v = parseFloat(t.text, t.where);
        if (!(v > 0.0 && v < 1.0)) throw InputError(t.where + ": must be in (0, 1) (got '" + t.text + "')");
        return v;
    });
}

template <class Field> OptionValue number(Field field) {
    return value(field, [](const OptionText &t) { return parseFloat(t.text, t.where); });
}

/// A sample count (1..1024), or auto: 0 until finish() resolves it (printed "auto").
template <class Field> OptionValue countOrAuto(Field field) {
    return {[=](const OptionText &t, const Scene &, RenderJob &j) {
                if (t.text == "auto") {
                    field(j) = 0;
                    return;
                }
                try {
                    field(j) = parseInt(t.text, t.where, 1, 1024);
                } catch (const InputError &) {
                    throw InputError(t.where + ": expected an integer in [1, 1024] or auto (got '" + t.text + "')");
                }
            },
            [=](const RenderJob &j) -> nlohmann::json {
                if (field(j) == 0) return "auto";
                return field(j);
            }};
}

/// A lifespan cap in frames (1..100000), or inf: kNever, no cap (printed "inf").
} // namespace

nlohmann::json maxLifespanJson(int maxLifespan) {
    if (maxLifespan == kNever) return "inf";
    if (maxLifespan == kAutoLifespan) return "auto";
    return maxLifespan;
}

namespace {

template <class Field> OptionValue lifespanCap(Field field) {
    return {[=](const OptionText &t, const Scene &, RenderJob &j) {
                field(j) = t.text == "inf" ? kNever : t.text == "auto" ? kAutoLifespan : parseInt(t.text, t.where, 1, 100000);
            },
            [=](const RenderJob &j) -> nlohmann::json { return maxLifespanJson(field(j)); }};
}

template <class Field> OptionValue unsigned64(Field field) {
    return value(field, [](const OptionText &t) { return parseUInt64(t.text, t.where); });
}

template <class Field> OptionValue text(Field field) {
    return value(field, [](const OptionText &t) { return t.text; });
}

/// A directory name, not empty.
template <class Field> OptionValue directory(Field field) {
    return value(field, [](const OptionText &t) {
        if (t.text.empty()) throw InputError(t.where + ": empty directory name");
        return t.text;
    });
}

/// A flag: true when given.
template <class Field> OptionValue flag(Field field) {
    return value(field, [](const OptionText &) { return true; });
}

/// One of the names of an enumeration (or of a bool), printed by its name.
template <class E, class Field> OptionValue choice(const EnumNames<E> &names, Field field) {
    const EnumNames<E> *table = &names;
    return {[=](const OptionText &t, const Scene &, RenderJob &j) { field(j) = table->parse(t.text, t.where); },
            [=](const RenderJob &j) -> nlohmann::json { return table->name(field(j)); }};
}

/// --frames A:B or A, within the scene's frames.
OptionValue frames() {
    return {[](const OptionText &t, const Scene &scene, RenderJob &j) {
                const size_t colon = t.text.find(':');
                const int maxFrame = scene.frames - 1;
                if (colon == std::string::npos) {
                    j.firstFrame = j.lastFrame = parseInt(t.text, t.where, 0, maxFrame);
                    return;
                }
                j.firstFrame = parseInt(t.text.substr(0, colon), t.where + " (first frame)", 0, maxFrame);
                j.lastFrame = parseInt(t.text.substr(colon + 1), t.where + " (last frame)", j.firstFrame, maxFrame);
            },
            [](const RenderJob &j) { return nlohmann::json::array({j.firstFrame, j.lastFrame}); }};
}

/// --fps: frames per second in (0, 1000].
template <class Field> OptionValue framesPerSecond(Field field) {
    return value(field, [](const OptionText &t) {
        const double v = parseFloat(t.text, t.where);
        if (!(v > 0.0 && v <= 1000.0)) throw InputError(t.where + ": must be in (0, 1000] (got '" + t.text + "')");
        return v;
    });
}

/// --resolution WxH.
OptionValue resolution() {
    return {[](const OptionText &t, const Scene &, RenderJob &j) {
                const size_t x = t.text.find('x');
                if (x == std::string::npos) throw InputError(t.where + ": expected WxH, e.g. 320x240 (got '" + t.text + "')");
                j.render.width = parseInt(t.text.substr(0, x), t.where + " (width)", 1, 16384);
                j.render.height = parseInt(t.text.substr(x + 1), t.where + " (height)", 1, 16384);
            },
            [](const RenderJob &j) { return nlohmann::json::array({j.render.width, j.render.height}); }};
}

/// A printed value as --help shows it: strings bare, numbers in their shortest form ("0.05", not 0.05000000074505806).
std::string helpText(const nlohmann::json &v) {
    if (v.is_string()) return v.get<std::string>();
    if (!v.is_number_float()) return v.dump();
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v.get<double>());
    return buf;
}

constexpr OptionOrigin kCommandLine = OptionOrigin::CommandLine, kScene = OptionOrigin::CommandLineOrScene;
constexpr OptionEffect kResult = OptionEffect::Result, kRun = OptionEffect::Run;

std::vector<RenderOption> makeRenderOptions() {
    return {
        {"out", "DIR", "output directory", kCommandLine, "out", kRun, directory([](auto &j) -> auto & { return j.outDir; }), "out/<scene name>"},
        {"mode", "MODE", renderModeNames().list(" | ") + " (auto: radiance where the scene has glossy materials, else diffuse)", kScene, "mode", kResult,
         choice(renderModeNames(), [](auto &j) -> auto & { return j.mode; })},
        {"spp", "N", "samples per pixel (stratified, box filter)", kScene, "spp", kResult, integer(1, 1 << 20, [](auto &j) -> auto & { return j.render.spp; })},
        {"bounces", "B", "indirect bounces; 0 = direct light only (Mitsuba max_depth = B + 2)", kScene, "bounces", kResult,
         integer(0, 1000, [](auto &j) -> auto & { return j.render.pt.bounces; })},
        {"mis", onOffNames().list("|"), "pt: combine light and BSDF sampling by the power heuristic, or light sampling only", kScene, "mis", kResult,
         choice(onOffNames(), [](auto &j) -> auto & { return j.render.pt.mis; })},
        {"rr-depth", "N", "pt: Russian roulette from bounce N on", kScene, "rr_depth", kResult, integer(1, 1000, [](auto &j) -> auto & { return j.render.pt.rrDepth; })},
        {"light-samples", "N|auto", "area-light samples (shadow rays) per shading point", kScene, "light_samples", kResult,
         countOrAuto([](auto &j) -> auto & { return j.render.pt.lightSamples; }), "auto: 1 in pt, round(4/a) within 1..16 in the cache modes"},
        {"accuracy", "A", "cache modes: record accuracy a (smaller = more records); kappa = 1/a", kScene, "accuracy", kResult,
         positive([](auto &j) -> auto & { return j.cache.cache.accuracy; })},
        {"hemisphere", "M", "cache modes: gather strata M x round(pi M) per record (radiance records: M >= the SH order)", kScene, "hemisphere", kResult,
         integer(1, 256, [](auto &j) -> auto & { return j.cache.gather.hemisphere; })},
        {"min-spacing", "F", "cache modes: smallest record radius, in pixel footprints", kScene, "min_spacing", kResult,
         positive([](auto &j) -> auto & { return j.cache.gather.minSpacing; })},
        {"max-spacing", "F", "cache modes: largest record radius, in pixel footprints", kScene, "max_spacing", kResult,
         positive([](auto &j) -> auto & { return j.cache.gather.maxSpacing; })},
        {"weight", weightKindNames().list("|"), "cache modes: Tabellion-Lamorlette kappa-max weight or Ward's 1988 weight", kScene, "weight", kResult,
         choice(weightKindNames(), [](auto &j) -> auto & { return j.cache.cache.weight; })},
        {"lookup-spread", "S", "cache modes: lookups weigh the records as at accuracy a S, each reaching S times as far (placement keeps a): more records blend", kScene,
         "lookup_spread", kResult, positive([](auto &j) -> auto & { return j.cache.cache.lookupSpread; })},
        {"lookups", lookupRateNames().list("|"),
         "cache modes: interpolate the caches once per pixel and surface (the pixel's other samples there reuse it) or at every sample", kScene, "lookups",
         kResult, choice(lookupRateNames(), [](auto &j) -> auto & { return j.cache.lookups; })},
        {"sh-order", "N", "radiance: the SH order of radiance records (1..30); with --sh-order-policy lowest the highest they may use", kScene, "sh_order", kResult,
         integer(1, 30, [](auto &j) -> auto & { return j.cache.plan.maxOrder; })},
        {"sh-tolerance", "T", "radiance, policy lowest: largest band-limit error a radiance record may leave", kScene, "sh_tolerance", kResult,
         fraction([](auto &j) -> auto & { return j.cache.plan.tolerance; })},
        {"sh-order-policy", shOrderPolicyNames().list("|"),
         "radiance: records of --sh-order for every glossy material, or each one's lowest order within the tolerance (else its glossy term sampled)", kScene,
         "sh_order_policy", kResult, choice(shOrderPolicyNames(), [](auto &j) -> auto & { return j.cache.plan.policy; })},
        {"temporal", "MODE",
         "cache modes: " + temporalModeNames().list(" | ") + " (auto: off for one frame, records that never expire where only the camera moves, else interpolated)", kScene,
         "temporal", kResult, choice(temporalModeNames(), [](auto &j) -> auto & { return j.temporal.mode; })},
        {"temporal-accuracy", "A", "temporal: a^t, the largest relative change of light a record may see in its life", kScene, "temporal_accuracy", kResult,
         positive([](auto &j) -> auto & { return j.temporal.accuracy; })},
        {"max-lifespan", "N|inf|auto", "temporal: delta_t_max, the longest life of a record in frames, or inf: no cap (change detection ends lives)", kScene,
         "max_lifespan", kResult, lifespanCap([](auto &j) -> auto & { return j.temporal.maxLifespan; }),
         "auto: " + std::to_string(kInterpolatedLifespan) + " in interpolated mode (pass 2 waits for the lives in a frame to end: the cap bounds the frames of records a sequence holds), else inf"},
        {"change-detection", onOffNames().list("|"),
         "temporal: end a record's life at the frame anything that moves can have changed its light (objects entering its view or its hits' shadow "
         "rays, motions that start, stop or jump, lights that appear); the camera never does",
         kScene, "change_detection", kResult, choice(onOffNames(), [](auto &j) -> auto & { return j.temporal.detectChanges; })},
        {"temporal-tau", tauKindNames().list("|"),
         "temporal: a radiance record's change as that of the irradiance it implies, the relative L2 change of its coefficients, or the largest "
         "relative change of one SH band's coefficients (irradiance records always use their irradiance)", kScene, "temporal_tau", kResult,
         choice(tauKindNames(), [](auto &j) -> auto & { return j.temporal.tau; })},
        {"debug-records", "OUT.png",
         "cache modes: draw the records of the last frame over its image (per frame: irradiance red, radiance blue; temporal: green long to red short life)",
         kCommandLine, nullptr, kRun, text([](auto &j) -> auto & { return j.debugRecords; })},
        {"frames", "A:B", "frames A through B inclusive, or one frame A", kScene, "frames", kResult, frames(), "all"},
        {"fps", "F", "glTF scenes: sample the animations at F frames per second (frame f at the animations' start + f/F; the scene has "
         "floor(duration * F) + 1 frames)", kCommandLine, "fps", kResult, framesPerSecond([](auto &j) -> auto & { return j.fps; })},
        {"camera", "NAME", "glTF scenes: the camera (or camera node) of this name", kCommandLine, "camera", kResult,
         text([](auto &j) -> auto & { return j.camera; }), "the first perspective camera"},
        {"default-camera", "",
         "glTF scenes: a file with no perspective camera gets one that frames its frame-0 bounds, looking down -Z (docs/scene-format.md, glTF)",
         kCommandLine, "default_camera", kResult, flag([](auto &j) -> auto & { return j.defaultCamera; })},
        {"default-light", "",
         "glTF scenes: a file with no light and no emitter gets one point light at the default camera's eye (docs/scene-format.md, glTF)",
         kCommandLine, "default_light", kResult, flag([](auto &j) -> auto & { return j.defaultLight; })},
        {"resolution", "WxH", "image size", kCommandLine, "resolution", kResult, resolution(), "the scene's"},
        {"threads", "N", "render threads", kCommandLine, "threads", kRun, integer(0, 4096, [](auto &j) -> auto & { return j.threads; }), "0 = all cores"},
        {"seed", "S", "random seed; the same seed gives the same pixels", kScene, "seed", kResult, unsigned64([](auto &j) -> auto & { return j.render.seed; })},
        {"noise", noiseKindNames().list("|"), "pixel samples: the same in every frame (noise does not flicker) or fresh per frame", kScene, "noise", kResult,
         choice(noiseKindNames(), [](auto &j) -> auto & { return j.render.noise; })},
        {"exposure", "STOPS", "exposure of the PNG previews (EXR stays linear)", kScene, "exposure", kResult, number([](auto &j) -> auto & { return j.exposure; })},
        {"resume", "",
         "continue the interrupted render in OUT from its last completed frame (OUT/checkpoint.trc, written after every frame); the same settings are "
         "required, and the result is the same as an uninterrupted run's",
         kCommandLine, nullptr, kRun, flag([](auto &j) -> auto & { return j.resume; })},
        {"records-out", "FILE",
         "temporal two-pass (interpolated): run pass 1 only over --frames (record placement, lifespans, chains) and write its records file "
         "(versioned, atomically) for --records-in; no frame is shaded",
         kCommandLine, nullptr, kRun, text([](auto &j) -> auto & { return j.recordsOut; })},
        {"records-in", "FILE",
         "temporal two-pass (interpolated): shade --frames (within the file's) from the records file of --records-out, bit-identical to a whole "
         "run; a file of another scene or settings is refused",
         kCommandLine, nullptr, kRun, text([](auto &j) -> auto & { return j.recordsIn; })},
        {"dry-run", "",
         "print what the job is as JSON on stdout (frames, resolved mode, whether it is temporal two-pass, independent frames or one sequential "
         "run, scene hash, settings) and render nothing",
         kCommandLine, nullptr, kRun, flag([](auto &j) -> auto & { return j.dryRun; })},
        {"quiet", "", "no progress on stderr", kCommandLine, "quiet", kRun, flag([](auto &j) -> auto & { return j.quiet; })},
    };
}

} // namespace

const std::vector<RenderOption> &renderOptions() {
    static const std::vector<RenderOption> options = makeRenderOptions();
    return options;
}

const RenderOption &renderOption(const std::string &name) {
    for (const RenderOption &o : renderOptions())
        if (o.name == name) return o;
    throw std::logic_error("no trc render option --" + name);
}

OptionSpec optionSpec(const RenderOption &option) {
    std::string defaultText = option.specialDefault;
    if (defaultText.empty() && !option.metavar.empty()) defaultText = helpText(option.value.print(RenderJob{}));
    return {option.name, option.metavar, defaultText, option.help};
}

std::optional<OptionText> commandLineText(const ParsedArgs &args, const std::string &name, const std::string &command) {
    if (auto v = args.get(name)) return OptionText{*v, command + ": --" + name};
    return std::nullopt;
}

nlohmann::json optionsJson(const RenderJob &job, OptionEffect only) {
    nlohmann::json j = nlohmann::json::object();
    for (const RenderOption &o : renderOptions())
        if (o.json && o.effect == only) j[o.json] = o.value.print(job);
    return j;
}

nlohmann::json optionsJson(const RenderJob &job) {
    nlohmann::json j = optionsJson(job, OptionEffect::Result);
    j.update(optionsJson(job, OptionEffect::Run));
    return j;
}

} // namespace trc

#include "apps/commands.h"
#include "apps/render_settings.h"

#include "core/accel.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/stats.h"
#include "core/threads.h"
#include "radiance/effects.h"
#include "radiance/temporal_cache.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace trc {

static std::string frameName(const std::string &dir, int frame, const char *ext) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.%s", frame, ext);
    return (std::filesystem::path(dir) / name).string();
}

static void makeOutputDir(const std::string &dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir)) throw InputError("trc render: --out: cannot create directory " + dir + (ec ? " (" + ec.message() + ")" : ""));
}

/// The mode that runs: `auto` takes radiance where the scene has glossy materials, else diffuse.
static std::string effectiveMode(const std::string &mode, const Effects &effects) {
    return mode == "auto" ? (effects.glossy() ? "radiance" : "diffuse") : mode;
}

/// A 3x3 dot at a world point's image position.
static void drawDot(Image &out, const Camera &camera, const Point3f &p, const Color3f &colour) {
    float px, py;
    if (!camera.project(p, px, py)) return;
    const int x = int(px), y = int(py);
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            if (x + dx >= 0 && x + dx < out.width && y + dy >= 0 && y + dy < out.height) out.at(x + dx, y + dy) = colour;
}

/// Dots at the records' image positions over a copy of the image: irradiance records red, radiance records blue.
static Image drawRecords(const Image &image, const Camera &camera, const FrameRecords &records) {
    Image out = image;
    for (const IrradianceRecord &r : records.irradiance) drawDot(out, camera, r.p, Color3f(1.0f, 0.0f, 0.0f));
    for (const RadianceRecord &r : records.radiance) drawDot(out, camera, r.p, Color3f(0.0f, 0.3f, 1.0f));
    return out;
}

/// Dots at the alive records' image positions coloured by lifespan: green long (max or never expiring) to red short.
static Image drawLifespans(const Image &image, const Camera &camera, const std::vector<RecordLife> &lives, int maxLifespan) {
    Image out = image;
    for (const RecordLife &r : lives) {
        const float s = r.lifespan == 0 ? 1.0f : float(r.lifespan - 1) / float(std::max(1, maxLifespan - 1));
        drawDot(out, camera, r.p, Color3f(1.0f - s, s, 0.0f));
    }
    return out;
}

/// The stats.json fields of a temporal frame: the records' lives and the cache-mode fields.
static nlohmann::json temporalFrameJson(const TemporalFrameStats &ts) {
    nlohmann::json j = cacheFrameJson(ts.cache);
    j["records_created"] = ts.created;
    j["records_replaced"] = ts.replaced;
    j["records_alive"] = ts.alive;
    j["records_expired"] = ts.expired;
    j["lifespan_histogram"] = ts.lifespanHistogram;
    j["records_never_expiring"] = ts.neverExpire;
    j["seconds_estimate"] = ts.secondsEstimate;
    return j;
}

/// The stats.json fields of one cache's lookups.
static nlohmann::json lookupJson(const CacheLookups &l) {
    return {{"lookups", l.lookups},
            {"mean_records_per_lookup", l.lookups ? double(l.recordsUsed) / double(l.lookups) : 0.0},
            {"fallbacks", l.fallbacks},
            {"thread_seconds", l.seconds}};
}

nlohmann::json cacheFrameJson(const CacheFrameStats &s) {
    const uint64_t created = s.recordsCreated + s.radianceRecordsCreated;
    return {{"records_created", created},
            {"records_alive", created},
            {"irradiance_records", s.recordsCreated},
            {"radiance_records", s.radianceRecordsCreated},
            {"records_gathered", s.candidatesComputed},
            {"pixels_needing_record", s.pixels ? double(created) / double(s.pixels) : 0.0},
            {"irradiance_lookups", lookupJson(s.lookups.irradiance)},
            {"radiance_lookups", lookupJson(s.lookups.radiance)},
            {"sh_rotations", s.lookups.rotations},
            {"thread_seconds_sh_rotation", s.lookups.rotationSeconds},
            {"thread_seconds_sh_projection", s.radianceTimes.projection},
            {"thread_seconds_sh_gradients", s.radianceTimes.gradients},
            {"samples_by_path", {{"irradiance", s.lookups.samplesIrradiance}, {"radiance", s.lookups.samplesRadiance}, {"sampled", s.lookups.samplesSampled}}},
            {"seconds_records", s.secondsRecords},
            {"seconds_shading", s.secondsShading},
            {"record_rays", {{"camera", s.recordRays.camera}, {"shadow", s.recordRays.shadow}, {"indirect", s.recordRays.indirect}}}};
}

ShadingPlan shadingPlanFor(const std::string &mode, const Scene &scene, const CacheModeSettings &cs) {
    return mode == "radiance" ? radianceShadingPlan(scene, planMaterials(scene, cs.plan), cs.gather) : diffuseShadingPlan(scene);
}

int renderCommand(const std::vector<std::string> &argv) {
    const ParsedArgs args = parseArgs(renderCommandSpec(), argv);
    if (printHelpIfAsked(renderCommandSpec(), args)) return 0;
    const Scene scene = loadScene(args.positionals[0]);
    const RenderJob job = resolveRenderJob(scene, args);
    const Effects effects = analyzeEffects(scene);
    const std::string mode = effectiveMode(job.mode, effects);
    for (const std::string &w : scene.warnings) std::cerr << "trc: warning: " << w << "\n";

    const RenderThreads threads(job.threads);
    Accel accel(scene);
    const auto tPlan = std::chrono::steady_clock::now();
    const ShadingPlan plan = mode == "pt" ? ShadingPlan() : shadingPlanFor(mode, scene, job.cache);
    const double planSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tPlan).count();
    makeOutputDir(job.outDir); // only now: bad input leaves nothing behind

    nlohmann::json stats = {{"trc_version", TRC_VERSION},
                            {"scene", scene.path},
                            {"settings", job.toJson(threads.count())},
                            {"mode", mode},
                            {"effects", effects.toJson()},
                            {"seconds_shading_plan", planSeconds},
                            {"frames", nlohmann::json::array()}};
    const auto start = std::chrono::steady_clock::now();
    const int count = job.lastFrame - job.firstFrame + 1;
    const bool cached = mode != "pt";
    const TemporalPlan temporal = cached ? planTemporal(job.temporal.mode, effects.lightingChanges(), count) : TemporalPlan{TemporalMode::Off, false, "pt"};
    if (cached) stats["temporal"] = {{"mode", temporalModeName(temporal.mode)}, {"never_expire", temporal.neverExpire}, {"why", temporal.why}};
    // Writes one frame's images and its stats.json entry (stats.json is rewritten after every frame).
    auto writeFrame = [&](int f, const FrameResult &result, double seconds, nlohmann::json extra, const Image *debug) {
        if (debug && !job.debugRecords.empty() && f == job.lastFrame) writePng(*debug, job.debugRecords, job.exposure);
        writeExr(result.image, frameName(job.outDir, f, "exr"));
        writePng(result.image, frameName(job.outDir, f, "png"), job.exposure);
        nlohmann::json frame = {{"frame", f},
                                {"seconds", seconds},
                                {"rays", {{"camera", result.rays.camera}, {"shadow", result.rays.shadow}, {"indirect", result.rays.indirect}}},
                                {"invalid_samples", result.invalidSamples}};
        frame.update(extra);
        stats["frames"].push_back(frame);
        stats["total_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        stats["peak_rss_mb"] = peakRssMb();
        writeTextAtomically((std::filesystem::path(job.outDir) / "stats.json").string(), stats.dump(2) + "\n");
    };
    if (cached && temporal.mode != TemporalMode::Off) {
        TemporalJob tj{job.firstFrame, job.lastFrame, job.render, job.cache, job.temporal, temporal.mode, temporal.neverExpire, effects.lightsMove(), job.quiet};
        renderTemporalSequence(accel, plan, tj, [&](int f, const FrameResult &result, const TemporalFrameStats &ts, const std::vector<RecordLife> &lives) {
            const Image debug = job.debugRecords.empty() ? Image() : drawLifespans(result.image, frameCamera(scene, f, job.render), lives, job.temporal.maxLifespan);
            writeFrame(f, result, ts.cache.secondsRecords + ts.secondsEstimate + ts.cache.secondsShading, temporalFrameJson(ts), &debug);
        });
    } else {
        const int tiles = tileCount(job.render.width, job.render.height);
        for (int f = job.firstFrame; f <= job.lastFrame; ++f) {
            const int index = f - job.firstFrame;
            const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::string label = "frame " + std::to_string(f) + " (" + std::to_string(index + 1) + "/" + std::to_string(count) + ")";
            if (index > 0) label += ", sequence ETA " + std::to_string(int(elapsed / index * (count - index) + 0.5)) + "s";
            ProgressReporter progress(uint64_t(tiles), label, job.quiet);
            CacheFrameStats cacheStats;
            FrameRecords records;
            const FrameResult result = cached ? renderCacheFrame(accel, f, job.render, job.cache, plan, &progress, cacheStats, &records)
                                              : renderFrame(accel, f, job.render, &progress);
            progress.done();
            const Image debug = job.debugRecords.empty() ? Image() : drawRecords(result.image, frameCamera(scene, f, job.render), records);
            writeFrame(f, result, progress.elapsedSeconds(), cached ? cacheFrameJson(cacheStats) : nlohmann::json::object(), &debug);
        }
    }
    if (!job.quiet)
        std::cout << "trc: rendered " << count << " frame(s) of " << scene.path << " in " << stats["total_seconds"].get<double>() << " s -> "
                  << frameName(job.outDir, job.firstFrame, "png") << (count > 1 ? " ..." : "") << " (EXR beside it, stats in "
                  << (std::filesystem::path(job.outDir) / "stats.json").string() << ")\n";
    return 0;
}

} // namespace trc

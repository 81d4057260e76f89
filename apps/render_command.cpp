#include "apps/commands.h"
#include "apps/render_settings.h"

#include "core/accel.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/stats.h"
#include "core/threads.h"
#include "radiance/effects.h"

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

static void refuseUnimplementedMode(const std::string &mode) {
    if (mode == "pt") return;
    throw InputError("trc render: --mode " + mode +
                     ": not available in this build yet (the irradiance and radiance caches land in later versions); use --mode pt");
}

int renderCommand(const std::vector<std::string> &argv) {
    const ParsedArgs args = parseArgs(renderCommandSpec(), argv);
    if (printHelpIfAsked(renderCommandSpec(), args)) return 0;
    const Scene scene = loadScene(args.positionals[0]);
    const RenderJob job = resolveRenderJob(scene, args);
    refuseUnimplementedMode(job.mode);
    for (const std::string &w : scene.warnings) std::cerr << "trc: warning: " << w << "\n";

    const RenderThreads threads(job.threads);
    Accel accel(scene);
    makeOutputDir(job.outDir); // only now: bad input leaves nothing behind

    nlohmann::json stats = {{"trc_version", TRC_VERSION},
                            {"scene", scene.path},
                            {"settings", job.toJson(threads.count())},
                            {"effects", analyzeEffects(scene).toJson()},
                            {"frames", nlohmann::json::array()}};
    const auto start = std::chrono::steady_clock::now();
    const int count = job.lastFrame - job.firstFrame + 1;
    const int tiles = tileCount(job.render.width, job.render.height);
    for (int f = job.firstFrame; f <= job.lastFrame; ++f) {
        const int index = f - job.firstFrame;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::string label = "frame " + std::to_string(f) + " (" + std::to_string(index + 1) + "/" + std::to_string(count) + ")";
        if (index > 0) label += ", sequence ETA " + std::to_string(int(elapsed / index * (count - index) + 0.5)) + "s";
        ProgressReporter progress(uint64_t(tiles), label, job.quiet);
        const FrameResult result = renderFrame(accel, f, job.render, &progress);
        progress.done();
        writeExr(result.image, frameName(job.outDir, f, "exr"));
        writePng(result.image, frameName(job.outDir, f, "png"), job.exposure);
        stats["frames"].push_back({{"frame", f},
                                   {"seconds", progress.elapsedSeconds()},
                                   {"rays", {{"camera", result.rays.camera}, {"shadow", result.rays.shadow}, {"indirect", result.rays.indirect}}},
                                   {"invalid_samples", result.invalidSamples}});
        stats["total_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        stats["peak_rss_mb"] = peakRssMb();
        writeTextAtomically((std::filesystem::path(job.outDir) / "stats.json").string(), stats.dump(2) + "\n");
    }
    if (!job.quiet)
        std::cout << "trc: rendered " << count << " frame(s) of " << scene.path << " in " << stats["total_seconds"].get<double>() << " s -> "
                  << frameName(job.outDir, job.firstFrame, "png") << (count > 1 ? " ..." : "") << " (EXR beside it, stats in "
                  << (std::filesystem::path(job.outDir) / "stats.json").string() << ")\n";
    return 0;
}

} // namespace trc

// `trc compare SCENE`: one frame in diffuse mode next to a converged pt
// reference (cached on disk by scene content and settings), as a side-by-side
// PNG (cache | reference | false-colour error) with time, records and relMSE.
#include "apps/commands.h"
#include "apps/render_settings.h"

#include "core/error.h"
#include "core/image_metrics.h"
#include "core/threads.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace trc {

namespace {

const CommandSpec &compareSpec() {
    static const CommandSpec spec = [] {
        CommandSpec s{"compare",
                      "SCENE.json [options]",
                      "Renders the first frame of --frames in diffuse mode and as a pt reference with --ref-spp samples\n"
                      "(cached in --ref-cache by scene content, frame, size, bounces, seed and spp), writes\n"
                      "OUT/compare.png (cache | reference | relative error, log scale 1e-4..1) and prints time, records and relMSE.\n"
                      "The other options are trc render's.",
                      {},
                      1};
        for (const OptionSpec &o : renderCommandSpec().options)
            if (o.name != "mode" && o.name != "debug-records") s.options.push_back(o);
        s.options.push_back({"ref-spp", "N", "1024", "samples per pixel of the pt reference"});
        s.options.push_back({"ref-cache", "DIR", "out/reference-cache", "where references are kept"});
        return s;
    }();
    return spec;
}

std::string fileText(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// FNV-1a 64 of a string, hex: the reference cache key.
std::string hashHex(const std::string &s) {
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)h);
    return buf;
}

Image sideBySide(const Image &a, const Image &b, const Image &c) {
    Image out(a.width * 3, a.height);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            out.at(x, y) = a.at(x, y);
            out.at(a.width + x, y) = b.at(x, y);
            out.at(2 * a.width + x, y) = c.at(x, y);
        }
    return out;
}

/// The converged reference, from the cache when it holds one for these settings.
Image reference(Accel &accel, const Scene &scene, const RenderJob &job, int refSpp, const std::string &cacheDir) {
    RenderSettings rs = job.render;
    rs.spp = refSpp;
    std::ostringstream key;
    key << fileText(scene.path) << "|frame " << job.firstFrame << "|" << rs.width << "x" << rs.height << "|bounces " << rs.pt.bounces << "|seed "
        << rs.seed << "|spp " << refSpp << "|" << TRC_VERSION;
    const std::string path = (std::filesystem::path(cacheDir) / (scene.name + "-" + hashHex(key.str()) + ".exr")).string();
    if (std::filesystem::exists(path)) return readExr(path);
    ProgressReporter progress(uint64_t(tileCount(rs.width, rs.height)), "reference (" + std::to_string(refSpp) + " spp)", job.quiet);
    const Image image = renderFrame(accel, job.firstFrame, rs, &progress).image;
    progress.done();
    std::filesystem::create_directories(cacheDir);
    writeExr(image, path);
    return image;
}

} // namespace

int compareCommand(const std::vector<std::string> &argv) {
    const ParsedArgs args = parseArgs(compareSpec(), argv);
    if (printHelpIfAsked(compareSpec(), args)) return 0;
    const Scene scene = loadScene(args.positionals[0]);
    RenderJob job = resolveRenderJob(scene, args);
    if (!args.has("out")) job.outDir = "out/compare/" + scene.name;
    const int refSpp = parseInt(args.get("ref-spp").value_or("1024"), "trc compare: --ref-spp", 1, 1 << 20);
    const std::string cacheDir = args.get("ref-cache").value_or("out/reference-cache");
    const RenderThreads threads(job.threads);
    Accel accel(scene);
    std::filesystem::create_directories(job.outDir);

    const auto t0 = std::chrono::steady_clock::now();
    CacheFrameStats stats;
    ProgressReporter progress(uint64_t(tileCount(job.render.width, job.render.height)), "diffuse mode", job.quiet);
    const Image cached = renderCacheFrame(accel, job.firstFrame, job.render, job.cache, diffuseShadingPlan(scene), &progress, stats).image;
    progress.done();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Image ref = reference(accel, scene, job, refSpp, cacheDir);
    const ImageDiff d = compareImages(cached, ref);
    const std::string png = (std::filesystem::path(job.outDir) / "compare.png").string();
    writePng(sideBySide(cached, ref, errorHeatmap(cached, ref)), png, job.exposure);
    writeExr(cached, (std::filesystem::path(job.outDir) / "diffuse.exr").string());
    std::printf("%s frame %d, %dx%d: diffuse mode %.2f s (%llu records), relMSE %.4g, RMSE %.4g against pt at %d spp -> %s\n", scene.path.c_str(),
                job.firstFrame, job.render.width, job.render.height, seconds, (unsigned long long)stats.recordsCreated, d.relmse, d.rmse, refSpp,
                png.c_str());
    return 0;
}

} // namespace trc

// `trc compare SCENE`: one frame in diffuse mode and in radiance mode next to
// a converged pt reference (cached on disk by scene content and settings), or
// next to a reference image given with --reference (Mitsuba 3's, made by
// tools/mitsuba_scene.py, for an independent one).
// For each cache mode: wall time (shading plan + frame), records, and relMSE
// over all pixels and over the glossy and the diffuse pixels the camera sees,
// as a table on stdout, OUT/compare.json and OUT/stats.json, with a labelled
// 2 x 3 grid OUT/compare.png (images | errors and the glossy-pixel mask).
#include "apps/cli/commands.h"
#include "brdf/material_table.h"
#include "apps/render/render_settings.h"

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/image/image_label.h"
#include "core/image/image_metrics.h"
#include "core/util/stats.h"
#include "core/util/threads.h"
#include "core/util/timer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

namespace trc {

namespace {

const CommandSpec &compareSpec() {
    static const CommandSpec spec = [] {
        CommandSpec s{"compare",
                      "SCENE.json|SCENE.gltf|SCENE.glb [options]",
                      "Renders the first frame of --frames in diffuse mode, in radiance mode and as a pt reference with\n"
                      "--ref-spp samples (cached in --ref-cache by scene content, frame, size, bounces, seed and spp).\n"
                      "Prints, per cache mode, the seconds (shading plan + frame), the irradiance and radiance records and\n"
                      "the relMSE against the reference over all pixels, the glossy and the diffuse pixels (classed by the\n"
                      "material a ray through each pixel centre hits; misses and emitters count in 'all' only), and writes\n"
                      "OUT/compare.png (top: diffuse mode | radiance mode | reference; bottom: the two relative errors,\n"
                      "log scale 1e-4..1, | the glossy (white) and diffuse (grey) pixels), OUT/compare.json, OUT/stats.json\n"
                      "and OUT/{diffuse,radiance,reference}.exr. --reference FILE.exr replaces the pt reference with an image\n"
                      "of the same frame and size, e.g. Mitsuba 3's: tools/mitsuba_scene.py SCENE --frame F --resolution WxH\n"
                      "--bounces B --spp N --out FILE.exr. The other options are trc render's.",
                      {},
                      1};
        for (const OptionSpec &o : renderCommandSpec().options)
            if (o.name != "mode" && o.name != "debug-records") s.options.push_back(o);
        for (OptionSpec &o : s.options)
            if (o.name == "out") o.defaultText = "out/compare/<scene name>";
        s.options.push_back({"ref-spp", "N", "1024", "samples per pixel of the pt reference"});
        s.options.push_back({"ref-cache", "DIR", "out/reference-cache", "where references are kept"});
        s.options.push_back({"reference", "FILE.exr", "none",
                             "reference image of the frame at the render size instead of the pt reference (--ref-spp, --ref-cache unused)"});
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

/// Creates a directory; InputError naming the option when that fails.
void makeDirectory(const std::string &dir, const std::string &option) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
        throw InputError("trc compare: --" + option + ": cannot create directory " + dir + (ec ? " (" + ec.message() + ")" : ""));
}

/// The pt reference's settings and its file in the cache, keyed by scene content and settings.
struct ReferenceSpec {
    RenderSettings settings;
    std::string path;
};

ReferenceSpec referenceSpec(const Scene &scene, const RenderJob &job, int refSpp, const std::string &cacheDir) {
    RenderSettings rs = job.render;
    rs.spp = refSpp;
    std::ostringstream key;
    key << fileText(scene.path) << "|frame " << job.firstFrame << "|" << rs.width << "x" << rs.height << "|bounces " << rs.pt.bounces << "|seed "
        << rs.seed << "|" << noiseKindNames().name(rs.noise) << " noise|spp " << refSpp << "|" << TRC_VERSION;
    return {rs, (std::filesystem::path(cacheDir) / (scene.name + "-" + hashHex(key.str()) + ".exr")).string()};
}

/// The reference from the cache, checked for its size; none when the cache holds none.
std::optional<Image> cachedReference(const ReferenceSpec &spec) {
    if (!std::filesystem::exists(spec.path)) return std::nullopt;
    Image image = readExr(spec.path);
    const RenderSettings &rs = spec.settings;
    if (image.width != rs.width || image.height != rs.height)
        throw InputError(spec.path + ": cached reference is " + std::to_string(image.width) + "x" + std::to_string(image.height) + ", expected " +
                         std::to_string(rs.width) + "x" + std::to_string(rs.height) + " (delete it to render it again)");
    return image;
}

/// The image given with --reference, checked for its size and for finite, non-negative pixels.
Image givenReference(const std::string &path, const RenderSettings &rs) {
    if (!std::filesystem::is_regular_file(path)) throw InputError("trc compare: --reference: " + path + ": no such file");
    Image image = readExr(path);
    if (image.width != rs.width || image.height != rs.height)
        throw InputError("trc compare: --reference: " + path + " is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                         ", the render is " + std::to_string(rs.width) + "x" + std::to_string(rs.height) + " (--resolution)");
    for (const Color3f &c : image.pixels)
        if (!c.allFinite() || (c < 0.0f).any()) throw InputError("trc compare: --reference: " + path + ": a pixel is negative, NaN or infinite");
    return image;
}

/// Renders the converged reference and keeps it in the cache (an existing directory).
Image renderReference(Accel &accel, const ReferenceSpec &spec, int frame, bool quiet) {
    const RenderSettings &rs = spec.settings;
    ProgressReporter progress(uint64_t(tileCount(rs.width, rs.height)), "reference (" + std::to_string(rs.spp) + " spp)", quiet);
    const Image image = renderFrame(accel, frame, rs, &progress).image;
    progress.done();
    writeExr(image, spec.path);
    return image;
}

/// What the primary ray through a pixel centre sees.
enum class PixelClass : uint8_t { Other, Glossy, Diffuse }; ///< Other: a miss or an emitter

/// One class per pixel (row-major), from a ray through each pixel centre at `frame`.
std::vector<PixelClass> classifyPixels(Accel &accel, const Scene &scene, int frame, const RenderSettings &rs) {
    accel.setFrame(float(frame));
    const Camera camera = frameCamera(scene, frame, rs);
    std::vector<PixelClass> classes(size_t(rs.width) * size_t(rs.height), PixelClass::Other);
    for (int y = 0; y < rs.height; ++y)
        for (int x = 0; x < rs.width; ++x) {
            Hit hit;
            if (!accel.intersect(camera.generateRay(float(x) + 0.5f, float(y) + 0.5f), hit)) continue;
            const Material &m = scene.materials[size_t(scene.objects[hit.object].materialOf(hit.prim))];
            if (!m.isEmitter()) classes[size_t(y) * size_t(rs.width) + size_t(x)] = m.bsdf->isGlossy() ? PixelClass::Glossy : PixelClass::Diffuse;
        }
    return classes;
}

size_t countOf(const std::vector<PixelClass> &classes, PixelClass c) { return size_t(std::count(classes.begin(), classes.end(), c)); }

/// The mean relativeSquaredError over the pixels of class c; none when the class has no pixels.
std::optional<double> classRelMse(const Image &a, const Image &ref, const std::vector<PixelClass> &classes, PixelClass c) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < classes.size(); ++i)
        if (classes[i] == c) {
            sum += relativeSquaredError(a.pixels[i], ref.pixels[i]);
            ++n;
        }
    if (n == 0) return std::nullopt;
    return sum / double(n);
}

/// One cache mode's frame and its scores against the reference.
struct ModeRun {
    std::string name; ///< the cache mode's: diffuse or radiance
    ShadingPlan plan;
    double seconds = 0.0; ///< wall time of the plan and the frame
    Image image;
    CacheFrameStats stats;
    ImageDiff all;
    std::optional<double> glossy, diffuse; ///< relMSE over those pixels
};



/// The mode's shading plan, timed (radiance mode builds the BRDF SH tables here).
ModeRun planMode(RenderMode mode, const Scene &scene, const RenderJob &job) {
    ModeRun run;
    run.name = renderModeNames().name(mode);
    const Timer t0;
    run.plan = shadingPlanFor(mode, scene, job.cache);
    run.seconds = t0.seconds();
    return run;
}

/// Renders the mode's frame (adding its time) and scores it against the reference.
void renderMode(ModeRun &run, Accel &accel, const RenderJob &job, const Image &ref, const std::vector<PixelClass> &classes) {
    ProgressReporter progress(uint64_t(tileCount(job.render.width, job.render.height)), run.name + " mode", job.quiet);
    const Timer t0;
    run.image = renderCacheFrame(accel, job.firstFrame, job.render, job.cache, run.plan, &progress, run.stats).image;
    run.seconds += t0.seconds();
    progress.done();
    run.all = compareImages(run.image, ref);
    run.glossy = classRelMse(run.image, ref, classes, PixelClass::Glossy);
    run.diffuse = classRelMse(run.image, ref, classes, PixelClass::Diffuse);
}

/// a / b where both are known and b > 0.
std::optional<double> ratio(std::optional<double> a, std::optional<double> b) {
    if (!a || !b || !(*b > 0.0)) return std::nullopt;
    return *a / *b;
}

/// JSON null for an unknown value.
nlohmann::json orNull(std::optional<double> v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

/// "-" for an unknown value in the text table.
std::string orDash(std::optional<double> v) {
    if (!v) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", *v);
    return buf;
}

/// One mode's entry of compare.json.
nlohmann::json modeJson(const ModeRun &r) {
    return {{"seconds", r.seconds},
            {"irradiance_records", r.stats.recordsCreated},
            {"radiance_records", r.stats.radianceRecordsCreated},
            {"relmse_all", r.all.relmse},
            {"relmse_glossy", orNull(r.glossy)},
            {"relmse_diffuse", orNull(r.diffuse)},
            {"rmse", r.all.rmse}};
}

/// Display colours of the pixel classes: glossy near white, diffuse mid grey, others black.
Image classMask(const std::vector<PixelClass> &classes, int width, int height) {
    Image out(width, height);
    for (size_t i = 0; i < classes.size(); ++i)
        out.pixels[i] = Color3f::Constant(classes[i] == PixelClass::Glossy ? 0.8f : classes[i] == PixelClass::Diffuse ? 0.2f : 0.0f);
    return out;
}

/// A panel of display colours (a heatmap, the mask) scaled by 2^-exposure, so the PNG's exposure
/// leaves it as trc diff writes heatmaps; the PNG's sRGB transfer still applies, as there.
Image displayPanel(Image panel, float exposure) {
    const float s = std::exp2(-exposure);
    for (Color3f &c : panel.pixels) c *= s;
    return panel;
}

/// The panel with its label in the top-left corner, white after the PNG's exposure.
Image labelled(Image panel, const std::string &label, float exposure) {
    const int scale = std::clamp(panel.width / 256, 1, 4);
    drawLabel(panel, 0, 0, label, Color3f::Constant(std::exp2(-exposure)), scale);
    return panel;
}

/// Panels of one size, `columns` to a row.
Image tile(const std::vector<Image> &panels, int columns) {
    const int w = panels[0].width, h = panels[0].height, rows = (int(panels.size()) + columns - 1) / columns;
    Image out(w * columns, h * rows);
    for (size_t i = 0; i < panels.size(); ++i) {
        const int x0 = int(i) % columns * w, y0 = int(i) / columns * h;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) out.at(x0 + x, y0 + y) = panels[i].at(x, y);
    }
    return out;
}

/// compare.png: the two cache modes and the reference over their errors and the glossy-pixel mask.
Image compareGrid(const ModeRun &d, const ModeRun &r, const Image &ref, const std::string &refLabel, const std::vector<PixelClass> &classes,
                  float exposure) {
    return tile({labelled(d.image, "diffuse mode", exposure), labelled(r.image, "radiance mode", exposure), labelled(ref, refLabel, exposure),
                 labelled(displayPanel(errorHeatmap(d.image, ref), exposure), "diffuse error", exposure),
                 labelled(displayPanel(errorHeatmap(r.image, ref), exposure), "radiance error", exposure),
                 labelled(displayPanel(classMask(classes, ref.width, ref.height), exposure), "glossy pixels", exposure)},
                3);
}

/// compare.json: the scores of both modes and their ratios (radiance / diffuse).
/// refFile: the --reference image, empty for the pt reference at refSpp.
nlohmann::json compareJson(const Scene &scene, const RenderJob &job, int refSpp, const std::string &refFile, const std::vector<PixelClass> &classes,
                           const ModeRun &d, const ModeRun &r) {
    return {{"scene", scene.path},
            {"frame", job.firstFrame},
            {"resolution", {job.render.width, job.render.height}},
            {"reference", refFile.empty() ? nlohmann::json("pt") : nlohmann::json(refFile)},
            {"ref_spp", refFile.empty() ? nlohmann::json(refSpp) : nlohmann::json()},
            {"glossy_pixels", countOf(classes, PixelClass::Glossy)},
            {"diffuse_pixels", countOf(classes, PixelClass::Diffuse)},
            {"modes", {{"diffuse", modeJson(d)}, {"radiance", modeJson(r)}}},
            {"ratios", {{"seconds", orNull(ratio(r.seconds, d.seconds))}, {"relmse_glossy", orNull(ratio(r.glossy, d.glossy))}}}};
}

/// The table on stdout.
void printReport(const Scene &scene, const RenderJob &job, const std::string &refLabel, const std::vector<PixelClass> &classes, const ModeRun &d,
                 const ModeRun &r, const std::string &png, const std::string &json) {
    std::printf("%s frame %d, %dx%d, against %s\n", scene.path.c_str(), job.firstFrame, job.render.width, job.render.height, refLabel.c_str());
    std::printf("%-10s %8s %12s %12s %11s %14s %15s %10s\n", "mode", "seconds", "irr.records", "rad.records", "relMSE all", "relMSE glossy",
                "relMSE diffuse", "RMSE");
    for (const ModeRun *m : {&d, &r})
        std::printf("%-10s %8.2f %12llu %12llu %11.4g %14s %15s %10.4g\n", m->name.c_str(), m->seconds, (unsigned long long)m->stats.recordsCreated,
                    (unsigned long long)m->stats.radianceRecordsCreated, m->all.relmse, orDash(m->glossy).c_str(), orDash(m->diffuse).c_str(),
                    m->all.rmse);
    const size_t glossy = countOf(classes, PixelClass::Glossy), diffuse = countOf(classes, PixelClass::Diffuse);
    std::printf("pixels: %zu glossy, %zu diffuse, %zu other (misses and emitters)\n", glossy, diffuse, classes.size() - glossy - diffuse);
    std::printf("radiance / diffuse: time %s, relMSE glossy %s\n", orDash(ratio(r.seconds, d.seconds)).c_str(), orDash(ratio(r.glossy, d.glossy)).c_str());
    std::printf("-> %s, %s (stats.json and diffuse.exr, radiance.exr, reference.exr beside them)\n", png.c_str(), json.c_str());
}

} // namespace

int compareCommand(const std::vector<std::string> &argv) {
    const ParsedArgs args = parseArgs(compareSpec(), argv);
    if (printHelpIfAsked(compareSpec(), args)) return 0;
    const Scene scene = loadScene(args.positionals[0], sceneOptions(args, "trc compare"));
    RenderJob job = resolveRenderJob(scene, args);
    if (!args.has("out")) job.outDir = "out/compare/" + scene.name;
    const int refSpp = parseInt(args.get("ref-spp").value_or("1024"), "trc compare: --ref-spp", 1, 1 << 20);
    const std::string cacheDir = args.get("ref-cache").value_or("out/reference-cache");
    if (cacheDir.empty()) throw InputError("trc compare: --ref-cache: empty directory name");
    printSceneMessages(scene);

    const Timer start;
    const RenderThreads threads(job.threads);
    Accel accel(scene);
    ModeRun diffuse = planMode(RenderMode::Diffuse, scene, job), radiance = planMode(RenderMode::Radiance, scene, job);
    const std::string refFile = args.get("reference").value_or("");
    if (args.has("reference") && refFile.empty()) throw InputError("trc compare: --reference: empty file name");
    std::optional<Image> givenRef, cachedRef;
    std::optional<ReferenceSpec> refSpec;
    if (!refFile.empty()) {
        givenRef = givenReference(refFile, job.render);
    } else {
        makeDirectory(cacheDir, "ref-cache");
        refSpec = referenceSpec(scene, job, refSpp, cacheDir);
        cachedRef = cachedReference(*refSpec);
    }
    makeDirectory(job.outDir, "out"); // only now: bad input leaves no output behind
    const Image ref = givenRef    ? std::move(*givenRef)
                      : cachedRef ? std::move(*cachedRef)
                                  : renderReference(accel, *refSpec, job.firstFrame, job.quiet);
    const std::string refLabel =
        refFile.empty() ? "pt reference " + std::to_string(refSpp) + " spp" : "reference " + std::filesystem::path(refFile).filename().string();
    const std::vector<PixelClass> classes = classifyPixels(accel, scene, job.firstFrame, job.render);
    renderMode(diffuse, accel, job, ref, classes);
    renderMode(radiance, accel, job, ref, classes);

    auto out = [&](const char *name) { return (std::filesystem::path(job.outDir) / name).string(); };
    writePng(compareGrid(diffuse, radiance, ref, refLabel, classes, job.exposure), out("compare.png"), job.exposure);
    writeExr(diffuse.image, out("diffuse.exr"));
    writeExr(radiance.image, out("radiance.exr"));
    writeExr(ref, out("reference.exr"));
    const nlohmann::json result = compareJson(scene, job, refSpp, refFile, classes, diffuse, radiance);
    writeTextAtomically(out("compare.json"), result.dump(2) + "\n");
    nlohmann::json stats = result;
    stats["trc_version"] = TRC_VERSION;
    stats["settings"] = job.toJson(threads.count());
    stats["settings"].erase("mode");
    if (refFile.empty()) stats["settings"]["ref_cache"] = cacheDir;
    for (const ModeRun *m : {&diffuse, &radiance}) stats["modes"][m->name]["frame_stats"] = cacheFrameJson(m->stats);
    stats["total_seconds"] = start.seconds();
    stats["peak_rss_mb"] = peakRssMb();
    writeTextAtomically(out("stats.json"), stats.dump(2) + "\n");
    printReport(scene, job, refLabel, classes, diffuse, radiance, out("compare.png"), out("compare.json"));
    return 0;
}

} // namespace trc

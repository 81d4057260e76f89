// `trc bench frame`: the physical limit of the cache modes. For each scene, cache mode and
// temporal mode, renders the frames as `trc render` does with the Embree query timer on, and
// prints the share of the frame time spent inside Embree, the rays/s achieved against raw
// Embree throughput on as many incoherent rays in the same scene, and where the rest goes.
#include "apps/bench/bench_rays.h"
#include "brdf/material_table.h"
#include "apps/cli/commands.h"
#include "apps/bench/frame_profile.h"
#include "apps/cli/options.h"

#include "core/util/error.h"
#include "core/util/threads.h"

#include <algorithm>
#include <cstdio>

namespace trc {

namespace {

/// --mode's items: one cache mode, or both.
enum class CacheModeChoice { Diffuse, Radiance, Both };

const EnumNames<CacheModeChoice> &cacheModeChoices() {
    static const EnumNames<CacheModeChoice> names(
        "mode", {{CacheModeChoice::Diffuse, "diffuse"}, {CacheModeChoice::Radiance, "radiance"}, {CacheModeChoice::Both, "both"}});
    return names;
}

const CommandSpec &benchFrameSpec() {
    static const CommandSpec spec{
        "bench frame",
        "[options]",
        "Renders each scene's frames in each cache mode and temporal mode as trc render does (trc render's\n"
        "defaults otherwise), with a timer around every rtcIntersect1/rtcOccluded1 call, and prints per-frame\n"
        "means. Wall s: wall-clock time of the frames / frames (the scene, its BVH and the BRDF SH tables are\n"
        "made before). Thread s: wall s x threads, what the frame could use. Embree s: thread-seconds inside\n"
        "Embree, summed over threads. Rays: Embree calls (intersect + occluded) as the timer counts them;\n"
        "Mrays/s = rays / wall s; in-Embree Mrays/s = rays / (Embree s / threads); raw = Embree alone on as\n"
        "many random incoherent intersect and shadow rays in the same scene on the same threads, in the same runs.\n"
        "Then each frame's time against a direct-light-only pt frame (--bounces 0) at the same size, spp and\n"
        "light samples (the cache modes' --light-samples auto: the same camera and shadow rays), over all frames\n"
        "and over those after frame 0 (which places every record). Then where the thread-seconds go, disjoint\n"
        "parts summing to thread s: Embree (and, not summed, its\n"
        "split by phase); SH rotation, radiance lookups (without their rotations) and irradiance lookups,\n"
        "and SH projection and gradients of the records placed (thread-seconds summed over threads; temporal\n"
        "replacements' SH work is not timed apart and falls in their phase); then each phase's wall-clock\n"
        "time x threads less the parts above inside it: the reprojection estimate, the ends of lives (followed\n"
        "records' updates, replacements), placement, other (gather\n"
        "paths' shading, coverage tests, insertion), shading, other (direct light, BSDFs, hit records, SH dot\n"
        "products); and the rest of the frame (change detection, octrees, BVH commits). Threads idle in\n"
        "a phase count in that phase.",
        {{"scenes", "A.json,B.json", "scenes/glossy-spheres.json", "comma-separated scenes"},
         {"mode", "MODE[,MODE]", "both", "cache modes: " + cacheModeChoices().list(" | ") + ", or a comma-separated list"},
         {"temporal", "MODE[,MODE]", "auto,off", "comma-separated temporal modes (" + temporalModeNames().list(" | ") + ")"},
         {"frames", "A:B", "0:9", "frames A through B inclusive, or one frame A"},
         {"resolution", "WxH", "128x128", "image size"},
         {"spp", "N", "the scene's, else 16", "samples per pixel"},
         {"runs", "N", "3", "repetitions of each configuration; the run with the median wall time and the median raw rate are reported"},
         {"threads", "N", "0 = all cores", "threads"}},
        0};
    return spec;
}

const char *const kWho = "trc bench frame: ";

/// The non-empty comma-separated list of option `name` (or its default).
std::vector<std::string> listOption(const ParsedArgs &args, const std::string &name, const std::string &fallback) {
    const std::string text = args.get(name).value_or(fallback);
    std::vector<std::string> items = splitList(text);
    if (items.empty()) throw InputError(kWho + ("--" + name) + ": expected a comma-separated list (got '" + text + "')");
    return items;
}

/// The cache modes a --mode item names: both is radiance, then diffuse.
std::vector<RenderMode> modesOf(CacheModeChoice choice) {
    if (choice == CacheModeChoice::Both) return {RenderMode::Radiance, RenderMode::Diffuse};
    return {choice == CacheModeChoice::Radiance ? RenderMode::Radiance : RenderMode::Diffuse};
}

/// The cache modes of --mode, each once, in the order given.
std::vector<RenderMode> cacheModes(const ParsedArgs &args) {
    std::vector<RenderMode> modes;
    for (const std::string &item : listOption(args, "mode", "both"))
        for (RenderMode one : modesOf(cacheModeChoices().parse(item, kWho + std::string("--mode"))))
            if (std::find(modes.begin(), modes.end(), one) == modes.end()) modes.push_back(one);
    return modes;
}

/// trc render's settings for one configuration; a bad option's error names the bench's option.
RenderJob benchJob(const Scene &scene, const ParsedArgs &args, RenderMode mode, const std::string &temporal) {
    ParsedArgs render;
    render.positionals = {scene.path};
    render.values = {{"mode", renderModeNames().name(mode)}, {"temporal", temporal}, {"frames", args.get("frames").value_or("0:9")},
                     {"resolution", args.get("resolution").value_or("128x128")}, {"quiet", ""}};
    if (auto spp = args.get("spp")) render.values["spp"] = *spp;
    try {
        return resolveRenderJob(scene, render);
    } catch (const InputError &e) {
        const std::string message = e.what(), renderWho = "trc render: ";
        if (message.compare(0, renderWho.size(), renderWho) != 0) throw;
        throw InputError(kWho + message.substr(renderWho.size()));
    }
}

/// One configuration's measurement: the frames' profile and raw Embree on as many rays, in the same run.
struct Measurement {
    FrameProfile profile;
    double rawRaysPerSecond = 0.0;
};

/// The profile of the run with the median wall time of `runs` runs, and the median raw Embree rate.
Measurement measure(Accel &accel, const RenderJob &job, int threads, int runs) {
    std::vector<FrameProfile> profiles;
    std::vector<double> raw;
    for (int r = 0; r < runs; ++r) {
        profiles.push_back(profileFrames(accel, job, threads));
        const FrameProfile &p = profiles.back();
        raw.push_back(rawEmbreeRaysPerSecond(accel, p.embree.intersect / uint64_t(p.frames), p.embree.occluded / uint64_t(p.frames), uint64_t(r)));
    }
    std::sort(profiles.begin(), profiles.end(), [](const FrameProfile &a, const FrameProfile &b) { return a.wallSeconds < b.wallSeconds; });
    std::sort(raw.begin(), raw.end());
    return {profiles[profiles.size() / 2], raw[raw.size() / 2]};
}

/// "auto:interpolated", "auto:never-expire", "off", ...: the temporal mode asked for and what it did.
std::string temporalLabel(TemporalMode asked, const TemporalPlan &plan) {
    const std::string requested = temporalModeNames().name(asked), did = plan.neverExpire ? "never-expire" : temporalModeNames().name(plan.mode);
    return requested == did ? did : requested + ":" + did;
}

void printRateHeader() {
    std::printf("%-9s %-18s %8s %9s %9s %9s %7s %8s %10s %8s %9s %10s\n", "mode", "temporal", "wall s", "thread s", "Embree s", "in Embree", "Mrays",
                "Mrays/s", "in-Embree", "raw", "achieved", "in-Embree");
    std::printf("%-9s %-18s %8s %9s %9s %9s %7s %8s %10s %8s %9s %10s\n", "", "", "", "", "", "", "", "", "Mrays/s", "Mrays/s", "/ raw", "/ raw");
}

/// One row of the time and rays table, per-frame means.
void printRateRow(const std::string &mode, const std::string &temporal, const Measurement &m) {
    const FrameProfile &p = m.profile;
    const double frames = double(p.frames), rays = double(p.embree.queries()) / frames, wall = p.wallSeconds / frames;
    const double embree = p.embree.seconds / frames, achieved = rays / wall, inEmbree = rays / (embree / double(p.threads));
    std::printf("%-9s %-18s %8.4f %9.4f %9.4f %8.1f%% %7.3f %8.2f %10.2f %8.2f %8.0f%% %9.0f%%\n", mode.c_str(), temporal.c_str(), wall, wall * p.threads,
                embree, 100.0 * embree / (wall * p.threads), rays * 1e-6, achieved * 1e-6, inEmbree * 1e-6, m.rawRaysPerSecond * 1e-6,
                100.0 * achieved / m.rawRaysPerSecond, 100.0 * inEmbree / m.rawRaysPerSecond);
}

/// The median over `runs` runs of a direct-light-only pt frame's wall time.
double medianDirectLightSeconds(Accel &accel, const RenderJob &job, int runs) {
    std::vector<double> seconds;
    for (int r = 0; r < runs; ++r) seconds.push_back(directLightFrameSeconds(accel, job));
    std::sort(seconds.begin(), seconds.end());
    return seconds[seconds.size() / 2];
}

/// Each configuration's frame time against a direct-light-only pt frame at the same size, spp and light samples.
void printCostTable(const std::vector<std::pair<std::string, std::string>> &labels, const std::vector<Measurement> &ms, double direct) {
    std::printf("\ncost against a direct-light-only pt frame (pt --bounces 0, same size, spp and light samples): %.4f s per frame\n", direct);
    std::printf("%-9s %-18s %10s %15s %10s %21s\n", "mode", "temporal", "s/frame", "after frame 0", "x direct", "after frame 0 x direct");
    for (size_t c = 0; c < ms.size(); ++c) {
        const FrameProfile &p = ms[c].profile;
        const double all = p.wallSeconds / double(p.frames), later = p.secondsAfterFirstFrame();
        std::printf("%-9s %-18s %10.4f %15.4f %10.2f %21.2f\n", labels[c].first.c_str(), labels[c].second.c_str(), all, later, all / direct, later / direct);
    }
}

/// One row of the breakdown table: a part's per-frame thread-seconds and share in each configuration.
void printPartRow(const std::string &name, const std::vector<double> &seconds, const std::vector<Measurement> &ms) {
    std::printf("%-22s", name.c_str());
    for (size_t c = 0; c < ms.size(); ++c)
        std::printf("     %7.4f %5.1f%%", seconds[c], 100.0 * seconds[c] * double(ms[c].profile.frames) / ms[c].profile.threadSeconds());
    std::printf("\n");
}

/// The breakdown table of one scene: a row per part (Embree's split by phase under it), a column per configuration.
void printBreakdown(const std::vector<std::pair<std::string, std::string>> &labels, const std::vector<Measurement> &ms) {
    std::printf("\nwhere a frame's thread-seconds go (per-frame mean, s and %% of the frame's wall s x threads)\n%-22s", "");
    for (const auto &l : labels) std::printf(" %18s", l.first.c_str());
    std::printf("\n%-22s", "part");
    for (const auto &l : labels) std::printf(" %18s", l.second.c_str());
    std::printf("\n");
    std::vector<std::vector<TimePart>> parts, embree;
    for (const Measurement &m : ms) {
        parts.push_back(timeBreakdown(m.profile));
        embree.push_back(embreeByPhase(m.profile));
    }
    auto column = [&](const std::vector<std::vector<TimePart>> &table, size_t row) {
        std::vector<double> seconds;
        for (const std::vector<TimePart> &config : table) seconds.push_back(config[row].threadSeconds);
        return seconds;
    };
    for (size_t row = 0; row < parts[0].size(); ++row) {
        printPartRow(parts[0][row].name, column(parts, row), ms);
        if (row == 0)
            for (size_t e = 0; e < embree[0].size(); ++e) printPartRow("  " + embree[0][e].name, column(embree, e), ms);
    }
}

} // namespace

int benchFrame(const std::vector<std::string> &argv) {
    const CommandSpec &spec = benchFrameSpec();
    const ParsedArgs args = parseArgs(spec, argv);
    if (printHelpIfAsked(spec, args)) return 0;
    const int runs = parseInt(args.get("runs").value_or("3"), kWho + std::string("--runs"), 1, 1000);
    const int threadCount = parseInt(args.get("threads").value_or("0"), kWho + std::string("--threads"), 0, 4096);
    const std::vector<RenderMode> modes = cacheModes(args);
    const std::vector<std::string> temporals = listOption(args, "temporal", "auto,off");
    // Every scene and configuration is checked before anything runs.
    std::vector<Scene> scenes;
    std::vector<std::vector<RenderJob>> jobs;
    for (const std::string &path : listOption(args, "scenes", spec.options[0].defaultText)) {
        scenes.push_back(loadScene(path));
        jobs.emplace_back();
        for (RenderMode mode : modes)
            for (const std::string &temporal : temporals) jobs.back().push_back(benchJob(scenes.back(), args, mode, temporal));
    }

    const RenderThreads threads(threadCount);
    std::printf("trc bench frame: %d threads, per-frame means; of %d runs, the one with the median wall time and the median raw rate\n", threads.count(),
                runs);
    for (size_t s = 0; s < scenes.size(); ++s) {
        const RenderSettings &rs = jobs[s][0].render;
        std::printf("\n%s (%s): %dx%d, %d spp, %d bounces, frames %d:%d\n", scenes[s].name.c_str(), scenes[s].path.c_str(), rs.width, rs.height, rs.spp,
                    rs.pt.bounces, jobs[s][0].firstFrame, jobs[s][0].lastFrame);
        printRateHeader();
        Accel accel(scenes[s]);
        std::vector<std::pair<std::string, std::string>> labels;
        std::vector<Measurement> ms;
        for (const RenderJob &job : jobs[s]) {
            ms.push_back(measure(accel, job, threads.count(), runs));
            labels.emplace_back(renderModeNames().name(job.mode), temporalLabel(job.temporal.mode, ms.back().profile.temporal));
            printRateRow(labels.back().first, labels.back().second, ms.back());
            std::fflush(stdout);
        }
        printCostTable(labels, ms, medianDirectLightSeconds(accel, jobs[s][0], runs));
        printBreakdown(labels, ms);
    }
    return 0;
}

} // namespace trc

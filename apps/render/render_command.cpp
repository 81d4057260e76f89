#include "apps/cli/commands.h"
#include "brdf/material_table.h"
#include "apps/render/checkpoint.h"
#include "apps/render/render_settings.h"
#include "apps/render/render_options.h"

#include "core/image/frame_exr.h"
#include "core/render/accel.h"
#include "core/util/atomic_file.h"
#include "core/util/binary_io.h"
#include "core/util/content_hash.h"
#include "core/util/error.h"
#include "core/util/stats.h"
#include "core/util/threads.h"
#include "radiance/plan/effects.h"
#include "radiance/temporal/journal.h"
#include "radiance/temporal/sequence.h"
#include "core/util/timer.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <iostream>
#include <optional>
#include <unistd.h>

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
    j["records_change_ended"] = ts.changeEnded;
    j["records_follow_ended"] = ts.followEnded;
    j["records_updated"] = ts.updated;
    j["strata_retraced"] = ts.strataRetraced;
    j["strata_reshaded"] = ts.strataReshaded;
    j["seconds_follow"] = ts.secondsFollow;
    j["lifespan_histogram"] = ts.lifespanHistogram;
    j["records_never_expiring"] = ts.neverExpire;
    j["seconds_estimate"] = ts.secondsEstimate;
    j["seconds_change_detection"] = ts.secondsChangeDetection;
    j["records_held"] = {{"irradiance", ts.heldIrradiance.records}, {"radiance", ts.heldRadiance.records}};
    j["record_bytes_held"] = {{"irradiance", ts.heldIrradiance.bytes}, {"radiance", ts.heldRadiance.bytes}};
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
            {"records_rejected", s.rejectedRecords},
            {"pixels_needing_record", s.pixels ? double(created) / double(s.pixels) : 0.0},
            {"irradiance_lookups", lookupJson(s.lookups.irradiance)},
            {"radiance_lookups", lookupJson(s.lookups.radiance)},
            {"sh_rotations", s.lookups.rotation.rotations},
            {"thread_seconds_sh_rotation", s.lookups.rotation.seconds},
            {"thread_seconds_sh_projection", s.radianceTimes.projection},
            {"thread_seconds_sh_gradients", s.radianceTimes.gradients},
            {"samples_reusing_pixel_lookup", s.lookups.reused},
            {"samples_by_path", {{"irradiance", s.lookups.samplesIrradiance}, {"radiance", s.lookups.samplesRadiance}, {"sampled", s.lookups.samplesSampled}}},
            {"seconds_records", s.secondsRecords},
            {"seconds_shading", s.secondsShading},
            {"record_rays", {{"camera", s.recordRays.camera}, {"shadow", s.recordRays.shadow}, {"indirect", s.recordRays.indirect}}}};
}

ShadingPlan shadingPlanFor(RenderMode mode, const Scene &scene, const CacheModeSettings &cs) {
    return mode == RenderMode::Radiance ? radianceShadingPlan(scene, planMaterials(scene, cs.plan), cs.gather) : diffuseShadingPlan(scene);
}

/// The checkpoint --resume continues, after checking that it was made by this job; none when there is none yet.
static std::optional<Checkpoint> resumePoint(const RenderJob &job, const CheckpointHeader &header) {
    const std::string path = checkpointPath(job.outDir);
    if (!job.resume) return std::nullopt;
    if (!std::filesystem::exists(path)) {
        std::cerr << "trc render: --resume: no checkpoint in " << job.outDir << "; rendering from the start\n";
        return std::nullopt;
    }
    Checkpoint saved = readCheckpoint(path);
    checkSameJob(path, saved.header, header);
    return saved;
}

/// Removes the temporary files an interrupted run left in dir (NAME.tmp-PID, see core/util/atomic_file.h).
static void removeStaleTemporaries(const std::string &dir) {
    for (const auto &e : std::filesystem::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) std::filesystem::remove(e.path());
}

/// The temporal cache's state in a checkpoint (its records journal replayed), ready to continue.
static TemporalState restoredState(const Checkpoint &saved, const std::string &outDir, size_t objects) {
    const std::string path = recordsJournalPath(outDir);
    if (!std::filesystem::exists(path)) throw InputError(path + ": missing: the records of " + checkpointPath(outDir));
    const std::string entries = RecordsJournal::entries(path, saved.generation, saved.recordsLength);
    BinaryReader in(entries, path);
    TemporalState state;
    readTemporalJournal(in, objects, state);
    state.recordsNext = saved.recordsNext;
    state.shadeNext = saved.nextFrame;
    return state;
}

/// After running out of memory: removes the frames this run wrote, and its checkpoint and records journal when
/// the run did not resume (a resumed run's checkpoint still stands), then the directory if the run made it and
/// nothing else is in it.
static void removeWritten(const std::string &dir, const std::vector<std::string> &written, bool fresh, bool dirExisted) {
    std::error_code ec;
    for (const std::string &f : written) std::filesystem::remove(f, ec);
    if (fresh) {
        std::filesystem::remove((std::filesystem::path(dir) / "stats.json"), ec);
        std::filesystem::remove(checkpointPath(dir), ec);
        std::filesystem::remove(recordsJournalPath(dir), ec);
    }
    removeStaleTemporaries(dir);
    if (!dirExisted && std::filesystem::is_empty(dir, ec)) std::filesystem::remove(dir, ec);
}

/// A frame's images: colour, albedo and normal (FrameResult).
constexpr int kFrameImages = 3;

/// The one line for a render that could not get its memory: the image size and mode, the frame buffers' need, the peak reached.
static std::string outOfMemory(const RenderJob &job, RenderMode mode) {
    const double bufferMb = kFrameImages * double(job.render.width) * double(job.render.height) * double(sizeof(Color3f)) / (1024.0 * 1024.0);
    char line[256];
    std::snprintf(line, sizeof line, "trc render: out of memory rendering %dx%d in %s mode (its frame buffers (colour, albedo, normal) alone need %.0f MB; peak memory %.0f MB); nothing written",
                  job.render.width, job.render.height, renderModeNames().name(mode), bufferMb, peakRssMb());
    return line;
}

/// Takes and releases one frame's buffers, so a render that cannot hold a frame fails at once (std::bad_alloc)
/// rather than after pass 1 has placed its records. The empty asm makes the pointer escape, so the allocation is made.
static void probeFrameBuffer(const RenderJob &job) {
    const std::unique_ptr<Color3f[]> buffer(new Color3f[size_t(kFrameImages) * size_t(job.render.width) * size_t(job.render.height)]);
    asm volatile("" : : "g"(buffer.get()) : "memory");
}

/// What --dry-run prints: the job as tools/farm plans it. "job": "two-pass" (interpolated temporal caching: pass 1
/// over the whole sequence, then frames shaded from its records file), "independent" (pt or per-frame caching:
/// any frame alone) or "sequential" (one-pass temporal modes: each frame needs the one before).
static nlohmann::json dryRunJson(const Scene &scene, const RenderJob &job, RenderMode mode, const TemporalPlan &temporal, bool cached) {
    const bool temporalCache = cached && temporal.mode != TemporalMode::Off;
    const char *kind = !temporalCache ? "independent" : temporal.mode == TemporalMode::Interpolated ? "two-pass" : "sequential";
    return {{"scene", scene.path},
            {"scene_hash", hashHex(scene.contentHash)},
            {"mode", renderModeNames().name(mode)},
            {"temporal", temporalModeNames().name(temporal.mode)},
            {"job", kind},
            {"first_frame", job.firstFrame},
            {"last_frame", job.lastFrame},
            {"frames", job.lastFrame - job.firstFrame + 1},
            {"resolution", {job.render.width, job.render.height}},
            {"result_settings", job.resultSettings()}};
}

/// The records file of --records-in, checked against this job before anything is written: the same scene and
/// settings but for the frames, which are the file's sequence, and --frames within them.
static std::optional<RecordsFile> recordsInput(const RenderJob &job, const Scene &scene, const CheckpointHeader &header) {
    if (job.recordsIn.empty()) return std::nullopt;
    if (job.resume) throw InputError("trc render: --records-in and --resume: a range shaded from a records file has no checkpoint to resume");
    if (!job.recordsOut.empty()) throw InputError("trc render: --records-in and --records-out: pass 1 writes the records file, pass 2 reads it");
    RecordsFile file = readRecordsFile(job.recordsIn, scene.objects.size());
    CheckpointHeader expected = header;
    expected.settings["frames"] = {file.firstFrame, file.lastFrame};
    checkRecordsJob(job.recordsIn, file.header, expected);
    if (job.firstFrame < file.firstFrame || job.lastFrame > file.lastFrame)
        throw InputError(job.recordsIn + ": holds pass 1 of frames " + std::to_string(file.firstFrame) + ":" + std::to_string(file.lastFrame) +
                         ", not --frames " + std::to_string(job.firstFrame) + ":" + std::to_string(job.lastFrame));
    return file;
}

/// stats.json "materials": the scene's material names in order, so that the EXRs' material.id indexes them.
static nlohmann::json materialNames(const Scene &scene) {
    nlohmann::json names = nlohmann::json::array();
    for (const Material &m : scene.materials) names.push_back(m.name);
    return names;
}

static TemporalJob temporalJob(const RenderJob &job, const TemporalPlan &temporal, const Effects &effects, int firstFrame, int lastFrame) {
    return {firstFrame, lastFrame, job.render, job.cache, job.temporal, temporal.mode, temporal.neverExpire, effects.lightsMove(), job.quiet};
}

int renderCommand(const std::vector<std::string> &argv) {
    const ParsedArgs args = parseArgs(renderCommandSpec(), argv);
    if (printHelpIfAsked(renderCommandSpec(), args)) return 0;
    const Timer tLoad;
    const Scene scene = loadScene(args.positionals[0], sceneOptions(args));
    const double loadSeconds = tLoad.seconds();
    const RenderJob job = resolveRenderJob(scene, args);
    const Effects effects = analyzeEffects(scene);
    const RenderMode mode = concreteMode(job.mode, effects);
    printSceneMessages(scene);

    const CheckpointHeader header{TRC_VERSION, scene.contentHash, job.resultSettings()};
    std::optional<RecordsFile> recordsIn = recordsInput(job, scene, header);
    // The sequence: the records file's with --records-in (its frames are shaded from it), else --frames.
    const int seqFirst = recordsIn ? recordsIn->firstFrame : job.firstFrame, seqLast = recordsIn ? recordsIn->lastFrame : job.lastFrame;
    const bool cached = isCacheMode(mode);
    const TemporalPlan temporal = cached ? planTemporal(job.temporal.mode, effects.lightingChanges(), seqLast - seqFirst + 1) : TemporalPlan{TemporalMode::Off, false, "pt"};
    const bool temporalCache = cached && temporal.mode != TemporalMode::Off;
    if (job.dryRun) {
        std::cout << dryRunJson(scene, job, mode, temporal, cached).dump(2) << "\n";
        return 0;
    }
    if (!job.recordsOut.empty() && !(temporalCache && temporal.mode == TemporalMode::Interpolated))
        throw InputError("trc render: --records-out: the job is not temporal two-pass (mode " + std::string(renderModeNames().name(mode)) + ", temporal " +
                         temporalModeNames().name(temporal.mode) + "): it has no pass 1 to write");
    if (!job.recordsOut.empty() && job.resume) throw InputError("trc render: --records-out and --resume: pass 1 alone has no checkpoint to resume");
    const std::optional<Checkpoint> saved = resumePoint(job, header);
    if (saved && saved->complete) {
        if (!job.quiet) std::cout << "trc render: nothing to resume: every frame in " << job.outDir << " is rendered\n";
        return 0;
    }
    const RenderThreads threads(job.threads);
    Accel accel(scene);
    const Timer tPlan;
    const ShadingPlan plan = cached ? shadingPlanFor(mode, scene, job.cache) : ShadingPlan();
    const double planSeconds = tPlan.seconds();
    const int count = job.lastFrame - job.firstFrame + 1;
    if (!job.recordsOut.empty()) {
        const Timer tPass;
        RecordsFile file{header, job.firstFrame, job.lastFrame, TemporalState()};
        TemporalJob tj = temporalJob(job, temporal, effects, job.firstFrame, job.lastFrame);
        tj.shadeLast = job.firstFrame - 1; // pass 1 only
        renderTemporalSequence(accel, plan, tj, [](int, const FrameResult &, const TemporalFrameStats &, const std::vector<RecordLife> &) {}, &file.state);
        writeRecordsFile(job.recordsOut, file);
        if (!job.quiet)
            std::cout << "trc: pass 1 of " << count << " frame(s) of " << scene.path << " in " << tPass.seconds() << " s -> " << job.recordsOut << " ("
                      << std::filesystem::file_size(job.recordsOut) << " bytes)\n";
        return 0;
    }
    const std::string ckptPath = checkpointPath(job.outDir);
    TemporalState state = recordsIn ? std::move(recordsIn->state) : saved && temporalCache ? restoredState(*saved, job.outDir, scene.objects.size()) : TemporalState();
    if (recordsIn) {
        state.recordsNext = seqLast + 1; // pass 1 is done
        state.shadeNext = job.firstFrame;
    }
    const bool dirExisted = std::filesystem::is_directory(job.outDir);
    makeOutputDir(job.outDir); // only now: bad input leaves nothing behind
    std::vector<std::string> written; // the files this run made, removed if it runs out of memory
    try {
        probeFrameBuffer(job);
        if (saved) removeStaleTemporaries(job.outDir);
        Checkpoint checkpoint;
        checkpoint.header = header;
        checkpoint.generation = saved ? saved->generation : hashString(std::to_string(::getpid()) + ":" + std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
        if (!saved) std::filesystem::remove(ckptPath); // a new render: an old checkpoint must not be taken for its own
        std::optional<RecordsJournal> journal;
        const bool journaled = temporalCache && !recordsIn; // pass 2 from a records file changes no records
        if (journaled && saved) journal.emplace(recordsJournalPath(job.outDir), checkpoint.generation, saved->recordsLength);
        else if (journaled) journal.emplace(recordsJournalPath(job.outDir), checkpoint.generation);

        nlohmann::json stats = {{"trc_version", TRC_VERSION},
                                {"scene", scene.path},
                                {"scene_hash", hashHex(scene.contentHash)},
                                {"settings", job.toJson(threads.count())},
                                {"mode", renderModeNames().name(mode)},
                                {"effects", effects.toJson()},
                                {"materials", materialNames(scene)},
                                {"seconds_shading_plan", planSeconds},
                                {"seconds_scene_load", loadSeconds},
                                {"seconds_bvh_build", accel.buildSeconds()},
                                {"packet_width", accel.packetWidth()},
                                {"frames", nlohmann::json::array()}};
        if (cached) stats["temporal"] = {{"mode", temporalModeNames().name(temporal.mode)}, {"never_expire", temporal.neverExpire}, {"max_lifespan", maxLifespanJson(maxLifespanFor(job.temporal, temporal.mode))}, {"why", temporal.why}};
        const int resumeAt = saved ? std::max(job.firstFrame, saved->nextFrame) : job.firstFrame;
        if (saved) {
            stats = nlohmann::json::parse(saved->stats, nullptr, false);
            if (!stats.is_object()) throw InputError(ckptPath + ": corrupt checkpoint: its stats are not JSON");
            stats["resumed_at_frames"].push_back(resumeAt);
            if (!job.quiet) std::cerr << "trc render: resuming " << job.outDir << " at frame " << resumeAt << "\n";
        }
        const double before = saved ? saved->elapsedSeconds : 0.0;
        const Timer start;
        auto elapsed = [&] { return before + start.seconds(); };
        double checkpointSeconds = saved ? stats.value("seconds_checkpoints", 0.0) : 0.0;
        // After every frame (and pass-1 frame): where the render stands, atomically, after the journal entry of the records that changed.
        auto saveCheckpoint = [&](int nextFrame, TemporalState *ts, bool recordsChanged) {
            const Timer t0;
            if (ts && recordsChanged) {
                // The entry goes to the journal 4 MB at a time (a frame of followed records' traces can hold hundreds);
                // the checkpoint vouches for it once it is whole.
                uint64_t length = checkpoint.recordsLength;
                BinaryWriter w([&](const std::string &bytes) { length = journal->append(bytes); }, size_t(4) << 20);
                writeTemporalJournal(*ts, ts->recordsNext - 1, w);
                w.flush();
                checkpoint.recordsLength = length;
            }
            checkpoint.nextFrame = nextFrame;
            checkpoint.recordsNext = ts ? ts->recordsNext : nextFrame;
            checkpoint.elapsedSeconds = elapsed();
            checkpoint.stats = stats.dump();
            writeCheckpoint(ckptPath, checkpoint);
            checkpointSeconds += t0.seconds();
        };
        // Writes one frame's images and its stats.json entry (stats.json is rewritten after every frame).
        auto writeFrame = [&](int f, const FrameResult &result, double seconds, nlohmann::json extra, const Image *debug) {
            if (debug && !job.debugRecords.empty() && f == job.lastFrame) writePng(*debug, job.debugRecords, job.exposure);
            for (const char *ext : {"exr", "png"}) written.push_back(frameName(job.outDir, f, ext));
            writeFrameExr(result.image, result.albedo, result.normal, result.material, frameName(job.outDir, f, "exr"));
            writePng(result.image, frameName(job.outDir, f, "png"), job.exposure);
            nlohmann::json frame = {{"frame", f},
                                    {"seconds", seconds},
                                    {"rays", {{"camera", result.rays.camera}, {"shadow", result.rays.shadow}, {"indirect", result.rays.indirect}}},
                                    {"invalid_samples", result.invalidSamples}};
            frame.update(extra);
            stats["frames"].push_back(frame);
            stats["total_seconds"] = elapsed();
            stats["seconds_checkpoints"] = checkpointSeconds; // writing OUT/checkpoint.trc, part of total_seconds
            stats["peak_rss_mb"] = std::max(stats.value("peak_rss_mb", 0.0), peakRssMb());
            writeTextAtomically((std::filesystem::path(job.outDir) / "stats.json").string(), stats.dump(2) + "\n");
        };
        if (temporalCache) {
            TemporalJob tj = temporalJob(job, temporal, effects, seqFirst, seqLast);
            tj.shadeLast = job.lastFrame;
            auto sink = [&](int f, const FrameResult &result, const TemporalFrameStats &ts, const std::vector<RecordLife> &lives) {
                const Image debug = job.debugRecords.empty() ? Image() : drawLifespans(result.image, frameCamera(scene, f, job.render), lives, std::min(tj.maxLifespan(), count));
                writeFrame(f, result, ts.secondsFrame, temporalFrameJson(ts), &debug);
            };
            renderTemporalSequence(accel, plan, tj, sink, &state,
                                   [&](TemporalState &ts, bool recordsChanged) { saveCheckpoint(std::max(job.firstFrame, ts.shadeNext), &ts, recordsChanged); });
        } else {
            const int tiles = tileCount(job.render.width, job.render.height);
            for (int f = resumeAt; f <= job.lastFrame; ++f) {
                const int index = f - job.firstFrame, done = f - resumeAt;
                std::string label = "frame " + std::to_string(f) + " (" + std::to_string(index + 1) + "/" + std::to_string(count) + ")";
                if (done > 0) label += ", sequence ETA " + std::to_string(int((elapsed() - before) / done * (job.lastFrame + 1 - f) + 0.5)) + "s";
                ProgressReporter progress(uint64_t(tiles), label, job.quiet);
                CacheFrameStats cacheStats;
                FrameRecords records;
                const FrameResult result = cached ? renderCacheFrame(accel, f, job.render, job.cache, plan, &progress, cacheStats, &records)
                                                  : renderFrame(accel, f, job.render, &progress);
                progress.done();
                const Image debug = job.debugRecords.empty() ? Image() : drawRecords(result.image, frameCamera(scene, f, job.render), records);
                writeFrame(f, result, progress.elapsedSeconds(), cached ? cacheFrameJson(cacheStats) : nlohmann::json::object(), &debug);
                saveCheckpoint(f + 1, nullptr, false);
            }
        }
        checkpoint.complete = true;
        checkpoint.recordsLength = 0;
        saveCheckpoint(job.lastFrame + 1, nullptr, false);
        if (journal) {
            journal.reset();
            std::filesystem::remove(recordsJournalPath(job.outDir)); // a complete render needs no records
        }
        if (!job.quiet)
            std::cout << "trc: rendered " << count << " frame(s) of " << scene.path << " in " << stats["total_seconds"].get<double>() << " s -> "
                      << frameName(job.outDir, job.firstFrame, "png") << (count > 1 ? " ..." : "") << " (EXR beside it, stats in "
                      << (std::filesystem::path(job.outDir) / "stats.json").string() << ")\n";
        return 0;
    } catch (const std::bad_alloc &) {
        removeWritten(job.outDir, written, !saved, dirExisted);
        throw ResourceError(outOfMemory(job, mode));
    }
}

} // namespace trc

// Resumable renders: a render killed at any moment (SIGKILL or SIGINT, in
// either pass of interpolated caching) and continued with --resume writes the
// same pixels as an uninterrupted run; a checkpoint made by another job, scene
// or trc is refused with a message naming what differs.
#include "apps/render/checkpoint.h"
#include "core/util/binary_io.h"
#include "core/util/error.h"
#include "core/image/image.h"
#include "tests/support/run_trc.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>
#include <unistd.h>

using namespace trc;
using test::runTrc;
using test::frameExr;
using test::samePixels;
using test::slurp;

namespace {

constexpr int kFrames = 8;

/// The render every case runs: the first frames of the glossy animated scene, small.
std::string jobArgs(const std::string &mode, const std::string &temporal, int frames = kFrames) {
    return test::sourcePath("scenes/glossy-spheres.json") + " --resolution 32x24 --spp 2 --frames 0:" + std::to_string(frames - 1) +
           " --hemisphere 6 --quiet --mode " + mode + " --temporal " + temporal;
}

/// Starts `trc render ARGS --out OUT` in the background (output discarded).
pid_t startRender(const std::string &args, const std::string &out) {
    const pid_t pid = fork();
    if (pid == 0) {
        const std::string cmd = "exec " + std::string(TRC_EXECUTABLE) + " render " + args + " --out " + out + " >/dev/null 2>&1";
        execl("/bin/sh", "sh", "-c", cmd.c_str(), (char *)nullptr);
        _exit(127);
    }
    return pid;
}

/// Sends `sig` to the render as soon as its checkpoint satisfies `reached`; true when the render was killed
/// before it finished (false: it finished first).
template <class Pred> bool interruptWhen(pid_t pid, const std::string &out, int sig, Pred reached) {
    const std::string path = checkpointPath(out);
    for (;;) {
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) return false;
        if (std::filesystem::exists(path)) {
            const Checkpoint c = readCheckpoint(path); // renamed into place: always whole
            if (reached(c)) {
                kill(pid, sig);
                waitpid(pid, &status, 0);
                return !c.complete && WIFSIGNALED(status);
            }
        }
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
}

/// A checkpoint of format 1 (trc before the format had its version in the records journal too) of a render that
/// stands at frame 1, written byte by byte as that trc wrote it: "TRCCKPT\n", uint32 1, then the fields.
std::string formatOneCheckpoint(const Checkpoint &c) {
    BinaryWriter w;
    for (char ch : std::string("TRCCKPT\n")) w.put(ch);
    w.put(uint32_t(1));
    w.put(c.header.trcVersion);
    w.put(c.header.sceneHash);
    w.put(c.header.settings.dump());
    w.put(c.generation);
    w.put(uint8_t(0)); // not complete
    w.put(int32_t(1)); // next frame
    w.put(int32_t(1)); // next records frame
    w.put(c.elapsedSeconds);
    w.put(c.stats);
    w.put(uint64_t(0)); // records length
    return w.bytes();
}

struct Case {
    const char *mode, *temporal;
    int signal;
    bool passOne; ///< interrupt in pass 1 (interpolated: no frame written yet), else after a few frames are written
};

} // namespace

TEST_CASE("resume: a render killed mid-sequence and resumed writes the same pixels as an uninterrupted one", "[resume]") {
    const Case c = GENERATE(Case{"radiance", "interpolated", SIGKILL, true}, Case{"radiance", "interpolated", SIGINT, false},
                            Case{"radiance", "lifespan", SIGKILL, false}, Case{"diffuse", "extrapolated", SIGKILL, false},
                            Case{"radiance", "off", SIGINT, false}, Case{"pt", "off", SIGKILL, false});
    INFO(c.mode << " --temporal " << c.temporal << (c.passOne ? ", interrupted in pass 1" : ", interrupted after frames were written") << ", signal " << c.signal);
    test::TempDir dir;
    const std::string args = jobArgs(c.mode, c.temporal), whole = dir.file("whole"), cut = dir.file("cut");
    REQUIRE(runTrc(dir, "render " + args + " --out " + whole).status == 0);

    const pid_t pid = startRender(args, cut);
    const bool interrupted = interruptWhen(pid, cut, c.signal, [&](const Checkpoint &k) { return c.passOne ? k.recordsNext >= 3 : k.nextFrame >= 3; });
    REQUIRE(interrupted); // the render must not have finished: the case would test nothing
    const Checkpoint at = readCheckpoint(checkpointPath(cut));
    CHECK(!at.complete);
    CHECK(at.nextFrame < kFrames);
    if (c.passOne) CHECK(!std::filesystem::exists(frameExr(cut, 0)));

    const test::Run resumed = runTrc(dir, "render " + args + " --out " + cut + " --resume");
    REQUIRE(resumed.status == 0);
    for (int f = 0; f < kFrames; ++f) {
        INFO("frame " << f);
        CHECK(samePixels(frameExr(whole, f), frameExr(cut, f)));
    }
    const nlohmann::json stats = nlohmann::json::parse(slurp(cut + "/stats.json"));
    REQUIRE(stats["frames"].size() == size_t(kFrames));
    for (int f = 0; f < kFrames; ++f) CHECK(stats["frames"][size_t(f)]["frame"] == f);
    CHECK(stats["resumed_at_frames"].size() == 1);
    CHECK(readCheckpoint(checkpointPath(cut)).complete);
    for (const auto &e : std::filesystem::directory_iterator(cut)) CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("resume: a checkpoint of another job, scene or format is refused, naming what differs", "[resume]") {
    test::TempDir dir;
    const std::string text = R"({"frames": 3,
      "camera": {"resolution": [16, 16], "fov": 60, "keys": [{"frame": 0, "eye": [0, 1, 3], "target": [0, 0.5, 0], "up": [0, 1, 0]}]},
      "materials": {"white": {"type": "diffuse", "albedo": [0.7, 0.7, 0.7]}, "lamp": {"type": "emitter", "radiance": [5, 5, 5]}},
      "objects": [
        {"name": "floor", "quad": {"origin": [-2, 0, 2], "edge_u": [4, 0, 0], "edge_v": [0, 0, -4]}, "material": "white"},
        {"name": "ball", "sphere": {"center": [0, 0, 0], "radius": 0.4}, "material": "white",
         "keys": [{"frame": 0, "translate": [-0.5, 0.4, 0]}, {"frame": 2, "translate": [0.5, 0.4, 0]}]},
        {"name": "light", "quad": {"origin": [-0.5, 2, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1]}, "material": "lamp"}]})";
    const std::string scene = test::writeFile(dir.file("scene.json"), text);
    const std::string out = dir.file("out"), base = scene + " --quiet --out " + out;
    REQUIRE(runTrc(dir, "render " + base + " --mode diffuse").status == 0);
    const std::string saved = slurp(checkpointPath(out));
    std::string written = saved; // what the checkpoint must still be after a refusal

    SECTION("a finished render has nothing to resume") {
        const test::Run r = runTrc(dir, "render " + base + " --mode diffuse --resume");
        CHECK(r.status == 0);
        CHECK(r.err.empty());
    }
    SECTION("other settings") {
        const test::Run r = runTrc(dir, "render " + base + " --mode diffuse --resume --spp 3 --accuracy 0.5");
        CHECK(r.status == 2);
        CHECK(test::lines(r.err) == 1);
        CHECK(r.err.find("checkpoint.trc: cannot resume: ") != std::string::npos);
        CHECK(r.err.find("--spp was 16, now 3") != std::string::npos);
        CHECK(r.err.find("--accuracy was 1.0, now 0.5") != std::string::npos);
    }
    SECTION("another mode") {
        const test::Run r = runTrc(dir, "render " + base + " --mode pt --resume");
        CHECK(r.status == 2);
        CHECK(r.err.find("--mode was \"diffuse\", now \"pt\"") != std::string::npos);
    }
    SECTION("a changed scene") {
        test::writeFile(scene, std::string(text).replace(text.find("0.7, 0.7, 0.7"), 13, "0.7, 0.7, 0.6"));
        const test::Run r = runTrc(dir, "render " + base + " --mode diffuse --resume");
        CHECK(r.status == 2);
        CHECK(r.err.find("the scene or its meshes changed") != std::string::npos);
    }
    SECTION("a truncated checkpoint") {
        written = saved.substr(0, saved.size() / 2);
        test::writeFile(checkpointPath(out), written);
        const test::Run r = runTrc(dir, "render " + base + " --mode diffuse --resume");
        CHECK(r.status == 2);
        CHECK(test::lines(r.err) == 1);
        CHECK(r.err.find("corrupt checkpoint at byte") != std::string::npos);
    }
    SECTION("a checkpoint of the previous format") {
        written = formatOneCheckpoint(readCheckpoint(checkpointPath(out)));
        test::writeFile(checkpointPath(out), written);
        std::filesystem::remove(frameExr(out, 1));
        const test::Run r = runTrc(dir, "render " + base + " --mode diffuse --resume");
        CHECK(r.status == 2);
        CHECK(test::lines(r.err) == 1);
        CHECK(r.err.find("checkpoint.trc: checkpoint format 1, this trc reads format 6; render without --resume to start again") != std::string::npos);
        CHECK(!std::filesystem::exists(frameExr(out, 1))); // nothing rendered
    }
    SECTION("not a checkpoint") {
        test::writeFile(checkpointPath(out), "hello");
        written = "hello";
        const test::Run r = runTrc(dir, "render " + base + " --mode diffuse --resume");
        CHECK(r.status == 2);
        CHECK(r.err.find("not a trc checkpoint") != std::string::npos);
    }
    CHECK(slurp(checkpointPath(out)) == written);
}

TEST_CASE("resume: without a checkpoint --resume renders from the start", "[resume]") {
    test::TempDir dir;
    const std::string out = dir.file("out");
    const test::Run r = runTrc(dir, "render " + jobArgs("pt", "off", 2) + " --out " + out + " --resume");
    CHECK(r.status == 0);
    CHECK(r.err.find("no checkpoint") != std::string::npos);
    CHECK(std::filesystem::exists(frameExr(out, 1)));
    CHECK(readCheckpoint(checkpointPath(out)).complete);
}

TEST_CASE("resume: a records journal of another format is refused", "[resume]") {
    test::TempDir dir;
    const std::string path = dir.file("checkpoint-records.trc");
    { RecordsJournal journal(path, 7); }
    CHECK(RecordsJournal::entries(path, 7, 20).empty()); // magic, format, generation: 20 bytes
    std::string bytes = slurp(path);
    bytes[8] = '\x01'; // the format, uint32 little-endian after the magic: 1
    test::writeFile(path, bytes);
    CHECK_THROWS_WITH(RecordsJournal::entries(path, 7, 20),
                      Catch::Contains("checkpoint-records.trc: records journal format 1, this trc reads format 6; render without --resume to start again"));
}

TEST_CASE("binary reader: a truncated buffer or an overlong length is one InputError naming the file and byte", "[resume]") {
    BinaryWriter w;
    w.put(uint32_t(7));
    w.put(std::string("records"));
    w.putVector(std::vector<float>{1.0f, 2.0f});
    const std::string whole = w.bytes();
    {
        BinaryReader in(whole, "f.ckpt");
        CHECK(in.get<uint32_t>() == 7);
        CHECK(in.getString() == "records");
        CHECK(in.getVector<float>() == std::vector<float>{1.0f, 2.0f});
        CHECK(in.atEnd());
    }
    for (size_t cut = 0; cut < whole.size(); ++cut) {
        const std::string part = whole.substr(0, cut);
        BinaryReader in(part, "f.ckpt");
        CHECK_THROWS_WITH((in.get<uint32_t>(), in.getString(), in.getVector<float>()), Catch::Contains("f.ckpt: corrupt checkpoint at byte"));
    }
    std::string overlong = whole;
    overlong[4] = '\x7f'; // the string's length: far past the end
    BinaryReader in(overlong, "f.ckpt");
    in.get<uint32_t>();
    CHECK_THROWS_WITH(in.getString(), Catch::Contains("runs past the end"));
}

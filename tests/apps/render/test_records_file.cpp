// The records file of interpolated temporal caching (trc render --records-out / --records-in, tools/farm):
// frames shaded from it, in any range, are bit-identical to a whole single-process run; a file that is
// truncated, corrupt or of another scene or settings is refused in one line, exit 2, nothing written.
#include "apps/render/checkpoint.h"
#include "tests/support/run_trc.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>

using namespace trc;
using test::frameExr;
using test::runTrc;
using test::samePixels;
using test::slurp;

namespace {

constexpr int kFrames = 6;

/// The job but for its frames (--frames: the sequence of pass 1, the range of pass 2).
std::string jobArgs(const std::string &mode) {
    return test::sourcePath("scenes/glossy-spheres.json") + " --resolution 24x16 --spp 2 --hemisphere 6 --quiet --temporal interpolated --mode " + mode;
}

struct Range {
    int first, last;
};

} // namespace

TEST_CASE("records file: frames shaded from it equal a whole run's, bit for bit", "[records-file]") {
    const std::string mode = GENERATE(std::string("radiance"), std::string("diffuse"));
    INFO("--mode " << mode);
    test::TempDir dir;
    const std::string args = jobArgs(mode), sequence = " --frames 0:" + std::to_string(kFrames - 1), whole = dir.file("whole"), records = dir.file("pass1.trc");
    REQUIRE(runTrc(dir, "render " + args + sequence + " --out " + whole).status == 0);
    const test::Run pass1 = runTrc(dir, "render " + args + sequence + " --records-out " + records);
    REQUIRE(pass1.status == 0);
    CHECK(std::filesystem::file_size(records) > 0);

    const nlohmann::json wholeStats = nlohmann::json::parse(slurp(whole + "/stats.json"));
    for (const Range r : {Range{0, kFrames - 1}, Range{0, 0}, Range{2, 4}, Range{kFrames - 1, kFrames - 1}}) {
        INFO("--frames " << r.first << ":" << r.last);
        const std::string out = dir.file("range-" + std::to_string(r.first) + "-" + std::to_string(r.last));
        const test::Run run =
            runTrc(dir, "render " + args + " --records-in " + records + " --frames " + std::to_string(r.first) + ":" + std::to_string(r.last) + " --out " + out);
        REQUIRE(run.status == 0);
        for (int f = 0; f < kFrames; ++f) {
            INFO("frame " << f);
            const bool inRange = f >= r.first && f <= r.last;
            CHECK(std::filesystem::exists(frameExr(out, f)) == inRange);
            if (inRange) CHECK(samePixels(frameExr(whole, f), frameExr(out, f)));
        }
        // The frames' record statistics are the whole run's (pass 1's, carried in the file).
        const nlohmann::json stats = nlohmann::json::parse(slurp(out + "/stats.json"));
        REQUIRE(stats["frames"].size() == size_t(r.last - r.first + 1));
        for (const nlohmann::json &frame : stats["frames"]) {
            const nlohmann::json &w = wholeStats["frames"][frame["frame"].get<size_t>()];
            for (const char *key : {"records_created", "records_alive", "records_expired", "lifespan_histogram"}) CHECK(frame[key] == w[key]);
        }
        CHECK(stats["temporal"] == wholeStats["temporal"]);
    }
}

TEST_CASE("records file: --dry-run says what the job is", "[records-file]") {
    test::TempDir dir;
    const std::string scene = test::sourcePath("scenes/glossy-spheres.json");
    auto dry = [&](const std::string &options) {
        const test::Run r = runTrc(dir, "render " + scene + " --frames 0:7 --dry-run " + options + " --out " + dir.file("never"));
        REQUIRE(r.status == 0);
        return nlohmann::json::parse(r.out);
    };
    const nlohmann::json twoPass = dry("--mode radiance --temporal interpolated");
    CHECK(twoPass["job"] == "two-pass");
    CHECK(twoPass["frames"] == 8);
    CHECK(twoPass["mode"] == "radiance");
    CHECK(dry("--mode pt")["job"] == "independent");
    CHECK(dry("--mode diffuse --temporal off")["job"] == "independent");
    CHECK(dry("--mode diffuse --temporal lifespan")["job"] == "sequential");
    CHECK(!std::filesystem::exists(dir.file("never")));
}

TEST_CASE("records file: a truncated, corrupt or other job's file is refused, nothing written", "[records-file]") {
    test::TempDir dir;
    // The job without its frames: pass 1 covers 0:5, the refused runs ask for `range`.
    std::string options = test::sourcePath("scenes/glossy-spheres.json") + " --resolution 24x16 --spp 2 --hemisphere 6 --quiet --temporal interpolated --mode diffuse";
    const std::string records = dir.file("pass1.trc"), out = dir.file("out");
    REQUIRE(runTrc(dir, "render " + options + " --frames 0:5 --records-out " + records).status == 0);
    const std::string bytes = slurp(records);
    std::string range = "1:2", expect;

    SECTION("truncated") {
        test::writeFile(records, bytes.substr(0, bytes.size() - 7));
        expect = "corrupt";
    }
    SECTION("corrupt: one byte of the records flipped") {
        std::string flipped = bytes;
        flipped[flipped.size() - 40] ^= 0x10;
        test::writeFile(records, flipped);
        expect = "checksum does not match";
    }
    SECTION("not a records file") {
        test::writeFile(records, "TRCCKPT\nnot this");
        expect = "not a trc records file";
    }
    SECTION("other settings") {
        options += " --seed 3";
        expect = "records of another job: --seed was 0, now 3";
    }
    SECTION("another scene") {
        options.replace(options.find("glossy-spheres"), 14, "moving-light");
        expect = "records of another job: the scene or its meshes changed";
    }
    SECTION("frames outside the file's sequence") {
        range = "4:7";
        expect = "holds pass 1 of frames 0:5, not --frames 4:7";
    }
    const test::Run r = runTrc(dir, "render " + options + " --records-in " + records + " --frames " + range + " --out " + out);
    CHECK(r.status == 2);
    CHECK(test::lines(r.err) == 1);
    CHECK(r.err.find(records) != std::string::npos);
    CHECK(r.err.find(expect) != std::string::npos);
    CHECK(!std::filesystem::exists(out));
}

TEST_CASE("records file: --records-out refuses a job with no pass 1", "[records-file]") {
    test::TempDir dir;
    const std::string records = dir.file("pass1.trc");
    const test::Run r = runTrc(dir, "render " + test::sourcePath("scenes/glossy-spheres.json") + " --frames 0:1 --mode pt --quiet --records-out " + records);
    CHECK(r.status == 2);
    CHECK(test::lines(r.err) == 1);
    CHECK(r.err.find("not temporal two-pass") != std::string::npos);
    CHECK(!std::filesystem::exists(records));
}

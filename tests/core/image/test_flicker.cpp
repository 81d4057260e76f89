// The temporal error (flicker) metric of image sequences and trc diff's sequence mode.
#include "tests/support/run_trc.h"
#include "tests/support/test_util.h"

#include "core/image/image_metrics.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sstream>

using namespace trc;
using test::Run;
using test::runTrc;
using test::slurp;

namespace {

/// A w x h frame whose pixel p, channel c holds f(p, c).
template <class F> Image frameOf(int w, int h, F f) {
    Image im(w, h);
    for (size_t p = 0; p < im.pixels.size(); ++p)
        for (int c = 0; c < 3; ++c) im.pixels[p][c] = float(f(p, c));
    return im;
}

/// T frames of a smoothly changing pattern plus `offset`.
std::vector<Image> ramp(int frames, double offset) {
    std::vector<Image> seq;
    for (int t = 0; t < frames; ++t) seq.push_back(frameOf(4, 3, [&](size_t p, int c) { return 0.1 * t + 0.01 * double(p) + 0.2 * c + offset; }));
    return seq;
}

void writeSequence(const std::string &dir, const std::vector<Image> &seq, int firstFrame) {
    std::filesystem::create_directories(dir);
    for (size_t t = 0; t < seq.size(); ++t) {
        char name[32];
        std::snprintf(name, sizeof name, "/frame_%04d.exr", firstFrame + int(t));
        writeExr(seq[t], dir + name);
    }
}

} // namespace

TEST_CASE("temporalError of a test drifting from its reference by c_t everywhere is |c_t - c_(t-1)| per step", "[flicker]") {
    // I_t = R_t + c_t at every pixel and channel: each step's change differs from the reference's by c_t - c_(t-1)
    // everywhere, so e_t = |c_t - c_(t-1)|: 0.1, 0, 0.25, 0.3, and E = 0.65 / 4.
    const std::vector<double> c = {0.0, 0.1, 0.1, 0.35, 0.05};
    const std::vector<Image> ref = ramp(5, 0.0);
    std::vector<Image> test;
    for (size_t t = 0; t < ref.size(); ++t) test.push_back(frameOf(4, 3, [&](size_t p, int ch) { return ref[t].pixels[p][ch] + c[t]; }));
    const std::vector<double> perFrame = temporalErrorPerFrame(test, ref);
    REQUIRE(perFrame.size() == 4);
    for (size_t t = 1; t < c.size(); ++t) CHECK(perFrame[t - 1] == Approx(std::abs(c[t] - c[t - 1])).margin(1e-6));
    CHECK(temporalError(test, ref) == Approx(0.65 / 4).epsilon(1e-5));
    CHECK(temporalError({test[3]}, {ref[0]}) == 0.0); // fewer than 2 frames: no step
    CHECK(temporalErrorPerFrame({}, {}).empty());
}

TEST_CASE("temporalError ignores a constant offset, it only sees changes", "[flicker]") {
    const std::vector<Image> ref = ramp(5, 0.0), test = ramp(5, 0.25);
    CHECK(compareImages(test[2], ref[2]).rmse == Approx(0.25).epsilon(1e-5));
    CHECK(temporalError(test, ref) == Approx(0.0).margin(1e-6));
}

TEST_CASE("temporalError of a test alternating +d and -d against a static reference is the RMS of 2d", "[flicker]") {
    // Pixel p of frame t is base + s_p (-1)^t d with a per-pixel sign s_p: each step changes every value by +-2d.
    const double d = 0.05;
    const Image base = frameOf(5, 4, [](size_t p, int c) { return 0.3 + 0.02 * double(p % 7) + 0.1 * c; });
    std::vector<Image> test, ref(6, base);
    for (int t = 0; t < 6; ++t)
        test.push_back(frameOf(5, 4, [&](size_t p, int c) { return base.pixels[p][c] + ((p + size_t(t)) % 2 ? d : -d); }));
    const std::vector<double> perFrame = temporalErrorPerFrame(test, ref);
    REQUIRE(perFrame.size() == 5);
    for (double e : perFrame) CHECK(e == Approx(2 * d).epsilon(1e-5));
    CHECK(temporalError(test, ref) == Approx(2 * d).epsilon(1e-5));
    // Swapping the roles gives the same value: the reference's missing changes count as much.
    CHECK(temporalError(ref, test) == Approx(2 * d).epsilon(1e-5));
}

TEST_CASE("maxFrameJump is the largest RMS frame-to-frame change", "[flicker]") {
    // 1x1 frames: RGB (0,0,0) -> (0.1,0.1,0.1) -> (0.1,0.4,0.1) -> (0.1,0.4,0.1): jumps 0.1, 0.3/sqrt(3), 0.
    const std::vector<Color3f> values = {Color3f(0, 0, 0), Color3f(0.1f, 0.1f, 0.1f), Color3f(0.1f, 0.4f, 0.1f), Color3f(0.1f, 0.4f, 0.1f)};
    std::vector<Image> seq;
    for (const Color3f &v : values) seq.push_back(frameOf(1, 1, [&](size_t, int c) { return v[c]; }));
    CHECK(frameJump(seq[1], seq[0]) == Approx(0.1).epsilon(1e-6));
    CHECK(frameJump(seq[3], seq[2]) == 0.0);
    CHECK(maxFrameJump(seq) == Approx(0.3 / std::sqrt(3.0)).epsilon(1e-6));
    CHECK(maxFrameJump({seq[0]}) == 0.0);
}

TEST_CASE("trc diff of two directories reports per-frame errors, flicker and jumps as JSON", "[flicker]") {
    test::TempDir dir;
    const std::vector<Image> ref = ramp(3, 0.0);
    std::vector<Image> test = ramp(3, 0.1);
    test[1].pixels[0] += Color3f(0.5f, 0.5f, 0.5f); // one pixel pops in frame 1
    writeSequence(dir.file("test"), test, 7);
    writeSequence(dir.file("ref"), ref, 7);
    const Run r = runTrc(dir, "diff " + dir.file("test") + " " + dir.file("ref") + " --json");
    INFO(r.err);
    REQUIRE(r.status == 0);
    const auto m = nlohmann::json::parse(r.out);
    REQUIRE(m["frames"].size() == 3);
    CHECK(m["frames"][0]["frame"] == 7);
    CHECK(m["frames"][2]["frame"] == 9);
    for (int t = 0; t < 3; ++t) {
        const ImageDiff d = compareImages(test[size_t(t)], ref[size_t(t)]);
        CHECK(m["frames"][t]["rmse"].get<double>() == Approx(d.rmse).epsilon(1e-9));
        CHECK(m["frames"][t]["relmse"].get<double>() == Approx(d.relmse).epsilon(1e-9));
        CHECK(m["frames"][t]["mae"].get<double>() == Approx(d.mae).epsilon(1e-9));
    }
    const std::vector<double> perFrame = temporalErrorPerFrame(test, ref);
    REQUIRE(m["flicker_per_frame"].size() == 2);
    CHECK(m["flicker_per_frame"][0].get<double>() == Approx(perFrame[0]).epsilon(1e-9));
    CHECK(m["flicker"].get<double>() == Approx(temporalError(test, ref)).epsilon(1e-9));
    CHECK(m["flicker"].get<double>() > 0.05);
    CHECK(m["max_jump_test"].get<double>() == Approx(maxFrameJump(test)).epsilon(1e-9));
    CHECK(m["max_jump_reference"].get<double>() == Approx(maxFrameJump(ref)).epsilon(1e-9));
    for (const char *k : {"mean_rmse", "mean_relmse", "mean_mae"}) CHECK(m.contains(k));
    const Run text = runTrc(dir, "diff " + dir.file("test") + " " + dir.file("ref"));
    CHECK(text.status == 0);
    CHECK(text.out.find("flicker (temporal error)") != std::string::npos);
}

TEST_CASE("trc diff of directories: missing frames, sizes and --heatmap are one-line errors", "[flicker]") {
    test::TempDir dir;
    writeSequence(dir.file("a"), ramp(3, 0.0), 0);
    writeSequence(dir.file("b"), ramp(2, 0.0), 0);
    writeSequence(dir.file("big"), {Image(4, 3), Image(8, 8)}, 0);
    std::filesystem::create_directories(dir.file("empty"));
    const std::string a = dir.file("a"), b = dir.file("b"), big = dir.file("big");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"diff " + a + " " + b, "frame_0002.exr is missing"},
        {"diff " + b + " " + a, "frame_0002.exr is missing"},
        {"diff " + big + " " + b, "big/frame_0001.exr is 8x8 but " + b + "/frame_0001.exr is 4x3"},
        {"diff " + big + " " + big, "big/frame_0001.exr is 8x8 but " + big + "/frame_0000.exr is 4x3"},
        {"diff " + a + " " + b + " --heatmap " + dir.file("h.png"), "--heatmap"},
        {"diff " + a + " " + a + "/frame_0000.exr", "is a directory but"},
        {"diff " + a + " " + dir.file("empty"), "empty holds no frame_NNNN.exr files"},
    };
    for (const auto &[args, part] : cases) {
        INFO("trc " << args);
        const Run r = runTrc(dir, args);
        CHECK(r.status == 2);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
        CHECK(r.err.find(part) != std::string::npos);
        CHECK(r.out.empty());
    }
    CHECK_FALSE(std::filesystem::exists(dir.file("h.png")));
}

// Hidden from discovery ([.venv]): tests/CMakeLists.txt runs it through tests/venv_test.sh, which reports it
// as not run without the venv (and fails under CI=true).
TEST_CASE("tools/flicker.py agrees with trc diff", "[flicker][.venv]") {
    const std::string python = TRC_PYTHON; // tests/CMakeLists.txt: the tools venv, as for the other venv tests
    REQUIRE(std::filesystem::exists(python));
    test::TempDir dir;
    std::vector<Image> test = ramp(4, 0.1);
    test[2].pixels[3] += Color3f(0.3f, 0.0f, 0.7f);
    writeSequence(dir.file("test"), test, 0);
    writeSequence(dir.file("ref"), ramp(4, 0.0), 0);
    const Run trc = runTrc(dir, "diff --json " + dir.file("test") + " " + dir.file("ref"));
    const std::string out = dir.file("py.json");
    const std::string cmd = python + " " + test::sourcePath("tools/flicker.py") + " --json " + dir.file("test") + " " + dir.file("ref");
    const int rc = std::system((cmd + " >" + out).c_str());
    REQUIRE(trc.status == 0);
    REQUIRE(rc == 0);
    const auto c = nlohmann::json::parse(trc.out), py = nlohmann::json::parse(slurp(out));
    for (const char *k : {"flicker", "max_jump_test", "max_jump_reference"}) CHECK(py[k].get<double>() == Approx(c[k].get<double>()).epsilon(1e-6));
    REQUIRE(py["flicker_per_frame"].size() == c["flicker_per_frame"].size());
    for (size_t t = 0; t < c["flicker_per_frame"].size(); ++t)
        CHECK(py["flicker_per_frame"][t].get<double>() == Approx(c["flicker_per_frame"][t].get<double>()).epsilon(1e-6));
}

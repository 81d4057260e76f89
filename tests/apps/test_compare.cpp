// The labels of comparison pictures (drawLabel) and `trc compare` end to end:
// its output files, the per-class relMSE in compare.json, and bad input.
#include "tests/support/render_util.h"
#include "tests/support/run_trc.h"
#include "tests/support/test_util.h"

#include "core/image/image_label.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

using namespace trc;
using test::lines;
using test::Run;
using test::runTrc;
using test::slurp;

TEST_CASE("drawLabel draws inside its box only", "[compare]") {
    const Color3f grey = Color3f::Constant(0.5f), colour(1.0f, 0.5f, 0.25f);
    Image img(100, 30);
    for (Color3f &c : img.pixels) c = grey;
    const std::string text = "Ab1 %~";  // '~' is not in the font
    const int x0 = 3, y0 = 4, scale = 2;
    drawLabel(img, x0, y0, text, colour, scale);
    const int x1 = x0 + labelWidth(text, scale), y1 = y0 + labelHeight(scale);
    REQUIRE(x1 <= img.width);
    REQUIRE(y1 <= img.height);
    int textPixels = 0, boxPixels = 0, changedOutside = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const Color3f &c = img.at(x, y);
            if (x >= x0 && x < x1 && y >= y0 && y < y1) {
                textPixels += (c == colour).all();
                boxPixels += (c == 0.0f).all();
            } else {
                changedOutside += (c != grey).any();
            }
        }
    CHECK(textPixels > 0);
    CHECK(boxPixels > 0);
    CHECK(changedOutside == 0);
}

TEST_CASE("drawLabel clips at the image borders", "[compare]") {
    Image img(8, 6);
    drawLabel(img, -5, -3, "pt reference 1024 spp", Color3f::Ones(), 3);
    drawLabel(img, 6, 4, "\x01\xff?", Color3f::Ones());
    drawLabel(img, 0, 0, "", Color3f::Ones());
    bool lit = false;
    for (const Color3f &c : img.pixels) lit = lit || c.maxCoeff() > 0.0f;
    CHECK(lit);
}

TEST_CASE("trc compare writes the grid, compare.json and stats.json", "[compare]") {
    test::TempDir dir;
    const std::string out = dir.file("cmp");
    const Run r = runTrc(dir, "compare " + test::sourcePath("scenes/glossy-spheres.json") +
                                  " --resolution 32x32 --spp 2 --ref-spp 16 --bounces 2 --hemisphere 6 --quiet --out " + out + " --ref-cache " +
                                  dir.file("ref"));
    INFO(r.err);
    REQUIRE(r.status == 0);
    for (const char *f : {"compare.png", "compare.json", "stats.json", "diffuse.exr", "radiance.exr", "reference.exr"})
        CHECK(std::filesystem::exists(out + "/" + f));
    const auto json = nlohmann::json::parse(slurp(out + "/compare.json"));
    for (const char *mode : {"diffuse", "radiance"})
        for (const char *k : {"relmse_all", "relmse_glossy", "relmse_diffuse", "rmse", "seconds"}) {
            INFO(mode << " " << k);
            REQUIRE(json["modes"][mode][k].is_number());
            CHECK(std::isfinite(json["modes"][mode][k].get<double>()));
        }
    CHECK(json["modes"]["diffuse"]["radiance_records"] == 0);
    CHECK(json["modes"]["radiance"]["radiance_records"].get<uint64_t>() > 0);
    const int glossy = json["glossy_pixels"], diffuse = json["diffuse_pixels"];
    CHECK(glossy > 0);
    CHECK(diffuse > 0);
    CHECK(glossy + diffuse <= 32 * 32);
    CHECK(json["ratios"]["seconds"].is_number());
    // relMSE over all pixels, recomputed from the written images by the test's own formula (tests/support/render_util.h).
    const auto stats = nlohmann::json::parse(slurp(out + "/stats.json"));
    const Image reference = readExr(out + "/reference.exr");
    for (const char *mode : {"diffuse", "radiance"}) {
        const double rel = test::relMse(readExr(out + "/" + mode + ".exr"), reference);
        INFO(mode << ": relMSE of " << mode << ".exr against reference.exr " << rel);
        CHECK(json["modes"][mode]["relmse_all"].get<double>() == Approx(rel).epsilon(1e-9));
        CHECK(stats["modes"][mode]["relmse_all"].get<double>() == Approx(rel).epsilon(1e-9));
    }
    CHECK(stats["modes"]["radiance"]["frame_stats"].contains("radiance_lookups"));
    CHECK(r.out.find("relMSE glossy") != std::string::npos);
}

TEST_CASE("trc compare with bad input: one error line, exit status 2, nothing written", "[compare]") {
    test::TempDir dir;
    const std::string out = dir.file("cmp"), given = dir.file("given.exr");
    writeExr(Image(16, 16), given);
    // (options, the option the error line names): a bad option, a --reference of the wrong size, a missing one
    const std::vector<std::pair<std::string, std::string>> cases = {{"--ref-spp 0", "--ref-spp"},
                                                                    {"--resolution 32x24 --reference " + given, "--reference"},
                                                                    {"--resolution 32x24 --reference " + dir.file("missing.exr"), "--reference"}};
    for (const auto &[options, option] : cases) {
        const Run r = runTrc(dir, "compare " + test::sourcePath("scenes/glossy-spheres.json") + " " + options + " --quiet --out " + out +
                                      " --ref-cache " + dir.file("ref"));
        INFO(options << ": " << r.err);
        CHECK(r.status == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find(option) != std::string::npos);
        CHECK(r.out.empty());
        CHECK_FALSE(std::filesystem::exists(out));
        CHECK_FALSE(std::filesystem::exists(dir.file("ref")));
    }
}

TEST_CASE("trc compare --reference scores against the given image and renders no pt reference", "[compare]") {
    test::TempDir dir;
    const std::string out = dir.file("cmp"), given = dir.file("given.exr");
    Image ref(32, 24);
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) ref.at(x, y) = Color3f(0.01f * float(x), 0.02f * float(y), 0.3f);
    writeExr(ref, given);
    const Run r = runTrc(dir, "compare " + test::sourcePath("scenes/glossy-spheres.json") +
                                  " --resolution 32x24 --spp 2 --bounces 1 --hemisphere 6 --quiet --out " + out + " --ref-cache " +
                                  dir.file("ref") + " --reference " + given);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK_FALSE(std::filesystem::exists(dir.file("ref")));
    const auto json = nlohmann::json::parse(slurp(out + "/compare.json"));
    CHECK(json["reference"] == given);
    CHECK(json["ref_spp"].is_null());
    const Image written = readExr(out + "/reference.exr");
    REQUIRE(written.pixels.size() == ref.pixels.size());
    size_t differ = 0;
    for (size_t i = 0; i < ref.pixels.size(); ++i) differ += (written.pixels[i] != ref.pixels[i]).any();
    CHECK(differ == 0);
    for (const char *mode : {"diffuse", "radiance"}) {
        const double rel = test::relMse(readExr(out + "/" + mode + ".exr"), ref);
        INFO(mode << ": relMSE of " << mode << ".exr against the given image " << rel);
        CHECK(json["modes"][mode]["relmse_all"].get<double>() == Approx(rel).epsilon(1e-9));
    }
    CHECK(r.out.find("against reference given.exr") != std::string::npos);
}

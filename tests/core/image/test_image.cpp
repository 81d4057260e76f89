#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/image/frame_exr.h"
#include "core/image/image.h"
#include "core/image/image_metrics.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

static Image pattern(int w, int h) {
    Image im(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) im.at(x, y) = Color3f(float(x) * 0.37f, float(y) * 1e-3f, float(x * y) + 1e5f);
    return im;
}

TEST_CASE("EXR written then read back is bit-identical", "[image]") {
    test::TempDir dir;
    const Image a = pattern(17, 9);
    writeExr(a, dir.file("a.exr"));
    const Image b = readExr(dir.file("a.exr"));
    REQUIRE(b.width == 17);
    REQUIRE(b.height == 9);
    for (size_t i = 0; i < a.pixels.size(); ++i) CHECK((a.pixels[i] == b.pixels[i]).all());
}

TEST_CASE("a frame EXR's albedo, normal and material layers read back bit-identical, beside an unchanged colour", "[image][aov]") {
    test::TempDir dir;
    const Image colour = pattern(17, 9);
    Image albedo(17, 9), normal(17, 9), material(17, 9);
    for (size_t i = 0; i < colour.pixels.size(); ++i) {
        material.pixels[i] = Color3f::Constant(float(int(i % 4) - 1)); // -1 (escaped), 0, 1, 2
        albedo.pixels[i] = Color3f(float(i) / 200.0f, 0.5f, 1.0f - float(i) / 300.0f);
        normal.pixels[i] = Color3f(-0.6f, 0.0f, 0.8f) * (float(i % 5) / 4.0f);
    }
    writeFrameExr(colour, albedo, normal, material, dir.file("f.exr"));
    // The material layer is one channel: the image's first.
    CHECK(exrChannelNames(dir.file("f.exr")) ==
          std::vector<std::string>{"B", "G", "R", "albedo.B", "albedo.G", "albedo.R", "material.id", "normal.X", "normal.Y", "normal.Z"});
    const Image m = readExr(dir.file("f.exr"), kMaterialChannels);
    const Image c = readExr(dir.file("f.exr")), a = readExr(dir.file("f.exr"), kAlbedoChannels), n = readExr(dir.file("f.exr"), kNormalChannels);
    // The colour of a layered file is the colour of a colour-only one, bit for bit.
    writeExr(colour, dir.file("c.exr"));
    const Image plain = readExr(dir.file("c.exr"));
    for (size_t i = 0; i < colour.pixels.size(); ++i) {
        CHECK((c.pixels[i] == colour.pixels[i]).all());
        CHECK((plain.pixels[i] == colour.pixels[i]).all());
        CHECK((a.pixels[i] == albedo.pixels[i]).all());
        CHECK((n.pixels[i] == normal.pixels[i]).all());
        CHECK((m.pixels[i] == Color3f(material.pixels[i].x(), 0.0f, 0.0f)).all()); // the unnamed channels read as 0
    }
    // A colour-only file has no layers: reading one gives 0 (the default of missing channels).
    CHECK(exrChannelNames(dir.file("c.exr")) == std::vector<std::string>{"B", "G", "R"});
    for (const Color3f &p : readExr(dir.file("c.exr"), kAlbedoChannels).pixels) CHECK((p == 0.0f).all());
    // Layers of different sizes are refused.
    CHECK_THROWS(writeFrameExr(colour, Image(3, 3), normal, material, dir.file("bad.exr")));
}

TEST_CASE("atomic writes leave no temporary files", "[image]") {
    test::TempDir dir;
    writePng(pattern(4, 4), dir.file("a.png"));
    writeTextAtomically(dir.file("s.json"), "{}\n");
    size_t files = 0;
    for (const auto &e : std::filesystem::directory_iterator(dir.path)) files += e.is_regular_file();
    CHECK(files == 2);
    // A failing writer leaves nothing behind.
    CHECK_THROWS(writeAtomically(dir.file("x.bin"), [](const std::string &tmp) {
        test::writeFile(tmp, "partial");
        throw std::runtime_error("interrupted");
    }));
    CHECK_FALSE(std::filesystem::exists(dir.file("x.bin")));
    files = 0;
    for (const auto &e : std::filesystem::directory_iterator(dir.path)) files += e.is_regular_file();
    CHECK(files == 2);
}

TEST_CASE("sRGB transfer function", "[image]") {
    CHECK(linearToSrgb(0.0f) == 0.0f);
    CHECK(linearToSrgb(1.0f) == Approx(1.0f));
    CHECK(linearToSrgb(0.001f) == Approx(0.01292f));
    CHECK(linearToSrgb(0.5f) == Approx(0.735357f).epsilon(1e-5));
    CHECK(linearToSrgb(std::nanf("")) == 0.0f);
    CHECK(linearToSrgb(-1.0f) == 0.0f);
}

TEST_CASE("reading a missing EXR is an input error naming the file", "[image]") {
    try {
        readExr("/nonexistent/x.exr");
        FAIL("no error");
    } catch (const InputError &e) {
        CHECK(std::string(e.what()).find("/nonexistent/x.exr") != std::string::npos);
    }
}

TEST_CASE("image metrics on known differences", "[image]") {
    Image a(2, 1), b(2, 1);
    a.at(0, 0) = Color3f(1, 1, 1);
    b.at(0, 0) = Color3f(0, 0, 0);
    a.at(1, 0) = b.at(1, 0) = Color3f(0.5f, 0.5f, 0.5f);
    const ImageDiff d = compareImages(a, b);
    CHECK(d.rmse == Approx(std::sqrt(0.5)));
    CHECK(d.mae == Approx(0.5));
    // Pixel 0: (1 - 0)^2 / (0 + 0.01) = 100 (luminance of white is 1); pixel 1: 0.
    CHECK(d.relmse == Approx(50.0).epsilon(1e-4));
    // With the roles swapped the denominator is the other image's luminance: pixel 0 gives (0 - 1)^2 / (1 + 0.01).
    const ImageDiff swapped = compareImages(b, a);
    CHECK(swapped.relmse == Approx(0.5 / 1.01).epsilon(1e-6));
    CHECK(swapped.rmse == Approx(std::sqrt(0.5)));
    CHECK(swapped.mae == Approx(0.5));
}

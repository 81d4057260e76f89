#include "core/image/image.h"
#include "core/image/texture.h"
#include "core/util/error.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>
#include <stb_image_write.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace trc;
using Catch::Matchers::Contains;

namespace {

using Bytes = std::vector<unsigned char>;

/// Appends stb_image_write's output to a Bytes.
void appendTo(void *context, void *data, int size) {
    const unsigned char *p = static_cast<const unsigned char *>(data);
    static_cast<Bytes *>(context)->insert(static_cast<Bytes *>(context)->end(), p, p + size);
}

/// An 8-bit PNG of `comp` channels (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA), rows top first, written to memory.
Bytes png8(int w, int h, int comp, const std::vector<uint8_t> &samples) {
    Bytes out;
    REQUIRE(stbi_write_png_to_func(appendTo, &out, w, h, comp, samples.data(), w * comp));
    return out;
}

/// A JPEG of `comp` channels written to memory at quality 100.
Bytes jpeg(int w, int h, int comp, const std::vector<uint8_t> &samples) {
    Bytes out;
    REQUIRE(stbi_write_jpg_to_func(appendTo, &out, w, h, comp, samples.data(), 100));
    return out;
}

void putBe32(Bytes &b, uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) b.push_back(uint8_t(v >> s));
}

/// CRC-32 of a PNG chunk (ISO 3309, bit by bit).
uint32_t crc32(const unsigned char *p, size_t n) {
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

void putChunk(Bytes &png, const char *type, const Bytes &data) {
    putBe32(png, uint32_t(data.size()));
    Bytes body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    png.insert(png.end(), body.begin(), body.end());
    putBe32(png, crc32(body.data(), body.size()));
}

/// A PNG built by hand (stb_image_write writes only 8 bits): bit depth `depth`, colour type `type`
/// (0 grey, 2 RGB, 4 grey+alpha, 6 RGBA), `raw` the filtered rows (a 0 filter byte, then big-endian samples),
/// deflated as stored blocks. Without `raw` it has no IDAT: a header that stb's info reads but cannot decode.
Bytes handmadePng(uint32_t w, uint32_t h, int depth, int type, const Bytes *raw) {
    Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}, ihdr;
    putBe32(ihdr, w);
    putBe32(ihdr, h);
    ihdr.insert(ihdr.end(), {uint8_t(depth), uint8_t(type), 0, 0, 0});
    putChunk(png, "IHDR", ihdr);
    if (raw) {
        Bytes z = {0x78, 0x01};
        for (size_t at = 0; at < raw->size() || at == 0; at += 65535) {
            const size_t n = std::min<size_t>(65535, raw->size() - at);
            z.push_back(at + n == raw->size() ? 1 : 0); // BFINAL, BTYPE 00 (stored)
            z.insert(z.end(), {uint8_t(n), uint8_t(n >> 8), uint8_t(~n), uint8_t(~n >> 8)});
            z.insert(z.end(), raw->begin() + long(at), raw->begin() + long(at + n));
            if (n == 0) break;
        }
        uint32_t a = 1, b = 0; // Adler-32 (RFC 1950)
        for (unsigned char c : *raw) a = (a + c) % 65521, b = (b + a) % 65521;
        putBe32(z, (b << 16) | a);
        putChunk(png, "IDAT", z);
    }
    putChunk(png, "IEND", {});
    return png;
}

/// A 16-bit PNG of `comp` channels (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA) from samples 0 .. 65535, rows top first.
Bytes png16(int w, int h, int comp, const std::vector<uint16_t> &samples) {
    static const int kType[5] = {0, 0, 4, 2, 6};
    Bytes raw;
    for (int y = 0; y < h; ++y) {
        raw.push_back(0);
        for (int i = 0; i < w * comp; ++i) {
            const uint16_t s = samples[size_t(y * w * comp + i)];
            raw.push_back(uint8_t(s >> 8));
            raw.push_back(uint8_t(s));
        }
    }
    return handmadePng(uint32_t(w), uint32_t(h), 16, kType[comp], &raw);
}

Texture decode(const Bytes &b, TextureEncoding e, const std::string &name = "test image") { return decodeTexture(b.data(), b.size(), e, name); }

/// The message of the InputError that f throws; checks it is one line starting with `name: `.
template <class F> std::string inputErrorOf(F f, const std::string &name) {
    try {
        f();
    } catch (const InputError &e) {
        const std::string msg = e.what();
        CHECK(msg.find('\n') == std::string::npos);
        CHECK(msg.rfind(name + ": ", 0) == 0);
        return msg;
    }
    FAIL("no InputError for " << name);
    return "";
}

/// A w x h texture whose texels all differ: channel c of texel (x, y) is c + x/8 + y/64 (dyadic, so sums are exact).
Texture distinct(int w, int h) {
    std::vector<Texel> t;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) t.push_back(Texel(0, 1, 2, 3) + float(x) / 8.0f + float(y) / 64.0f);
    return Texture(w, h, t);
}

const TextureSampler kBilinear{}, kNearest{TextureWrap::Repeat, TextureWrap::Repeat, TextureFilter::Nearest, std::nullopt};

TextureSampler with(TextureWrap w, TextureFilter f = TextureFilter::Bilinear) { return {w, w, f, std::nullopt}; }

bool same(const Texel &a, const Texel &b) { return (a == b).all(); }

bool near(const Texel &a, const Texel &b, float tol) { return ((a - b).abs() <= tol).all(); }

constexpr TextureWrap kWraps[] = {TextureWrap::Repeat, TextureWrap::ClampToEdge, TextureWrap::MirroredRepeat};
constexpr TextureFilter kFilters[] = {TextureFilter::Bilinear, TextureFilter::Nearest};

} // namespace

// ---- sRGB decoding (docs/algorithms.md §7.7) ----

TEST_CASE("srgbToLinear is 0 at 0 and 1 at 1, continuous at the 0.04045 knee, monotone and clamped", "[texture]") {
    CHECK(srgbToLinear(0.0f) == 0.0f);
    CHECK(srgbToLinear(1.0f) == Approx(1.0f).epsilon(1e-6));
    // Both pieces of IEC 61966-2-1 meet at the knee: 0.04045 / 12.92 = 0.0031308 on both sides.
    const float below = srgbToLinear(std::nextafter(0.04045f, 0.0f)), above = srgbToLinear(std::nextafter(0.04045f, 1.0f));
    CHECK(below == Approx(0.0031308).epsilon(1e-5));
    CHECK(above == Approx(0.0031308).epsilon(1e-5));
    CHECK(std::abs(above - below) < 1e-6f);
    // Monotone, and convex (each step at least the one before, up to float rounding): a knee in the wrong place
    // would show as a jump of about 2e-4 between the pieces.
    float last = srgbToLinear(0.0f), lastStep = 0.0f;
    for (int i = 1; i <= 4096; ++i) {
        const float v = srgbToLinear(float(i) / 4096.0f);
        INFO("at " << i << "/4096");
        CHECK(v > last);
        if (i > 1) CHECK(v - last >= lastStep - 3e-7f);
        lastStep = v - last;
        last = v;
    }
    CHECK(srgbToLinear(-0.5f) == 0.0f);
    CHECK(srgbToLinear(std::nanf("")) == 0.0f);
    CHECK(srgbToLinear(2.0f) == srgbToLinear(1.0f));
}

TEST_CASE("srgbToLinear matches the standard's values computed in double and inverts linearToSrgb on every byte", "[texture]") {
    // Python, double precision: v / 12.92 below the knee, ((v + 0.055) / 1.055) ** 2.4 above.
    const std::pair<float, double> known[] = {
        {10.0f / 255.0f, 0.003035269835488375}, {0.2f, 0.033104766570885055}, {0.5f, 0.21404114048223255},
        {128.0f / 255.0f, 0.21586050011389926}, {0.8f, 0.6038273388553378}};
    for (const auto &[v, linear] : known) CHECK(srgbToLinear(v) == Approx(linear).epsilon(2e-6));
    // linearToSrgb (core/image/image.h) is written independently as the encoding direction.
    for (int b = 0; b < 256; ++b) CHECK(std::lround(255.0f * linearToSrgb(srgbToLinear(float(b) / 255.0f))) == b);
}

// ---- sampling ----

TEST_CASE("bilinear on a 2x2 texture returns each texel at its centre and their mean at the middle", "[texture]") {
    const Texel a(0.25f, 0.0f, 1.0f, 1.0f), b(0.5f, 1.0f, 0.0f, 0.5f), c(0.75f, 0.5f, 0.5f, 0.0f), d(1.0f, 0.25f, 0.75f, 1.0f);
    const Texture t(2, 2, {a, b, c, d}); // top row a b, bottom row c d
    for (TextureWrap w : kWraps) {
        INFO("wrap " << int(w));
        CHECK(same(t.sample({0.25f, 0.25f}, with(w)), a));
        CHECK(same(t.sample({0.75f, 0.25f}, with(w)), b));
        CHECK(same(t.sample({0.25f, 0.75f}, with(w)), c));
        CHECK(same(t.sample({0.75f, 0.75f}, with(w)), d));
        CHECK(same(t.sample({0.5f, 0.5f}, with(w)), (a + b + c + d) / 4.0f));
        // Halfway between two centres of a row: their mean.
        CHECK(same(t.sample({0.5f, 0.25f}, with(w)), (a + b) / 2.0f));
        CHECK(same(t.sample({0.25f, 0.5f}, with(w)), (a + c) / 2.0f));
    }
}

TEST_CASE("bilinear reproduces an affine function of uv at interior coordinates", "[texture]") {
    const int w = 5, h = 3;
    const Texel k0(0.1f, -2.0f, 3.0f, 0.5f), ku(1.5f, 0.25f, -4.0f, 2.0f), kv(-0.75f, 3.0f, 0.5f, 1.0f);
    auto f = [&](float u, float v) -> Texel { return k0 + ku * u + kv * v; };
    std::vector<Texel> texels;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) texels.push_back(f((float(x) + 0.5f) / w, (float(y) + 0.5f) / h));
    const Texture t(w, h, texels);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> us(0.5f / w, 1.0f - 0.5f / w), vs(0.5f / h, 1.0f - 0.5f / h);
    for (int i = 0; i < 200; ++i) {
        const float u = us(rng), v = vs(rng);
        INFO("uv " << u << " " << v);
        CHECK(near(t.sample({u, v}), f(u, v), 2e-5f));
    }
}

TEST_CASE("Repeat wrapping has period 1 in u and v and blends the opposite edges", "[texture]") {
    const Texture t = distinct(4, 3);
    for (TextureFilter filter : kFilters) {
        const TextureSampler s = with(TextureWrap::Repeat, filter);
        for (float u : {0.0f, 0.0625f, 0.3125f, 0.5f, 0.9375f})
            for (float v : {0.125f, 0.5f, 0.875f})
                for (float k : {-3.0f, -1.0f, 1.0f, 2.0f}) {
                    INFO("filter " << int(filter) << " uv " << u << " " << v << " shift " << k);
                    CHECK(same(t.sample({u + k, v}, s), t.sample({u, v}, s)));
                    CHECK(same(t.sample({u, v + k}, s), t.sample({u, v}, s)));
                }
    }
    // At u = 0 bilinear is halfway between the last texel of the row and the first.
    CHECK(same(t.sample({0.0f, 0.5f}), (t.texel(0, 1) + t.texel(3, 1)) / 2.0f));
}

TEST_CASE("MirroredRepeat is symmetric about 0 and 1 with period 2 and differs from Repeat", "[texture]") {
    const Texture t = distinct(4, 3);
    for (TextureFilter filter : kFilters) {
        const TextureSampler s = with(TextureWrap::MirroredRepeat, filter);
        // Off the texel boundaries, where Nearest takes the texel to the right of the boundary on either side.
        for (float d : {0.0625f, 0.1875f, 0.3125f, 0.6875f})
            for (float v : {0.125f, 0.5f}) {
                INFO("filter " << int(filter) << " d " << d << " v " << v);
                CHECK(same(t.sample({1.0f + d, v}, s), t.sample({1.0f - d, v}, s)));
                CHECK(same(t.sample({-d, v}, s), t.sample({d, v}, s)));
                CHECK(same(t.sample({d + 2.0f, v}, s), t.sample({d, v}, s)));
                CHECK(same(t.sample({d - 4.0f, v}, s), t.sample({d, v}, s)));
                CHECK(same(t.sample({v, 1.0f + d}, s), t.sample({v, 1.0f - d}, s)));
            }
    }
    // Just past u = 1 it reads the last texel again (Repeat would read the first).
    CHECK(same(t.sample({1.125f, 0.5f}, with(TextureWrap::MirroredRepeat, TextureFilter::Nearest)), t.texel(3, 1)));
    CHECK(same(t.sample({1.125f, 0.5f}, with(TextureWrap::MirroredRepeat)), t.texel(3, 1)));
    CHECK(same(t.sample({1.125f, 0.5f}, with(TextureWrap::Repeat)), t.texel(0, 1)));
}

TEST_CASE("ClampToEdge holds the edge texels outside 0 to 1, each axis by its own mode", "[texture]") {
    const Texture t = distinct(4, 3);
    for (TextureFilter filter : kFilters) {
        const TextureSampler s = with(TextureWrap::ClampToEdge, filter);
        INFO("filter " << int(filter));
        for (float u : {-7.5f, -1.0f, -0.01f, 0.0f}) CHECK(same(t.sample({u, 0.5f}, s), t.texel(0, 1)));
        for (float u : {1.0f, 1.01f, 3.0f, 1e6f}) CHECK(same(t.sample({u, 0.5f}, s), t.texel(3, 1)));
        CHECK(same(t.sample({-2.0f, 9.0f}, s), t.texel(0, 2)));
        CHECK(same(t.sample({2.0f, -9.0f}, s), t.texel(3, 0)));
    }
    // wrapS clamps while wrapT repeats: v = 1 + 1/6 reads row 0 again.
    const TextureSampler mixed{TextureWrap::ClampToEdge, TextureWrap::Repeat, TextureFilter::Nearest, std::nullopt};
    CHECK(same(t.sample({5.0f, 1.0f + 1.0f / 6.0f}, mixed), t.texel(3, 0)));
}

TEST_CASE("Nearest picks the texel containing uv", "[texture]") {
    const Texture t = distinct(4, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x)
            for (float fx : {0.01f, 0.5f, 0.99f})
                for (float fy : {0.01f, 0.5f, 0.99f}) {
                    INFO("texel " << x << " " << y << " at " << fx << " " << fy);
                    CHECK(same(t.sample({(float(x) + fx) / 4.0f, (float(y) + fy) / 3.0f}, kNearest), t.texel(x, y)));
                }
    // u = 1 is the right edge: the first column again under Repeat, the last under ClampToEdge.
    CHECK(same(t.sample({1.0f, 0.1f}, kNearest), t.texel(0, 0)));
    CHECK(same(t.sample({1.0f, 0.1f}, with(TextureWrap::ClampToEdge, TextureFilter::Nearest)), t.texel(3, 0)));
}

TEST_CASE("non-finite coordinates read as 0 and huge ones stay inside the image", "[texture]") {
    const Texture t = distinct(5, 3);
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    for (TextureWrap w : kWraps)
        for (TextureFilter filter : kFilters) {
            const TextureSampler s = with(w, filter);
            INFO("wrap " << int(w) << " filter " << int(filter));
            for (float bad : {nan, inf, -inf}) {
                CHECK(same(t.sample({bad, 0.5f}, s), t.sample({0.0f, 0.5f}, s)));
                CHECK(same(t.sample({0.3f, bad}, s), t.sample({0.3f, 0.0f}, s)));
                CHECK(same(t.sample({bad, bad}, s), t.sample({0.0f, 0.0f}, s)));
            }
            for (float huge : {1e30f, -1e30f, 3e9f, -3e9f, std::numeric_limits<float>::max()}) {
                const Texel v = t.sample({huge, -huge}, s);
                CHECK((v >= t.minimum()).all());
                CHECK((v <= t.maximum()).all());
            }
        }
}

TEST_CASE("minimum, maximum and average run per channel over all texels", "[texture]") {
    const Texture t(3, 1, {Texel(0.0f, 5.0f, 1.0f, 0.5f), Texel(3.0f, -1.0f, 1.0f, 0.25f), Texel(6.0f, 2.0f, 1.0f, 1.0f)});
    CHECK(same(t.minimum(), Texel(0.0f, -1.0f, 1.0f, 0.25f)));
    CHECK(same(t.maximum(), Texel(6.0f, 5.0f, 1.0f, 1.0f)));
    CHECK(near(t.average(), Texel(3.0f, 2.0f, 1.0f, 0.5833333f), 1e-6f));
}

TEST_CASE("the default texture is one opaque white texel and a texel count that does not fit is refused", "[texture]") {
    const Texture t;
    CHECK(t.width() == 1);
    CHECK(t.height() == 1);
    CHECK(same(t.texel(0, 0), Texel::Ones()));
    CHECK(same(t.sample({0.3f, 0.7f}), Texel::Ones()));
    CHECK_THROWS_AS(Texture(2, 2, std::vector<Texel>(3)), std::invalid_argument);
    CHECK_THROWS_AS(Texture(0, 0, {}), std::invalid_argument);
    CHECK_THROWS_AS(Texture(-1, -4, std::vector<Texel>(4)), std::invalid_argument);
}

// ---- decoding ----

TEST_CASE("an 8-bit RGBA PNG decodes to bytes over 255 (Linear) or their sRGB decoding (Srgb), alpha linear, top row first", "[texture]") {
    const std::vector<uint8_t> bytes = {0, 10, 128, 255, 255, 200, 1, 0, //
                                        37, 64, 190, 77, 250, 3, 99, 128};
    const Bytes file = png8(2, 2, 4, bytes);
    const Texture lin = decode(file, TextureEncoding::Linear), srgb = decode(file, TextureEncoding::Srgb);
    REQUIRE(lin.width() == 2);
    REQUIRE(lin.height() == 2);
    REQUIRE(srgb.width() == 2);
    for (int i = 0; i < 4; ++i) {
        const uint8_t *p = &bytes[size_t(4 * i)];
        const int x = i % 2, y = i / 2;
        INFO("texel " << x << " " << y);
        CHECK(same(lin.texel(x, y), Texel(p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f, p[3] / 255.0f)));
        CHECK(same(srgb.texel(x, y), Texel(srgbToLinear(p[0] / 255.0f), srgbToLinear(p[1] / 255.0f), srgbToLinear(p[2] / 255.0f),
                                           p[3] / 255.0f)));
    }
}

TEST_CASE("grey, grey+alpha and RGB PNGs expand to r=g=b and alpha 1 where they have none", "[texture]") {
    const Texture grey = decode(png8(3, 1, 1, {0, 51, 255}), TextureEncoding::Linear);
    REQUIRE(grey.width() == 3);
    CHECK(same(grey.texel(0, 0), Texel(0, 0, 0, 1)));
    CHECK(same(grey.texel(1, 0), Texel(0.2f, 0.2f, 0.2f, 1)));
    CHECK(same(grey.texel(2, 0), Texel(1, 1, 1, 1)));
    const Texture greySrgb = decode(png8(3, 1, 1, {0, 51, 255}), TextureEncoding::Srgb);
    CHECK(same(greySrgb.texel(1, 0), Texel(srgbToLinear(0.2f), srgbToLinear(0.2f), srgbToLinear(0.2f), 1)));
    // Grey + alpha: the alpha stays linear in an sRGB texture.
    const Texture ga = decode(png8(2, 1, 2, {51, 102, 204, 0}), TextureEncoding::Srgb);
    REQUIRE(ga.width() == 2);
    CHECK(same(ga.texel(0, 0), Texel(srgbToLinear(0.2f), srgbToLinear(0.2f), srgbToLinear(0.2f), 0.4f)));
    CHECK(same(ga.texel(1, 0), Texel(srgbToLinear(0.8f), srgbToLinear(0.8f), srgbToLinear(0.8f), 0.0f)));
    const Texture rgb = decode(png8(1, 2, 3, {255, 0, 51, 0, 102, 255}), TextureEncoding::Linear);
    REQUIRE(rgb.height() == 2);
    CHECK(same(rgb.texel(0, 0), Texel(1.0f, 0.0f, 0.2f, 1.0f)));
    CHECK(same(rgb.texel(0, 1), Texel(0.0f, 0.4f, 1.0f, 1.0f)));
}

TEST_CASE("16-bit PNGs decode to values over 65535 at full precision", "[texture]") {
    // 1000 and 65000 have no exact 8-bit value: an 8-bit decode would give multiples of 257.
    const std::vector<uint16_t> rgba = {0, 1000, 32768, 65535, 65535, 65000, 1, 12345};
    const Texture t = decode(png16(2, 1, 4, rgba), TextureEncoding::Linear);
    REQUIRE(t.width() == 2);
    REQUIRE(t.height() == 1);
    CHECK(same(t.texel(0, 0), Texel(0.0f, 1000 / 65535.0f, 32768 / 65535.0f, 1.0f)));
    CHECK(same(t.texel(1, 0), Texel(1.0f, 65000 / 65535.0f, 1 / 65535.0f, 12345 / 65535.0f)));
    const Texture s = decode(png16(2, 1, 4, rgba), TextureEncoding::Srgb);
    CHECK(same(s.texel(0, 0), Texel(0.0f, srgbToLinear(1000 / 65535.0f), srgbToLinear(32768 / 65535.0f), 1.0f)));
    CHECK(s.texel(1, 0)[3] == 12345 / 65535.0f);
    const Texture g = decode(png16(1, 2, 1, {1000, 40000}), TextureEncoding::Linear);
    REQUIRE(g.height() == 2);
    CHECK(same(g.texel(0, 0), Texel(1000 / 65535.0f, 1000 / 65535.0f, 1000 / 65535.0f, 1.0f)));
    CHECK(same(g.texel(0, 1), Texel(40000 / 65535.0f, 40000 / 65535.0f, 40000 / 65535.0f, 1.0f)));
    const Texture ga = decode(png16(1, 1, 2, {20000, 30000}), TextureEncoding::Linear);
    CHECK(same(ga.texel(0, 0), Texel(20000 / 65535.0f, 20000 / 65535.0f, 20000 / 65535.0f, 30000 / 65535.0f)));
    const Texture rgb = decode(png16(1, 1, 3, {100, 200, 300}), TextureEncoding::Linear);
    CHECK(same(rgb.texel(0, 0), Texel(100 / 65535.0f, 200 / 65535.0f, 300 / 65535.0f, 1.0f)));
}

TEST_CASE("a JPEG of a constant colour decodes to that colour within JPEG tolerance", "[texture]") {
    const int w = 16, h = 8;
    std::vector<uint8_t> rgb;
    for (int i = 0; i < w * h; ++i) rgb.insert(rgb.end(), {200, 100, 50});
    const Bytes file = jpeg(w, h, 3, rgb);
    const Texture lin = decode(file, TextureEncoding::Linear), srgb = decode(file, TextureEncoding::Srgb);
    REQUIRE(lin.width() == w);
    REQUIRE(lin.height() == h);
    const float tol = 3.0f / 255.0f; // colour conversion and quantisation at quality 100
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            CHECK(near(lin.texel(x, y), Texel(200 / 255.0f, 100 / 255.0f, 50 / 255.0f, 1.0f), tol));
            CHECK(near(srgb.texel(x, y),
                       Texel(srgbToLinear(200 / 255.0f), srgbToLinear(100 / 255.0f), srgbToLinear(50 / 255.0f), 1.0f), tol));
        }
    const Texture grey = decode(jpeg(8, 8, 1, std::vector<uint8_t>(64, 77)), TextureEncoding::Linear);
    CHECK(near(grey.average(), Texel(77 / 255.0f, 77 / 255.0f, 77 / 255.0f, 1.0f), tol));
    CHECK(grey.maximum()[0] == grey.maximum()[2]); // grey: r = g = b
}

TEST_CASE("empty, corrupt, truncated and non-image bytes are one InputError line starting with the name", "[texture]") {
    const Bytes good = png8(4, 4, 3, std::vector<uint8_t>(48, 90));
    REQUIRE_NOTHROW(decode(good, TextureEncoding::Linear));
    CHECK_THAT(inputErrorOf([] { decodeTexture(nullptr, 0, TextureEncoding::Linear, "data URI"); }, "data URI"), Contains("empty"));
    CHECK_THAT(inputErrorOf([&] { decodeTexture(good.data(), 0, TextureEncoding::Linear, "buffer view 3"); }, "buffer view 3"),
                   Contains("empty"));
    const Bytes text = {'h', 'e', 'l', 'l', 'o'};
    CHECK_THAT(inputErrorOf([&] { decode(text, TextureEncoding::Srgb, "a.png"); }, "a.png"), Contains("not a PNG or JPEG"));
    // A PNG signature then garbage, a PNG cut in half, a JPEG marker then garbage: stb's reason in brackets.
    Bytes garbage(good.begin(), good.begin() + 8);
    garbage.insert(garbage.end(), 40, 0x5a);
    CHECK_THAT(inputErrorOf([&] { decode(garbage, TextureEncoding::Srgb, "g.png"); }, "g.png"), Contains("cannot decode PNG image ("));
    const Bytes half(good.begin(), good.begin() + long(good.size() / 2));
    CHECK_THAT(inputErrorOf([&] { decode(half, TextureEncoding::Srgb, "half.png"); }, "half.png"), Contains("cannot decode PNG image ("));
    const Bytes badJpeg = {0xff, 0xd8, 0xff, 0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06};
    CHECK_THAT(inputErrorOf([&] { decode(badJpeg, TextureEncoding::Srgb, "j.jpg"); }, "j.jpg"), Contains("cannot decode JPEG image ("));
    // Every single-byte corruption of a small PNG either decodes to a 4x4 texture or is an InputError naming it.
    for (size_t i = 0; i < good.size(); ++i) {
        Bytes b = good;
        b[i] ^= 0xa5;
        try {
            const Texture t = decode(b, TextureEncoding::Linear, "flip");
            CHECK(size_t(t.width()) * size_t(t.height()) > 0);
        } catch (const InputError &e) {
            CHECK(std::string(e.what()).rfind("flip: ", 0) == 0);
        }
    }
}

TEST_CASE("an image of more than 16384x16384 texels is refused before it is decoded", "[texture]") {
    // Grey headers without pixels: stb's own limit (2^30 bytes of output) lets them through to trc's.
    const std::string big = inputErrorOf([] { decode(handmadePng(20000, 20000, 8, 0, nullptr), TextureEncoding::Srgb, "big"); }, "big");
    CHECK_THAT(big, Contains("20000x20000"));
    CHECK_THAT(big, Contains("larger than"));
    CHECK_THAT(inputErrorOf([] { decode(handmadePng(16384, 16385, 8, 0, nullptr), TextureEncoding::Srgb, "b"); }, "b"),
                   Contains("larger than"));
    CHECK_THAT(inputErrorOf([] { decode(handmadePng(300000, 1000, 8, 0, nullptr), TextureEncoding::Srgb, "wide"); }, "wide"),
                   Contains("larger than"));
    // 16384x16384 itself is within the bound: it gets past the size check and fails only for its missing pixels.
    const std::string edge = inputErrorOf([] { decode(handmadePng(16384, 16384, 8, 0, nullptr), TextureEncoding::Srgb, "e"); }, "e");
    CHECK_THAT(edge, !Contains("larger than"));
    CHECK_THAT(edge, Contains("cannot decode PNG image ("));
    // A width*height past 32 bits (65536x65536) never reaches trc's check: stb refuses it first, still one line naming it.
    CHECK_THAT(inputErrorOf([] { decode(handmadePng(65536, 65536, 8, 0, nullptr), TextureEncoding::Srgb, "o"); }, "o"),
                   Contains("cannot decode PNG image (too large)"));
}

TEST_CASE("loadTexture reads a PNG file as decodeTexture does and names a missing or non-image file", "[texture]") {
    test::TempDir dir;
    const Bytes file = png8(2, 1, 4, {10, 20, 30, 40, 50, 60, 70, 80});
    const std::string path = test::writeFile(dir.file("t.png"), std::string(file.begin(), file.end()));
    const Texture t = loadTexture(path, TextureEncoding::Srgb), d = decode(file, TextureEncoding::Srgb);
    REQUIRE(t.width() == 2);
    CHECK(same(t.texel(0, 0), d.texel(0, 0)));
    CHECK(same(t.texel(1, 0), d.texel(1, 0)));
    const std::string missing = dir.file("missing.png");
    CHECK_THAT(inputErrorOf([&] { loadTexture(missing, TextureEncoding::Srgb); }, missing), Contains("cannot open"));
    const std::string notImage = test::writeFile(dir.file("notes.png"), "not an image\n");
    CHECK_THAT(inputErrorOf([&] { loadTexture(notImage, TextureEncoding::Srgb); }, notImage), Contains("not a PNG, JPEG or OpenEXR image"));
    const std::string empty = test::writeFile(dir.file("empty.png"), "");
    CHECK_THAT(inputErrorOf([&] { loadTexture(empty, TextureEncoding::Srgb); }, empty), Contains("empty"));
    inputErrorOf([&] { loadTexture(dir.path.string(), TextureEncoding::Srgb); }, dir.path.string()); // a folder
}

TEST_CASE("loadTexture reads an OpenEXR file's float texels as they are, in either encoding, and refuses bad ones in one line", "[texture][exr]") {
    test::TempDir dir;
    // Values an 8-bit image cannot hold (above 1, between byte steps), rows top first.
    Image rgb(3, 2);
    const float values[6][3] = {{0.1f, 2.5f, 0.0f}, {1e-6f, 0.3333333f, 7.0f}, {0.5f, 0.25f, 0.125f},
                                {3.0f, 0.0f, 1.0f}, {0.7f, 0.8f, 0.9f}, {0.01f, 0.02f, 0.03f}};
    for (int i = 0; i < 6; ++i) rgb.at(i % 3, i / 3) = Color3f(values[i][0], values[i][1], values[i][2]);
    const std::string path = dir.file("t.exr");
    writeExr(rgb, path);
    for (TextureEncoding e : {TextureEncoding::Srgb, TextureEncoding::Linear}) {
        const Texture t = loadTexture(path, e);
        REQUIRE(t.width() == 3);
        REQUIRE(t.height() == 2);
        for (int i = 0; i < 6; ++i) CHECK(same(t.texel(i % 3, i / 3), Texel(values[i][0], values[i][1], values[i][2], 1.0f)));
    }
    // A grey (Y) file reads as r = g = b.
    const std::string grey = dir.file("y.exr");
    writeExr({{{"Y", "", ""}, &rgb}}, grey);
    const Texture y = loadTexture(grey, TextureEncoding::Linear);
    INFO(y.texel(1, 1).transpose());
    CHECK(same(y.texel(1, 1), Texel(0.7f, 0.7f, 0.7f, 1.0f)));
    // Negative and non-finite texels are refused, naming the file and the texel; so is a file that is only EXR's signature.
    rgb.at(2, 1) = Color3f(0.1f, -0.5f, 0.0f);
    const std::string negative = dir.file("negative.exr");
    writeExr(rgb, negative);
    CHECK_THAT(inputErrorOf([&] { loadTexture(negative, TextureEncoding::Linear); }, negative), Contains("texel (2, 1) is negative or not finite"));
    rgb.at(2, 1) = Color3f(0.1f, std::numeric_limits<float>::quiet_NaN(), 0.0f);
    writeExr(rgb, negative);
    CHECK_THAT(inputErrorOf([&] { loadTexture(negative, TextureEncoding::Linear); }, negative), Contains("texel (2, 1)"));
    const std::string corrupt = test::writeFile(dir.file("corrupt.exr"), std::string("\x76\x2f\x31\x01", 4) + "garbage");
    CHECK_THAT(inputErrorOf([&] { loadTexture(corrupt, TextureEncoding::Linear); }, corrupt), Contains("cannot read OpenEXR image"));
}

TEST_CASE("KHR_texture_transform: a quarter turn sends u to -v, and the spec's example reads the image's lower left quadrant", "[texture][transform]") {
    // The extension rotates the coordinates counter-clockwise in glTF's v-down uv: (1, 0) goes to (0, -1), (0, 1) to (1, 0).
    const UvTransform quarter = UvTransform::fromOffsetRotationScale(Vector2f::Zero(), 0.5f * kPi, Vector2f::Ones());
    CHECK(quarter.apply({1, 0}).isApprox(Point2f(0, -1), 1e-6f));
    CHECK((quarter.apply({0, 1}) - Point2f(1, 0)).norm() < 1e-6f);
    // Its README's example, offset (0, 1), rotation pi/2, scale 0.5: "only the lower left quadrant of the source image".
    const UvTransform example = UvTransform::fromOffsetRotationScale(Vector2f(0, 1), 0.5f * kPi, Vector2f::Constant(0.5f));
    const Point2f corners[] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (const Point2f &c : corners) {
        const Point2f t = example.apply(c);
        INFO("(" << c.x() << ", " << c.y() << ") -> (" << t.x() << ", " << t.y() << ")");
        CHECK(t.x() >= -1e-6f);
        CHECK(t.x() <= 0.5f + 1e-6f);
        CHECK(t.y() >= 0.5f - 1e-6f);
        CHECK(t.y() <= 1.0f + 1e-6f);
    }
    // Scale before rotation before offset: (1, 0) scaled to (2, 0), turned to (0, -2), moved to (0.25, -1.75).
    const UvTransform trs = UvTransform::fromOffsetRotationScale(Vector2f(0.25f, 0.25f), 0.5f * kPi, Vector2f(2, 3));
    CHECK(trs.apply({1, 0}).isApprox(Point2f(0.25f, -1.75f), 1e-6f));
    CHECK(trs.apply({0, 1}).isApprox(Point2f(3.25f, 0.25f), 1e-6f));
    // The inverse undoes it and `after` composes in order.
    const Point2f p(0.3f, 0.7f);
    CHECK(trs.inverse().apply(trs.apply(p)).isApprox(p, 1e-5f));
    CHECK(trs.after(quarter).apply(p).isApprox(trs.apply(quarter.apply(p)), 1e-5f));
}

TEST_CASE("a sampler's transform maps uv before the lookup: the texel its transformed coordinates fall in", "[texture][transform]") {
    const Texture t = distinct(2, 2);
    TextureSampler s = kNearest;
    // Offset (0.5, 0): (0.25, 0.25) reads at (0.75, 0.25), texel (1, 0).
    s.transform = UvTransform::fromOffsetRotationScale(Vector2f(0.5f, 0), 0.0f, Vector2f::Ones());
    CHECK(same(t.sample({0.25f, 0.25f}, s), t.texel(1, 0)));
    // Offset (0, 1) after a quarter turn: uv' = (v, 1 - u); (0.25, 0.25) reads at (0.25, 0.75), texel (0, 1).
    s.transform = UvTransform::fromOffsetRotationScale(Vector2f(0, 1), 0.5f * kPi, Vector2f::Ones());
    CHECK(same(t.sample({0.25f, 0.25f}, s), t.texel(0, 1)));
    CHECK(same(t.sample({0.75f, 0.25f}, s), t.texel(0, 0)));
    CHECK(same(t.sample({0.75f, 0.75f}, s), t.texel(1, 0)));
    // No transform: the texel under uv itself.
    CHECK(same(t.sample({0.75f, 0.25f}, kNearest), t.texel(1, 0)));
}

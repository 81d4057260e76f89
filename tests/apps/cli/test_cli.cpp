// End-to-end checks of the trc executable: exit statuses, one-line errors,
// no partial output, the output files and stats.json.
#include "core/image/image.h"
#include "tests/support/gltf_builder.h"
#include "tests/support/run_trc.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

using namespace trc;
using test::lines;
using test::Run;
using test::runTrc;
using test::slurp;

TEST_CASE("trc render writes EXR, PNG and stats.json", "[cli]") {
    test::TempDir dir;
    const std::string outDir = dir.file("render");
    const Run r = runTrc(dir, "render " + test::sourcePath("scenes/glossy-spheres.json") +
                               " --mode pt --frames 3:4 --spp 2 --resolution 24x16 --bounces 1 --quiet --out " + outDir);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.err.empty()); // --quiet
    for (const char *f : {"frame_0003.exr", "frame_0003.png", "frame_0004.exr", "frame_0004.png", "stats.json"})
        CHECK(std::filesystem::exists(outDir + "/" + f));
    CHECK_FALSE(std::filesystem::exists(outDir + "/frame_0002.exr"));
    const auto stats = nlohmann::json::parse(slurp(outDir + "/stats.json"));
    for (const char *k : {"trc_version", "scene", "settings", "effects", "frames", "total_seconds", "peak_rss_mb"}) CHECK(stats.contains(k));
    CHECK(stats["settings"]["spp"] == 2);
    // The Embree packet width, asked of the CPU at run time (docs/algorithms.md §8.6).
    REQUIRE(stats.contains("packet_width"));
    CHECK((stats["packet_width"] == 4 || stats["packet_width"] == 8 || stats["packet_width"] == 16));
    CHECK(stats["settings"]["resolution"] == nlohmann::json({24, 16}));
    CHECK(stats["settings"]["frames"] == nlohmann::json({3, 4}));
    REQUIRE(stats["frames"].size() == 2);
    CHECK(stats["frames"][0]["frame"] == 3);
    CHECK(stats["frames"][0]["rays"]["camera"] == 24 * 16 * 2);
    CHECK(stats["frames"][0]["rays"]["shadow"].get<uint64_t>() > 0);
    CHECK(stats["effects"]["glossy"] == true);
}

TEST_CASE("trc render as it comes simulates what the scene calls for: radiance caching for glossy materials, else diffuse", "[cli]") {
    test::TempDir dir;
    for (const auto &[scene, expect] : {std::pair<const char *, const char *>{"scenes/glossy-spheres.json", "radiance"}, {"scenes/diffuse-room.json", "diffuse"}}) {
        const std::string out = dir.file(expect);
        const Run r = runTrc(dir, "render " + test::sourcePath(scene) + " --frames 0:1 --spp 1 --resolution 16x16 --quiet --out " + out);
        INFO(scene << ": " << r.err);
        REQUIRE(r.status == 0);
        const auto stats = nlohmann::json::parse(slurp(out + "/stats.json"));
        CHECK(stats["settings"]["mode"] == "auto");
        CHECK(stats["mode"] == expect);
        CHECK(stats["temporal"]["mode"] == "interpolated"); // objects move in both
        CHECK(stats["frames"][0].contains("records_created"));
    }
}

TEST_CASE("peak memory: a single frame in the default mode stays within 1.25x of --temporal off's", "[cli][memory]") {
    // The default (--temporal auto) of one frame keeps nothing for later frames: no second copy of the records, no
    // gather traces (about 35 kB a record). At 256x256 the traces alone were 4x the whole of --temporal off's peak.
    test::TempDir dir;
    auto peak = [&](const std::string &temporal) {
        const std::string out = dir.file(temporal);
        const Run r = runTrc(dir, "render " + test::sourcePath("scenes/glossy-spheres.json") + " --mode radiance --frames 0:0 --spp 1 --bounces 1 "
                                  "--resolution 256x256 --quiet --temporal " + temporal + " --out " + out);
        INFO(r.err);
        REQUIRE(r.status == 0);
        return nlohmann::json::parse(slurp(out + "/stats.json"))["peak_rss_mb"].get<double>();
    };
    const double off = peak("off"), automatic = peak("auto");
    INFO("peak RSS: auto " << automatic << " MB, off " << off << " MB");
    CHECK(automatic <= 1.25 * off);
}

TEST_CASE("light samples: auto gives one in pt and round(4/a) within 1..16 in the cache modes, a number wins", "[cli]") {
    // docs/algorithms.md §6.5: 4 at a = 1, 8 at a = 0.5, 2 at a = 2, 16 at a = 0.1 (40 clamped), 1 at a = 8 (0.5 rounded up).
    test::TempDir dir;
    const std::string scene = test::sourcePath("scenes/cornell-box.json");
    auto settled = [&](const std::string &options) {
        const std::string out = dir.file("o");
        std::filesystem::remove_all(out);
        const Run r = runTrc(dir, "render " + scene + " --frames 0 --spp 1 --resolution 16x16 --quiet --out " + out + " " + options);
        INFO(options << ": " << r.err);
        REQUIRE(r.status == 0);
        return nlohmann::json::parse(slurp(out + "/stats.json"));
    };
    CHECK(settled("--mode pt")["settings"]["light_samples"] == 1);
    CHECK(settled("")["settings"]["light_samples"] == 4);
    CHECK(settled("--mode diffuse --accuracy 0.5")["settings"]["light_samples"] == 8);
    CHECK(settled("--mode radiance --accuracy 2")["settings"]["light_samples"] == 2);
    CHECK(settled("--accuracy 0.1")["settings"]["light_samples"] == 16);
    CHECK(settled("--accuracy 8")["settings"]["light_samples"] == 1);
    CHECK(settled("--light-samples 3 --accuracy 0.5")["settings"]["light_samples"] == 3);
    CHECK(settled("--mode pt --light-samples auto")["settings"]["light_samples"] == 1);
    // The samples are taken: 4x the shadow rays of one sample, within what MIS's BSDF rays and misses change.
    const double four = settled("--mode diffuse --temporal off")["frames"][0]["rays"]["shadow"].get<double>();
    const double one = settled("--mode diffuse --temporal off --light-samples 1")["frames"][0]["rays"]["shadow"].get<double>();
    CHECK(four / one == Approx(4.0).epsilon(0.05));
}

TEST_CASE("the scene's render block sets defaults and the command line wins", "[cli]") {
    test::TempDir dir;
    test::writeFile(dir.file("s.json"), R"({"camera": {"resolution": [8, 6], "keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
      "materials": {"d": {"type": "diffuse"}}, "objects": [{"name": "b", "sphere": {"radius": 1}, "material": "d"}],
      "lights": [{"type": "point", "position": [0, 0, 3], "intensity": [1, 1, 1]}],
      "render": {"spp": 3, "bounces": 0, "seed": 5}})");
    const Run r = runTrc(dir, "render " + dir.file("s.json") + " --spp 2 --quiet --out " + dir.file("o"));
    REQUIRE(r.status == 0);
    const auto stats = nlohmann::json::parse(slurp(dir.file("o/stats.json")));
    CHECK(stats["settings"]["spp"] == 2);
    CHECK(stats["settings"]["bounces"] == 0);
    CHECK(stats["settings"]["seed"] == 5);
    CHECK(stats["settings"]["resolution"] == nlohmann::json({8, 6}));
}

TEST_CASE("bad input: one error line, exit status 2, nothing written", "[cli]") {
    test::TempDir dir;
    test::writeFile(dir.file("bad.json"), R"({"camera": {"fov": 200, "keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]}, "objects": []})");
    test::writeFile(dir.file("ok.json"), R"({"frames": 2, "camera": {"keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]}, "objects": [],
      "render": {"spp": "many"}})");
    const std::string out = dir.file("never");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"render " + dir.file("bad.json") + " --out " + out, "camera.fov"},
        {"render " + dir.file("missing.json") + " --out " + out, "missing.json"},
        {"render " + dir.file("ok.json") + " --out " + out, "render.spp"},
        {"render " + dir.file("ok.json") + " --spp 0 --out " + out, "--spp"},
        {"render " + dir.file("ok.json") + " --spp 4 --frames 1:5 --out " + out, "--frames"},
        {"render " + dir.file("ok.json") + " --spp 4 --resolution 10 --out " + out, "--resolution"},
        {"render " + dir.file("ok.json") + " --spp 4 --bogus --out " + out, "unknown option --bogus"},
        {"render " + dir.file("ok.json") + " --spp 4 --mode radiance --sh-order 31 --out " + out, "--sh-order"},
        {"render " + dir.file("ok.json") + " --spp 4 --mode radiance --sh-tolerance 0 --out " + out, "--sh-tolerance"},
        {"render " + dir.file("ok.json") + " --spp 4 --mode diffuse --temporal sometimes --out " + out, "--temporal"},
        {"render " + dir.file("ok.json") + " --spp 4 --mode diffuse --max-lifespan 0 --out " + out, "--max-lifespan"},
        {"render " + dir.file("ok.json") + " --spp -3 --out " + out, "--spp"},
        {"render " + dir.file("ok.json") + " --spp 4 --mode diffuse --temporal-accuracy 0 --out " + out, "--temporal-accuracy"},
        {"render " + dir.file("ok.json") + " --spp 4 --mode diffuse --temporal-accuracy -0.5 --out " + out, "--temporal-accuracy"},
        {"render " + dir.file("ok.json") + " --spp 4 --threads -1 --out " + out, "--threads"},
        {"render " + dir.file("ok.json") + " --spp 4 --out " + dir.file("ok.json") + "/frames", "--out: cannot create directory"},
        {"render " + dir.file("ok.json") + " --spp 4 --temporal-tau norm --out " + out, "--temporal-tau"},
        {"render " + dir.file("ok.json") + " --spp 4 --noise pink --out " + out, "--noise"},
        {"render " + dir.file("ok.json") + " --spp 4 --mode fast --out " + out, "unknown mode 'fast'"},
        {"render --out " + out, "expected 1 argument"},
        {"diff " + dir.file("a.exr") + " " + dir.file("b.exr"), "a.exr"},
        {"explode", "unknown command 'explode'"},
    };
    for (const auto &[args, part] : cases) {
        INFO("trc " << args);
        const Run r = runTrc(dir, args);
        CHECK(r.status == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find(part) != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}

TEST_CASE("trc render a glTF scene: --fps sets its frames, and bad glTF input is one line, exit status 2, nothing written", "[cli][gltf]") {
    test::TempDir dir;
    const std::string scene = test::sourcePath("scenes/gltf/glossy-slide.gltf");
    const std::string outDir = dir.file("gltf");
    // Two seconds of animation at 2 frames per second: floor(2 * 2) + 1 = 5 frames.
    const Run r = runTrc(dir, "render " + scene + " --mode pt --fps 2 --spp 1 --resolution 8x8 --bounces 1 --quiet --out " + outDir);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(std::filesystem::exists(outDir + "/frame_0004.exr"));
    CHECK_FALSE(std::filesystem::exists(outDir + "/frame_0005.exr"));
    const auto stats = nlohmann::json::parse(slurp(outDir + "/stats.json"));
    CHECK(stats["settings"]["fps"] == 2.0);
    CHECK(stats["frames"].size() == 5);

    test::writeFile(dir.file("bad.gltf"), R"({"asset": {"version": "2.0"}, "extensionsRequired": ["EXT_meshopt_compression"]})");
    test::writeFile(dir.file("ok.json"), R"({"camera": {"keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]}, "objects": []})");
    const std::string out = dir.file("never");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"render " + dir.file("bad.gltf") + " --out " + out, "bad.gltf: /extensionsRequired/0: extension 'EXT_meshopt_compression'"},
        {"info " + dir.file("bad.gltf"), "/extensionsRequired/0"},
        {"render " + scene + " --fps 0 --out " + out, "--fps"},
        {"render " + scene + " --camera nobody --out " + out, "/cameras: no camera or camera node named 'nobody'"},
        {"render " + dir.file("ok.json") + " --camera main --out " + out, "only in a glTF scene"},
    };
    for (const auto &[args, part] : cases) {
        INFO("trc " << args);
        const Run bad = runTrc(dir, args);
        CHECK(bad.status == 2);
        CHECK(lines(bad.err) == 1);
        CHECK(bad.err.find(part) != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}

namespace {

/// A glTF file of one unit quad facing +z with the default material: no camera, no light.
std::string bareGltf(const test::TempDir &dir, const nlohmann::json &material = nullptr) {
    test::GltfBuilder g;
    const int pos = g.vec3(test::unitQuad());
    const int idx = g.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, test::kU16, "SCALAR", 6);
    g.node({{"name", "quad"}, {"mesh", g.mesh(pos, idx, -1, material.is_null() ? -1 : 0)}});
    if (!material.is_null()) g.j["materials"] = {material};
    return test::writeFile(dir.file(material.is_null() ? "bare.gltf" : "material.gltf"), g.text());
}

size_t count(const std::string &s, const std::string &part) {
    size_t n = 0;
    for (size_t at = s.find(part); at != std::string::npos; at = s.find(part, at + 1)) ++n;
    return n;
}

} // namespace

TEST_CASE("trc render --default-camera --default-light renders a glTF file with neither, one note each, and info, compare and export take them", "[cli][gltf]") {
    test::TempDir dir;
    const std::string scene = bareGltf(dir), never = dir.file("never");
    const Run refused = runTrc(dir, "render " + scene + " --out " + never);
    CHECK(refused.status == 2);
    CHECK(lines(refused.err) == 1);
    CHECK(refused.err.find("--default-camera") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(never));

    const std::string flags = " --default-camera --default-light", out = dir.file("lit");
    const Run r = runTrc(dir, "render " + scene + flags + " --mode pt --spp 2 --resolution 8x8 --bounces 1 --quiet --out " + out);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(count(r.err, "trc: note: ") == 2);
    CHECK(count(r.err, "trc: warning: ") == 0);
    const Image img = readExr(test::frameExr(out, 0));
    double sum = 0.0;
    for (const Color3f &p : img.pixels) sum += luminance(p);
    CHECK(sum > 0.0);
    const auto stats = nlohmann::json::parse(slurp(out + "/stats.json"));
    CHECK(stats["settings"]["default_camera"] == true);
    CHECK(stats["settings"]["default_light"] == true);

    const Run info = runTrc(dir, "info --json " + scene + flags);
    INFO(info.err);
    CHECK(info.status == 0);
    const Run compare = runTrc(dir, "compare " + scene + flags + " --resolution 8x8 --spp 1 --ref-spp 2 --bounces 1 --quiet --ref-cache " + dir.file("cache") +
                                        " --out " + dir.file("cmp"));
    INFO(compare.err);
    CHECK(compare.status == 0);
    const Run exported = runTrc(dir, "export " + scene + flags + " --out " + dir.file("exp"));
    INFO(exported.err);
    REQUIRE(exported.status == 0);
    CHECK(nlohmann::json::parse(slurp(dir.file("exp") + "/scene.json"))["lights"].size() == 1);
}

TEST_CASE("bad KHR_texture_transform input is one line naming the JSON path, exit status 2, nothing written", "[cli][gltf][bad-input]") {
    test::TempDir dir;
    const nlohmann::json material = {
        {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"scale", {1, 0}}}}}}}}}}};
    const std::string scene = bareGltf(dir, material), out = dir.file("never");
    const Run bad = runTrc(dir, "render " + scene + " --default-camera --default-light --out " + out);
    CHECK(bad.status == 2);
    CHECK(lines(bad.err) == 1);
    CHECK(bad.err.find("material.gltf: /materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/scale: ") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("trc info and trc compare sample a glTF scene's animation at --fps as trc render does", "[cli][gltf]") {
    test::TempDir dir;
    const std::string scene = test::sourcePath("scenes/gltf/glossy-slide.gltf");
    // Two seconds of animation: floor(2 * 12) + 1 = 25 frames at 12 frames per second, 49 at the default 24.
    const Run at12 = runTrc(dir, "info --json --fps 12 " + scene), at24 = runTrc(dir, "info --json " + scene);
    INFO(at12.err << at24.err);
    REQUIRE(at12.status == 0);
    REQUIRE(at24.status == 0);
    CHECK(nlohmann::json::parse(at12.out)["frames"] == 25);
    CHECK(nlohmann::json::parse(at24.out)["frames"] == 49);
    // compare renders the first frame of --frames: frame 30 exists at 24 fps and not at 12.
    const std::string common = "compare " + scene + " --resolution 8x8 --spp 1 --ref-spp 2 --bounces 1 --quiet --frames 30 --ref-cache " +
                               dir.file("cache") + " --out ";
    CHECK(runTrc(dir, common + dir.file("c24")).status == 0);
    const Run c12 = runTrc(dir, common + dir.file("c12") + " --fps 12");
    CHECK(c12.status == 2);
    CHECK(c12.err.find("--frames") != std::string::npos);
}

TEST_CASE("trc render --help lists every option with its default", "[cli]") {
    test::TempDir dir;
    const Run r = runTrc(dir, "render --help");
    CHECK(r.status == 0);
    for (const char *opt : {"--out", "--mode", "--spp", "--bounces", "--frames", "--resolution", "--threads", "--seed", "--quiet"})
        CHECK(r.out.find(opt) != std::string::npos);
    CHECK(r.out.find("(default: 16)") != std::string::npos);
    CHECK(runTrc(dir, "--help").status == 0);
    CHECK(runTrc(dir, "info --help").status == 0);
    CHECK(runTrc(dir, "diff --help").status == 0);
}

TEST_CASE("trc info reports objects and effects", "[cli]") {
    test::TempDir dir;
    const Run r = runTrc(dir, "info --json " + test::sourcePath("scenes/moving-light.json"));
    REQUIRE(r.status == 0);
    const auto info = nlohmann::json::parse(r.out);
    CHECK(info["frames"] == 60);
    CHECK(info["effects"]["lights_move"] == true);
    CHECK(info["effects"]["glossy"] == true);
    bool animated = false;
    for (const auto &o : info["objects"]) animated = animated || o["animated"].get<bool>();
    CHECK(animated);
    const Run text = runTrc(dir, "info " + test::sourcePath("scenes/cornell-box.json"));
    CHECK(text.status == 0);
    CHECK(text.out.find("effects the scene calls for") != std::string::npos);
}

TEST_CASE("trc diff of an image with itself is zero and writes a heatmap", "[cli]") {
    test::TempDir dir;
    const Run r = runTrc(dir, "render " + test::sourcePath("scenes/cornell-box.json") + " --spp 1 --resolution 16x16 --quiet --out " + dir.file("o"));
    REQUIRE(r.status == 0);
    const std::string exr = dir.file("o/frame_0000.exr");
    const Run d = runTrc(dir, "diff --json " + exr + " " + exr + " --heatmap " + dir.file("heat.png"));
    REQUIRE(d.status == 0);
    const auto m = nlohmann::json::parse(d.out);
    CHECK(m["rmse"] == 0.0);
    CHECK(m["relmse"] == 0.0);
    CHECK(std::filesystem::exists(dir.file("heat.png")));
}

// trc render's frame EXRs carry the denoiser layers (albedo.R/G/B, normal.X/Y/Z) and the material layer (material.id)
// beside the colour in every mode, single frames and temporal sequences alike.
#include "core/image/frame_exr.h"
#include "tests/support/run_trc.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

TEST_CASE("trc render writes albedo, normal and material layers in every mode, for one frame and for temporal sequences", "[cli][aov]") {
    test::TempDir dir;
    // A diffuse plane of reflectance (0.25, 0.5, 0.75) filling the view, facing the camera, lit from behind the camera.
    const std::string scene = test::writeFile(dir.file("plane.json"), R"({
      "frames": 3,
      "camera": {"resolution": [12, 10], "fov": 20, "keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
      "materials": {"m": {"type": "diffuse", "albedo": [0.25, 0.5, 0.75]}, "light": {"type": "emitter", "radiance": [3, 3, 3]}},
      "objects": [{"name": "plane", "quad": {"origin": [-5, -5, 0], "edge_u": [10, 0, 0], "edge_v": [0, 10, 0]}, "material": "m"},
                  {"name": "lamp", "quad": {"origin": [-1, -1, 4], "edge_u": [0, 2, 0], "edge_v": [2, 0, 0]}, "material": "light"}]})");
    const std::vector<std::string> channels{"B", "G", "R", "albedo.B", "albedo.G", "albedo.R", "material.id", "normal.X", "normal.Y", "normal.Z"};
    const std::vector<std::pair<std::string, int>> jobs{{"--mode pt --frames 0", 1},
                                                        {"--mode diffuse --frames 0", 1},
                                                        {"--mode radiance --frames 0", 1},
                                                        {"--mode pt --frames 0:1", 2},
                                                        {"--mode diffuse --frames 0:2 --temporal interpolated", 3},
                                                        {"--mode radiance --frames 0:1 --temporal lifespan", 2}};
    for (const auto &[job, expectedFrames] : jobs) {
        const std::string out = dir.file("out");
        std::filesystem::remove_all(out);
        const test::Run r = test::runTrc(dir, "render " + scene + " " + job + " --spp 2 --bounces 1 --hemisphere 6 --quiet --out " + out);
        INFO(job << ": " << r.err);
        REQUIRE(r.status == 0);
        int frames = 0;
        for (int f = 0; std::filesystem::exists(test::frameExr(out, f)); ++f, ++frames) {
            const std::string exr = test::frameExr(out, f);
            CHECK(exrChannelNames(exr) == channels);
            const Image albedo = readExr(exr, kAlbedoChannels), normal = readExr(exr, kNormalChannels), colour = readExr(exr);
            const Image material = readExr(exr, kMaterialChannels);
            for (size_t i = 0; i < albedo.pixels.size(); ++i) {
                CHECK((albedo.pixels[i] == Color3f(0.25f, 0.5f, 0.75f)).all());
                CHECK((normal.pixels[i].matrix() - Vector3f(0, 0, 1)).norm() <= 1e-6f);
                CHECK(colour.pixels[i].minCoeff() > 0.0f); // the lit plane: the colour is its own, not a layer's
                CHECK((material.pixels[i] == Color3f(1.0f, 0.0f, 0.0f)).all()); // "m": 1 (the scene holds its materials in name order); no G, B: 0
            }
        }
        CHECK(frames == expectedFrames);
    }
}

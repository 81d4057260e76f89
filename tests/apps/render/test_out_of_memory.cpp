// A render that cannot get its memory says so in one line and leaves nothing behind
// (apps/render/render_command.cpp). The memory is limited with the shell's ulimit -v.
#include "tests/support/run_trc.h"

#include <catch2/catch.hpp>

#include <filesystem>

using namespace trc;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true; // AddressSanitizer reserves terabytes of address space: ulimit -v cannot be used
#else
constexpr bool kSanitized = false;
#endif

/// trc with its address space limited to `kb` KiB.
test::Run runLimited(const test::TempDir &dir, int kb, const std::string &args) {
    const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
    const std::string cmd = "ulimit -v " + std::to_string(kb) + "; " + TRC_EXECUTABLE + " " + args + " >" + out + " 2>" + err;
    const int rc = std::system(("sh -c '" + cmd + "'").c_str());
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, test::slurp(out), test::slurp(err)};
}

} // namespace

TEST_CASE("a render that runs out of memory says so in one line, exit 1, and leaves nothing behind", "[cli][memory]") {
    if (kSanitized) {
        WARN("not run under AddressSanitizer (ulimit -v)");
        return;
    }
    test::TempDir dir;
    // 16384x16384: the colour buffer alone needs 3 GB, twice the limit (with the albedo and normal layers 9 GB).
    for (const char *mode : {"pt", "radiance"}) {
        const std::string out = dir.file(std::string("out-") + mode);
        const std::string args = test::sourcePath("scenes/glossy-spheres.json") + " --mode " + mode + " --frames 0:1 --temporal interpolated --resolution 16384x16384 --spp 1 --quiet --out " + out;
        const test::Run r = runLimited(dir, 1500 * 1024, "render " + args);
        INFO(mode << ": " << r.err);
        CHECK(r.status == 1);
        CHECK(test::lines(r.err) == 1);
        CHECK(r.err.find("out of memory rendering 16384x16384 in " + std::string(mode) + " mode") != std::string::npos);
        CHECK(r.err.find("internal error") == std::string::npos);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}

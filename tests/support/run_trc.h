// Running the trc executable from the tests: exit status and captured output.
#pragma once

#include "core/image/image.h"
#include "tests/support/test_util.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace trc::test {

struct Run {
    int status = -1;
    std::string out, err;
};

/// A whole file's text (empty when it cannot be read).
inline std::string slurp(const std::string &path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Runs trc with `args`, stdout and stderr captured in files of `dir`.
inline Run runTrc(const TempDir &dir, const std::string &args) {
    const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
    const int rc = std::system((std::string(TRC_EXECUTABLE) + " " + args + " >" + out + " 2>" + err).c_str());
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
}

/// OUT/frame_NNNN.exr of trc render.
inline std::string frameExr(const std::string &dir, int f) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.exr", f);
    return dir + name;
}

/// The two EXR files hold the same pixels, bit for bit.
inline bool samePixels(const std::string &a, const std::string &b) {
    const Image x = readExr(a), y = readExr(b);
    return x.width == y.width && x.height == y.height && std::equal(x.pixels.begin(), x.pixels.end(), y.pixels.begin(), [](const Color3f &p, const Color3f &q) {
               return (p == q).all();
           });
}

/// Newlines in s.
inline size_t lines(const std::string &s) { return size_t(std::count(s.begin(), s.end(), '\n')); }

} // namespace trc::test

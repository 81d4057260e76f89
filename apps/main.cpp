// trc: the one executable. `trc render`, `trc info`, `trc export`, `trc diff`, `trc sh-table`, `trc bench`.
// Exit status: 0 success, 2 bad input or usage, 1 internal error.
#include "apps/cli/commands.h"

#include "core/util/error.h"

#include <cstring>
#include <exception>
#include <iostream>
#include <map>

namespace {

const char *kUsage =
    "usage: trc COMMAND [options]\n"
    "\n"
    "trc renders glossy global illumination in animated scenes with temporal radiance caching.\n"
    "\n"
    "commands:\n"
    "  render SCENE.json   render frames to EXR + PNG, with stats.json\n"
    "  info SCENE.json     describe a scene and the effects it calls for\n"
    "  export SCENE        one frame of a scene (JSON or glTF) as a static trc JSON scene with OBJ meshes\n"
    "  diff A.exr B.exr    error of A against the reference B\n"
    "  compare SCENE.json  diffuse mode, radiance mode and a converged pt reference side by side, with errors\n"
    "  sh-table            Phong exponent and GGX alpha each SH order represents, and its rotation cost\n"
    "  bench NAME          benchmarks (sh: SH rotation and evaluation; pt: traced rays/s against raw Embree;\n"
    "                      frame: where cache-mode frames spend their time, inside Embree and out; cache: lookups)\n"
    "\n"
    "`trc COMMAND --help` lists every option of a command with its default.\n";

} // namespace

int main(int argc, char **argv) {
    using Command = int (*)(const std::vector<std::string> &);
    const std::map<std::string, Command> commands = {
        {"render", trc::renderCommand}, {"info", trc::infoCommand}, {"export", trc::exportCommand}, {"diff", trc::diffCommand},
        {"compare", trc::compareCommand}, {"sh-table", trc::shTableCommand}, {"bench", trc::benchCommand}};
    if (argc < 2) {
        std::cerr << kUsage;
        return 2;
    }
    const std::string name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
        std::cout << kUsage;
        return 0;
    }
    if (name == "--version") {
        std::cout << "trc " << TRC_VERSION << "\n";
        return 0;
    }
    auto it = commands.find(name);
    if (it == commands.end()) {
        std::cerr << "trc: unknown command '" << name << "' (commands: render, info, export, diff, compare, sh-table, bench; see trc --help)\n";
        return 2;
    }
    try {
        return it->second(std::vector<std::string>(argv + 2, argv + argc));
    } catch (const trc::InputError &e) {
        std::cerr << "trc: error: " << e.what() << "\n";
        return 2;
    } catch (const trc::ResourceError &e) {
        std::cerr << "trc: error: " << e.what() << "\n";
        return 1;
    } catch (const std::exception &e) {
        std::cerr << "trc: internal error: " << e.what() << "\n";
        return 1;
    }
}

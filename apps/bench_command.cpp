// `trc bench WHAT`: benchmarks, one entry per subject in an explicit table.
#include "apps/commands.h"

#include "core/error.h"

#include <iostream>
#include <map>

namespace trc {

int benchCommand(const std::vector<std::string> &args) {
    using Bench = int (*)(const std::vector<std::string> &);
    static const std::map<std::string, Bench> table = {{"pt", benchPt}};
    const std::string names = "pt";
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
        std::cout << "usage: trc bench WHAT [options]\n\nbenchmarks: " << names << "\n`trc bench WHAT --help` lists its options.\n";
        return args.empty() ? 2 : 0;
    }
    auto it = table.find(args[0]);
    if (it == table.end()) throw InputError("trc bench: unknown benchmark '" + args[0] + "' (known: " + names + ")");
    return it->second(std::vector<std::string>(args.begin() + 1, args.end()));
}

} // namespace trc

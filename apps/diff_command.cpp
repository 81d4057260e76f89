#include "apps/commands.h"
#include "apps/options.h"

#include "core/error.h"
#include "core/image_metrics.h"

#include <nlohmann/json.hpp>

#include <iostream>

namespace trc {

static const CommandSpec &diffSpec() {
    static const CommandSpec spec{"diff",
                                  "A.exr B.exr [--heatmap OUT.png] [--json]",
                                  "Compares image A with the reference B: RMSE and MAE over RGB, and relMSE,\n"
                                  "the mean of (a - b)^2 / (b^2 + 0.01) on luminance.",
                                  {{"heatmap", "OUT.png", "", "write a false-colour map of the per-pixel relative error (log scale 1e-4..1)"},
                                   {"json", "", "", "print JSON instead of text"}},
                                  2};
    return spec;
}

int diffCommand(const std::vector<std::string> &argv) {
    const ParsedArgs args = parseArgs(diffSpec(), argv);
    if (printHelpIfAsked(diffSpec(), args)) return 0;
    const Image a = readExr(args.positionals[0]), b = readExr(args.positionals[1]);
    if (a.width != b.width || a.height != b.height)
        throw InputError("trc diff: " + args.positionals[0] + " is " + std::to_string(a.width) + "x" + std::to_string(a.height) + " but " +
                         args.positionals[1] + " is " + std::to_string(b.width) + "x" + std::to_string(b.height));
    const ImageDiff d = compareImages(a, b);
    if (auto out = args.get("heatmap")) writePng(errorHeatmap(a, b), *out);
    if (args.has("json"))
        std::cout << nlohmann::json{{"rmse", d.rmse}, {"relmse", d.relmse}, {"mae", d.mae}}.dump() << "\n";
    else
        std::cout << "rmse   " << d.rmse << "\nrelmse " << d.relmse << "\nmae    " << d.mae << "\n";
    return 0;
}

} // namespace trc

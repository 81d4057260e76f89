// The trc subcommands. Each returns the process exit status and throws
// InputError for bad input (status 2).
#pragma once

#include <string>
#include <vector>

namespace trc {

int renderCommand(const std::vector<std::string> &args);
int infoCommand(const std::vector<std::string> &args);
int exportCommand(const std::vector<std::string> &args);
int diffCommand(const std::vector<std::string> &args);
int shTableCommand(const std::vector<std::string> &args);
int compareCommand(const std::vector<std::string> &args);
int benchCommand(const std::vector<std::string> &args);
int benchSh(const std::vector<std::string> &args);
int benchPt(const std::vector<std::string> &args);
int benchCache(const std::vector<std::string> &args);
int benchFrame(const std::vector<std::string> &args);

} // namespace trc

// Where lemca reads its data folders (tasks/, prompts/, scripts/, jobs/report/templates/)
// from at run time, never from a path fixed at build time: a copied or installed build reads
// its own. The root is the first folder holding tasks/, prompts/ and scripts/ among
//   1. the binary's folder and its two parents (a checkout with build/lemca or
//      build/tests/<test>), then <binary folder>/../share/lemca (an installed build);
//   2. the working directory and every folder above it (the working tree the user runs in).
// LEMCA_TASKS_DIR, LEMCA_PROMPTS_DIR, LEMCA_SCRIPTS_DIR and LEMCA_TEMPLATES_DIR override one
// folder each.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace lemca {

struct DataRoot {
  std::filesystem::path path;  // holds tasks/, prompts/, scripts/
  std::string how;             // "beside the binary /x/build/lemca" or "the working tree"
};

// The root as the rules above find it for `binary` and `cwd`; nullopt when none holds the
// three folders. Pure (for tests).
std::optional<DataRoot> FindDataRoot(const std::filesystem::path& binary,
                                     const std::filesystem::path& cwd);

// The root of this process (found once, from /proc/self/exe and the working directory).
const std::optional<DataRoot>& ThisDataRoot();

// `relative` under the root (e.g. "tasks"), or the folder `env_var` names when it is set and
// not empty. Throws lemca::Error saying where it looked when neither exists.
std::filesystem::path DataDir(const char* env_var, std::string_view relative);

// One line for logs: "lemca files: /x (beside the binary /x/build/lemca)", plus the folders
// an environment variable moves elsewhere.
std::string DescribeDataDirs();

}  // namespace lemca

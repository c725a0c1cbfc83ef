#include "engine/core/data_dirs.h"

#include <cstdlib>
#include <system_error>

#include "engine/core/check.h"

namespace lemca {
namespace {

namespace fs = std::filesystem;

bool HoldsData(const fs::path& dir) {
  std::error_code ec;
  for (const char* sub : {"tasks", "prompts", "scripts"}) {
    if (!fs::is_directory(dir / sub, ec)) return false;
  }
  return true;
}

// the variables that move one folder, with the folder each moves.
constexpr std::pair<const char*, const char*> kOverrides[] = {
    {"LEMCA_TASKS_DIR", "tasks"},
    {"LEMCA_PROMPTS_DIR", "prompts"},
    {"LEMCA_SCRIPTS_DIR", "scripts"},
    {"LEMCA_TEMPLATES_DIR", "jobs/report/templates"}};

const char* Set(const char* env_var) {
  const char* v = std::getenv(env_var);
  return v != nullptr && *v != '\0' ? v : nullptr;
}

}  // namespace

std::optional<DataRoot> FindDataRoot(const fs::path& binary, const fs::path& cwd) {
  if (!binary.empty()) {
    fs::path dir = binary.parent_path();
    for (int up = 0; up < 3 && !dir.empty(); ++up, dir = dir.parent_path()) {
      if (HoldsData(dir)) return DataRoot{dir, "beside the binary " + binary.string()};
      if (dir == dir.root_path()) break;
    }
    const fs::path share = (binary.parent_path().parent_path() / "share" / "lemca");
    if (HoldsData(share)) return DataRoot{share, "installed with the binary " + binary.string()};
  }
  for (fs::path dir = cwd; !dir.empty(); dir = dir.parent_path()) {
    if (HoldsData(dir)) return DataRoot{dir, "the working tree"};
    if (dir == dir.root_path()) break;
  }
  return std::nullopt;
}

const std::optional<DataRoot>& ThisDataRoot() {
  static const std::optional<DataRoot> root = [] {
    std::error_code ec;
    const fs::path binary = fs::read_symlink("/proc/self/exe", ec);
    const fs::path cwd = fs::current_path(ec);
    return FindDataRoot(ec ? fs::path() : binary, cwd);
  }();
  return root;
}

fs::path DataDir(const char* env_var, std::string_view relative) {
  if (const char* v = Set(env_var)) return v;
  const std::optional<DataRoot>& root = ThisDataRoot();
  if (!root) {
    std::error_code ec;
    throw Error("cannot find lemca's " + std::string(relative) +
                "/: no folder holding tasks/, prompts/ and scripts/ beside the binary " +
                fs::read_symlink("/proc/self/exe", ec).string() +
                " or above the working "
                "directory " +
                fs::current_path(ec).string() +
                "; run from a lemca checkout, install it (cmake --install), or set " + env_var);
  }
  return root->path / relative;
}

std::string DescribeDataDirs() {
  const std::optional<DataRoot>& root = ThisDataRoot();
  std::string line = root ? "lemca files: " + root->path.string() + " (" + root->how + ")"
                          : std::string("lemca files: no checkout or install found");
  for (const auto& [var, folder] : kOverrides) {
    if (const char* v = Set(var))
      line += "; " + std::string(folder) + "/ from " + v + " (" + var + ")";
  }
  return line;
}

}  // namespace lemca

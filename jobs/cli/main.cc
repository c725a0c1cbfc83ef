// lemca: the command-line entry point (SPEC §12). Errors go to stderr with exit code 2.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include "engine/core/check.h"
#include "engine/core/data_dirs.h"
#include "engine/core/mujoco_errors.h"
#include "engine/core/temp_files.h"
#include "jobs/cli/command.h"
#include "jobs/cli/thread_limit.h"

namespace lemca::cli {

std::vector<CommandEntry>& Commands() {
  static std::vector<CommandEntry> commands;
  return commands;
}

}  // namespace lemca::cli

int main(int argc, char** argv) {
  lemca::InstallMujocoErrorHandlers();
  lemca::RemoveTempFilesOnSignal();  // a stopped command leaves no .tmp files
  CLI::App app{"lemca: synthesize resource-efficient mode-switching controllers"};
  app.require_subcommand(1);
  // the version, and where this binary reads tasks/, prompts/ and scripts/ from.
  app.set_version_flag(
      "--version", std::string("lemca ") + lemca::CodeVersion() + "\n" + lemca::DescribeDataDirs());

  // build sub-commands in a stable (alphabetical) order.
  auto& commands = lemca::cli::Commands();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<CLI::App*, std::function<int()>> runners;
  for (auto& entry : commands) {
    CLI::App* sub = app.add_subcommand(entry.name, entry.help);
    runners[sub] = entry.setup(sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    // every command, run by hand or as an executor's child, keeps to LEMCA_THREADS.
    const auto threads = lemca::cli::ThreadLimit();
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
  } catch (const lemca::Error& e) {
    std::cerr << "lemca: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lemca: internal error: " << e.what() << "\n";
    return 2;
  }
  return 2;
}

// The lemca command registry. Each jobs/cli/cmd_<name>.cc registers one sub-command with a
// static Registrar; jobs/cli/main.cc builds the CLI11 app from the registry.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace lemca::cli {

// Adds the command's options to `sub` and returns the function that runs it (exit code).
using CommandSetup = std::function<std::function<int()>(CLI::App* sub)>;

struct CommandEntry {
  std::string name;
  std::string help;
  CommandSetup setup;
};

std::vector<CommandEntry>& Commands();

struct Registrar {
  Registrar(std::string name, std::string help, CommandSetup setup) {
    Commands().push_back({std::move(name), std::move(help), std::move(setup)});
  }
};

// A run folder named on the command line, made absolute and normal ("artifacts/default/" ->
// "/repo/artifacts/default"): job records key their inputs by path, and the stages the driver
// spawns must name them as the driver does, whatever the working directory.
inline std::string AbsoluteFolder(const std::string& path) {
  std::filesystem::path p = std::filesystem::absolute(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.string();
}

}  // namespace lemca::cli

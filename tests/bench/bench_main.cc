// lemca_bench: runs every registered benchmark and prints json lines.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/core/mujoco_errors.h"
#include "tests/bench/bench.h"

namespace lemca::bench {

std::vector<BenchEntry>& Benches() {
  static std::vector<BenchEntry> benches;
  return benches;
}

}  // namespace lemca::bench

int main(int argc, char** argv) {
  lemca::InstallMujocoErrorHandlers();
  const std::string filter = argc > 1 ? argv[1] : "";
  int failures = 0;
  for (const auto& entry : lemca::bench::Benches()) {
    if (!filter.empty() && entry.name.find(filter) == std::string::npos) continue;
    try {
      for (const auto& r : entry.fn()) {
        nlohmann::ordered_json line;
        line["bench"] = entry.name;
        for (const auto& [k, v] : r.metrics) line[k] = v;
        for (const auto& [k, v] : r.notes) line[k] = v;
        std::cout << line.dump() << std::endl;
      }
    } catch (const std::exception& e) {
      nlohmann::ordered_json line;
      line["bench"] = entry.name;
      line["error"] = e.what();
      std::cout << line.dump() << std::endl;
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}

// The sources form layers, bottom first: a file includes only its own layer and the layers
// below, so no two folders include each other and a change in a lower layer never needs an
// upper one. A folder is one layer unless its files are listed one by one (jobs/ top level).
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/atomic_file.h"

namespace lemca::jobs {
namespace {

namespace fs = std::filesystem;

const std::vector<std::vector<std::string>>& Layers() {
  static const std::vector<std::vector<std::string>> layers = {
      {"engine/core"},
      {"engine/design"},
      {"engine/nn"},
      {"engine/io"},
      {"engine/llm"},
      {"engine/sim"},
      {"engine/eval"},
      {"engine/rl"},
      {"engine/planners"},
      {"tasks"},
      // the job model knows files, records and processes, nothing of runs or tasks.
      {"jobs/scheduler"},
      {"jobs/run_config", "jobs/tree", "jobs/synthesis"},  // what a run is
      {"jobs/search"},                                     // designers and selection
      {"jobs/stages"},
      {"jobs/generation", "jobs/sweep", "jobs/ablation"},  // the drivers
      {"jobs/minari_export"},                              // a design's evaluation, exported
      {"jobs/bo"},                                         // BO-MSC, a driver on the stages
      {"jobs/report"},
      {"jobs/cli"},
  };
  return layers;
}

// the layer of a source path ("jobs/stages/select.cc", "jobs/tree.h"); -1 when none.
int LayerOf(const std::string& path) {
  int best = -1;
  size_t best_length = 0;
  for (size_t i = 0; i < Layers().size(); ++i) {
    for (const std::string& prefix : Layers()[i]) {
      const bool inside = path.rfind(prefix + "/", 0) == 0 || path.rfind(prefix + ".", 0) == 0;
      if (inside && prefix.size() > best_length) {
        best = static_cast<int>(i);
        best_length = prefix.size();
      }
    }
  }
  return best;
}

TEST_CASE("every source includes only its own layer and the layers below it", "[layering]") {
  const fs::path root = LEMCA_SOURCE_DIR;
  int files = 0;
  for (const char* top : {"engine", "tasks", "jobs"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".h" && ext != ".cc") continue;
      ++files;
      const std::string file = entry.path().lexically_relative(root).generic_string();
      const int layer = LayerOf(file);
      INFO(file);
      REQUIRE(layer >= 0);  // a new folder or top-level file gets its place in Layers()
      const std::string text = ReadFile(entry.path());
      for (size_t at = text.find("#include \""); at != std::string::npos;
           at = text.find("#include \"", at + 1)) {
        const std::string header = text.substr(at + 10, text.find('"', at + 10) - at - 10);
        INFO(file << " includes " << header);
        const int below = LayerOf(header);
        CHECK(below >= 0);
        CHECK(below <= layer);
      }
    }
  }
  CHECK(files >= 250);
}

TEST_CASE("the layering test finds an upward include", "[layering]") {
  CHECK(LayerOf("jobs/scheduler/executor.h") < LayerOf("jobs/run_config.h"));
  CHECK(LayerOf("jobs/stages/select.cc") < LayerOf("jobs/bo/bo_run.h"));
  CHECK(LayerOf("jobs/search/llm_designer.cc") < LayerOf("jobs/stages/stage.h"));
  CHECK(LayerOf("engine/core/check.h") < LayerOf("engine/design/design.h"));
  CHECK(LayerOf("jobs/treehouse.h") == -1);
  CHECK(LayerOf("jobs/tree.h") == LayerOf("jobs/run_config.h"));
  // test support (the llm fakes) is no layer: a production include of it fails.
  CHECK(LayerOf("tests/support/scripted_client.h") == -1);
}

}  // namespace
}  // namespace lemca::jobs

// lemca report DIR: the run's report (SPEC §9); prints its path.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "jobs/cli/command.h"
#include "jobs/report/report.h"

namespace lemca::cli {
namespace {

const Registrar kReport("report", "write the run's report (report/index.html)", [](CLI::App* sub) {
  auto run = std::make_shared<std::string>();
  sub->add_option("DIR", *run, "run folder, e.g. artifacts/default")
      ->required()
      ->transform(AbsoluteFolder);
  return [run]() {
    std::cout << (jobs::WriteReport(*run) / "index.html").string() << "\n";
    return 0;
  };
});

}  // namespace
}  // namespace lemca::cli

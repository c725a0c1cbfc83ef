// lemca validate FILE...: SPEC §3 validation of design files. Prints "FILE: ok" for each valid
// file on stdout and every diagnostic of each invalid one on stderr; exit 0 when all are valid.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "engine/design/validate.h"
#include "jobs/cli/command.h"
#include "tasks/task_registry.h"

namespace lemca::cli {
namespace {

const Registrar kValidate("validate",
                          "check design files (schema, domains, predicates, probe states)",
                          [](CLI::App* sub) {
                            auto files = std::make_shared<std::vector<std::string>>();
                            sub->add_option("FILE", *files, "design YAML files")->required();
                            return [files]() {
                              bool all_ok = true;
                              for (const std::string& file : *files) {
                                const Validation v = ValidateDesignFile(file, GetTaskInfo);
                                if (v.ok()) {
                                  std::cout << file << ": ok\n";
                                } else {
                                  all_ok = false;
                                  std::cerr << v.Message() << "\n";
                                }
                              }
                              std::cout.flush();
                              return all_ok ? 0 : 2;
                            };
                          });

}  // namespace
}  // namespace lemca::cli

#include "engine/design/task_info.h"

#include <algorithm>

#include "engine/core/check.h"

namespace lemca {

std::string ResolveCostStructure(const TaskInfo& info, const std::string& name) {
  const std::vector<std::string> known = info.cost_structures();
  if (name.empty()) return known.empty() ? std::string() : known.front();
  if (std::find(known.begin(), known.end(), name) != known.end()) return name;
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  throw Error("unknown cost structure '" + name + "' for task '" + std::string(info.name()) +
              "'; known: " + list);
}

}  // namespace lemca

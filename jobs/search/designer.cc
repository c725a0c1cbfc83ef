#include "jobs/search/designer.h"

#include <cstdlib>

#include "engine/core/check.h"
#include "jobs/search/llm_designer.h"
#include "jobs/search/offline_designer.h"

namespace lemca::jobs {
namespace {

bool HaveEndpoint() {
  const char* url = std::getenv("LEMCA_LLM_BASE_URL");
  return url != nullptr && *url != '\0';
}

}  // namespace

std::string ResolveDesignerKind(const RunConfig& config) {
  if (config.designer == "auto") return HaveEndpoint() ? "llm" : "offline";
  return config.designer;
}

std::unique_ptr<Designer> MakeDesigner(const RunConfig& config, std::string* announcement,
                                       const std::filesystem::path& run_dir) {
  const std::string kind = ResolveDesignerKind(config);
  if (kind == "offline") {
    if (announcement) {
      *announcement = config.designer == "auto" ? "designer: offline (no LEMCA_LLM_BASE_URL set)"
                                                : "designer: offline";
    }
    return std::make_unique<OfflineDesigner>();
  }
  return MakeLlmDesigner(config, announcement, run_dir);
}

}  // namespace lemca::jobs

// cup-catch's static side (paper appendix RF-DMC): a RayScan task with its own rate and
// predicate variables; sensors and cost model are shared (tasks/rf-dmc/rayscan_info.h).
#pragma once

#include "tasks/rf-dmc/rayscan_info.h"

namespace lemca {

class CupCatchInfo final : public RayScanTaskInfo {
 public:
  CupCatchInfo();
};

}  // namespace lemca

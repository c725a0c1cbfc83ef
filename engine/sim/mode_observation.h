// The observation of one mode: the concatenation over its sensors of each sensor's last h
// readings (newest first), written into an environment's zero-padded observation row.
//
// Row layout of a mode with sensors s_1..s_n (width w_i, history h_i):
//   [s_1 reading t, s_1 reading t-1, ..., s_1 reading t-h_1+1, s_2 reading t, ..., 0 padding]
// The row itself is the history store of the active mode: a step inside the same mode shifts
// each sensor's block by one reading and writes the newest in front. At an episode's start
// every slot of a sensor holds its first reading. A mode entered mid-episode resumes from the
// history the batch engine kept for it while it was inactive (the paper's fixed-length FIFO;
// engine/sim/batch_env.h). A blind mode (no sensors) has width 0 and an all-zero row.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/design/design.h"
#include "engine/design/task_info.h"
#include "engine/sim/task_env.h"

namespace lemca {

class ModeObservation {
 public:
  // Resolves every sensor of `mode` once. Throws lemca::Error "<path>:line:col: ..." when a
  // sensor cannot be built, its history is not an integer >= 1, or the reader's width
  // disagrees with TaskInfo::ReadingWidth.
  ModeObservation(const TaskEnv& task, const TaskInfo& info, const Mode& mode,
                  const std::string& design_path);

  int width() const { return width_; }  // sum over sensors of history * reading width
  // true when a sensor keeps more than its newest reading (history > 1): only such a mode
  // has a past to carry across an inactive stretch.
  bool keeps_history() const { return keeps_history_; }

  // An episode's first observation: zeros row[0, row_width), then reads each sensor once and
  // copies the reading into all of its history slots.
  void Enter(const EnvInstance& env, Rng* rng, float* row, int row_width) const;

  // A step inside the mode: shifts each sensor's history one reading back, reads the newest.
  void Push(const EnvInstance& env, Rng* rng, float* row) const;

 private:
  struct Slot {
    std::unique_ptr<SensorReader> reader;
    int width = 0;    // values per reading
    int history = 1;  // readings kept
    int offset = 0;   // first value in the row
  };
  std::vector<Slot> slots_;
  int width_ = 0;
  bool keeps_history_ = false;
};

}  // namespace lemca

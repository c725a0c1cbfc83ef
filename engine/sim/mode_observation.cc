#include "engine/sim/mode_observation.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/core/check.h"

namespace lemca {
namespace {

// "path:line:col: " for a position in the design file (line 0 = unknown position).
std::string Where(const std::string& path, const Mark& mark) {
  std::string s = path.empty() ? "<design>" : path;
  if (mark.line > 0) s += ":" + std::to_string(mark.line) + ":" + std::to_string(mark.column);
  return s + ": ";
}

// the history depth of a sensor: an integer >= 1, 1 when omitted.
int HistoryOf(const SensorSpec& spec, const std::string& path) {
  const auto it = spec.numbers.find("history");
  if (it == spec.numbers.end()) return 1;
  const double h = it->second;
  if (!(h >= 1.0 && h <= 1e6 && h == std::floor(h))) {
    const auto mark = spec.marks.count("history") ? spec.marks.at("history") : spec.mark;
    throw Error(Where(path, mark) + spec.type + ": history must be an integer >= 1, got " +
                std::to_string(h));
  }
  return static_cast<int>(h);
}

}  // namespace

ModeObservation::ModeObservation(const TaskEnv& task, const TaskInfo& info, const Mode& mode,
                                 const std::string& design_path) {
  for (const SensorSpec& spec : mode.sensors) {
    Slot slot;
    try {
      slot.reader = task.MakeSensor(spec);
    } catch (const Error& e) {
      throw Error(Where(design_path, spec.mark) + "mode '" + mode.name + "': " + e.what());
    }
    slot.width = slot.reader->width();
    const int expected = info.ReadingWidth(spec);
    if (slot.width != expected) {
      throw Error(Where(design_path, spec.mark) + "mode '" + mode.name + "': sensor " + spec.type +
                  " reads " + std::to_string(slot.width) + " values but the task declares " +
                  std::to_string(expected));
    }
    slot.history = HistoryOf(spec, design_path);
    keeps_history_ = keeps_history_ || slot.history > 1;
    slot.offset = width_;
    width_ += slot.width * slot.history;
    slots_.push_back(std::move(slot));
  }
}

void ModeObservation::Enter(const EnvInstance& env, Rng* rng, float* row, int row_width) const {
  if (row_width > 0) std::memset(row, 0, sizeof(float) * row_width);
  for (const Slot& slot : slots_) {
    float* block = row + slot.offset;
    slot.reader->Read(env, rng, block);
    for (int k = 1; k < slot.history; ++k) {
      std::memcpy(block + k * slot.width, block, sizeof(float) * slot.width);
    }
  }
}

void ModeObservation::Push(const EnvInstance& env, Rng* rng, float* row) const {
  for (const Slot& slot : slots_) {
    float* block = row + slot.offset;
    if (slot.history > 1) {
      std::memmove(block + slot.width, block, sizeof(float) * slot.width * (slot.history - 1));
    }
    slot.reader->Read(env, rng, block);
  }
}

}  // namespace lemca

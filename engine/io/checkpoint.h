// checkpoint.h5: a generic container of named flat float32 buffers plus string, number and
// integer attributes, all keyed by HDF5 path. MSC-PPO decides what goes in and names the keys
// (engine/rl/msc_checkpoint.h). Layout: artifacts/README.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/h5.h"

namespace lemca::io {

inline const h5::Format kCheckpointFormat{"lemca-checkpoint", 1};

// Keys are absolute HDF5 paths. A buffer key names a dataset ("/critic/params"); an attribute
// key names the attribute's owner and then the attribute ("/optim/critic/step" is attribute
// `step` of group /optim/critic; "/seed" is attribute `seed` of the root). The root
// attributes format, format_version, code_version and created_utc are reserved.
struct Checkpoint {
  std::map<std::string, std::vector<float>> buffers;          // float32 dataset path -> values
  std::map<std::string, std::vector<double>> double_buffers;  // float64 datasets (statistics)
  std::map<std::string, std::string> strings;                 // vlen UTF-8 string attributes
  std::map<std::string, double> numbers;                      // double attributes
  std::map<std::string, int64_t> integers;                    // int64 attributes
  std::map<std::string, std::vector<int64_t>> int_lists;      // int64 array attributes
  std::string source;  // the file it was read from, for messages; empty when built in memory

  // accessors: a missing key is "SOURCE: checkpoint has no buffer '/x'".
  const std::vector<float>& Buffer(std::string_view key) const;
  const std::vector<double>& DoubleBuffer(std::string_view key) const;
  const std::string& String(std::string_view key) const;
  double Number(std::string_view key) const;
  int64_t Integer(std::string_view key) const;
  const std::vector<int64_t>& IntList(std::string_view key) const;
};

void WriteCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
Checkpoint ReadCheckpoint(const std::filesystem::path& path);

}  // namespace lemca::io

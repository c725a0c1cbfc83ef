// checkpoint.h5: a generic container of named flat float32 buffers plus string, number and
// integer attributes, all keyed by HDF5 path. MSC-PPO decides what goes in; the standard
// paths below keep writers and readers in agreement. Layout: artifacts/README.md.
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

  // the design the checkpoint was trained for (kDesignFingerprint), or "" when absent.
  std::string design_fingerprint() const;
  // throws "SOURCE: checkpoint was trained for design <have>, not <want> (...)" on mismatch.
  void RequireDesign(std::string_view fingerprint) const;
};

void WriteCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
Checkpoint ReadCheckpoint(const std::filesystem::path& path);

// Standard keys. Modes and nets are single path components (no '/').
namespace ckpt {
inline constexpr const char* kCriticParams = "/critic/params";
inline constexpr const char* kConfigYaml = "/config_yaml";
inline constexpr const char* kDesignYaml = "/design_yaml";
inline constexpr const char* kDesignFingerprint = "/design_fingerprint";
inline constexpr const char* kSeed = "/seed";
inline constexpr const char* kStage = "/stage";
inline constexpr const char* kIteration = "/iteration";
std::string ActorParams(std::string_view mode);    // /modes/<mode>/actor/params
std::string MonitorParams(std::string_view mode);  // /modes/<mode>/monitor/params
// layer sizes of a net as an int list beside its params: <net group>/layer_sizes.
std::string LayerSizes(std::string_view params_key);
std::string OptimM(std::string_view net);            // /optim/<net>/m
std::string OptimV(std::string_view net);            // /optim/<net>/v
std::string OptimStep(std::string_view net);         // /optim/<net>/step (integer)
std::string NormalizerMean(std::string_view mode);   // /normalizer/<mode>/mean (double buffer)
std::string NormalizerVar(std::string_view mode);    // /normalizer/<mode>/var (double buffer)
std::string NormalizerCount(std::string_view mode);  // /normalizer/<mode>/count (number)
}  // namespace ckpt

}  // namespace lemca::io

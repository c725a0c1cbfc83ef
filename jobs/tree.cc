#include "jobs/tree.h"

#include <cstdio>

#include "engine/io/artifacts.h"

namespace lemca::jobs {

std::string RunTree::GenName(int g) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "gen_%03d", g);
  return buf;
}

std::string MetricsDigest(const fs::path& metrics_h5) {
  return io::MetricsDigest(io::ReadMetrics(metrics_h5));
}

}  // namespace lemca::jobs

// archive.h5: the /designs table, one row per evaluated design of a run.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>

#include "engine/core/check.h"
#include "engine/io/artifacts.h"
#include "engine/io/csv.h"
#include "engine/io/field_docs.h"
#include "engine/io/table.h"

namespace lemca::io {
namespace {

const std::set<std::string> kFixedColumns = {
    "generation", "design_id", "parent_id",  "parent_generation",
    "J_mean",     "J_std",     "R_per_step", "R_per_episode",
    "feasible",   "valid",     "status",     "wall_s"};

// an exclusive flock on "<path>.lock" for the life of the object. File systems without
// locks (some NFS mounts) are tolerated: the jobs give the archive one writer anyway.
class ArchiveLock {
 public:
  explicit ArchiveLock(const std::filesystem::path& path) {
    std::filesystem::create_directories(path.parent_path().empty() ? "." : path.parent_path());
    const std::string lock = path.string() + ".lock";
    fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(lock + ": cannot open: " + std::strerror(errno));
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      if (errno == ENOLCK || errno == EOPNOTSUPP) break;
      const int error = errno;
      ::close(fd_);
      throw Error(lock + ": cannot lock: " + std::strerror(error));
    }
  }
  ~ArchiveLock() { ::close(fd_); }
  ArchiveLock(const ArchiveLock&) = delete;
  ArchiveLock& operator=(const ArchiveLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

void WriteArchive(const std::filesystem::path& path, const std::vector<ArchiveRow>& rows) {
  // extra columns: the union over rows, in name order.
  std::set<std::string> extras;
  for (const ArchiveRow& row : rows) {
    for (const auto& [name, value] : row.extra) {
      if (kFixedColumns.count(name) > 0) {
        throw Error(path.string() + ": extra archive column '" + name +
                    "' collides with a fixed column");
      }
      extras.insert(name);
    }
  }
  std::vector<int64_t> generation, parent_generation;
  std::vector<std::string> design_id, parent_id, status;
  std::vector<double> j_mean, j_std, r_step, r_episode, wall_s;
  std::vector<bool> feasible, valid;
  for (const ArchiveRow& row : rows) {
    generation.push_back(row.generation);
    design_id.push_back(row.design_id);
    parent_id.push_back(row.parent_id);
    parent_generation.push_back(row.parent_generation);
    j_mean.push_back(row.J_mean);
    j_std.push_back(row.J_std);
    r_step.push_back(row.R_per_step);
    r_episode.push_back(row.R_per_episode);
    feasible.push_back(row.feasible);
    valid.push_back(row.valid);
    status.push_back(row.status);
    wall_s.push_back(row.wall_s);
  }
  h5::Table table;
  table.AddInts("generation", generation)
      .AddStrings("design_id", design_id)
      .AddStrings("parent_id", parent_id)
      .AddInts("parent_generation", parent_generation)
      .AddDoubles("J_mean", j_mean)
      .AddDoubles("J_std", j_std)
      .AddDoubles("R_per_step", r_step)
      .AddDoubles("R_per_episode", r_episode)
      .AddBools("feasible", feasible)
      .AddBools("valid", valid)
      .AddStrings("status", status)
      .AddDoubles("wall_s", wall_s);
  for (const std::string& name : extras) {
    std::vector<double> v;
    for (const ArchiveRow& row : rows) {
      const auto it = row.extra.find(name);
      v.push_back(it == row.extra.end() ? kNaN : it->second);
    }
    table.AddDoubles(name, std::move(v));
  }
  h5::File::Publish(path, kArchiveFormat, [&](h5::Group& root) {
    root.SetInt("rows", static_cast<int64_t>(rows.size()));
    h5::WriteTable(root, "/designs", table, {.title = "evaluated designs"});
    DescribeValues(root, "archive.h5");
  });
  std::filesystem::path csv = path;
  WriteTableCsv(csv.replace_extension(".csv"), table);
}

std::vector<ArchiveRow> ReadArchive(const std::filesystem::path& path) {
  const h5::File file = h5::File::Open(path, kArchiveFormat);
  const h5::Table table = h5::ReadTable(file, "/designs");
  std::vector<ArchiveRow> rows(table.rows());
  for (size_t r = 0; r < rows.size(); ++r) {
    ArchiveRow& row = rows[r];
    row.generation = table.Ints("generation")[r];
    row.design_id = table.Strings("design_id")[r];
    row.parent_id = table.Strings("parent_id")[r];
    row.J_mean = table.Doubles("J_mean")[r];
    row.J_std = table.Doubles("J_std")[r];
    row.R_per_step = table.Doubles("R_per_step")[r];
    row.R_per_episode = table.Doubles("R_per_episode")[r];
    row.feasible = table.Bools("feasible")[r];
    row.valid = table.Bools("valid")[r];
    row.status = table.Strings("status")[r];
    row.wall_s = table.Doubles("wall_s")[r];
  }
  // parent_generation: an integer column; an extra real one in archives written before.
  if (table.Has("parent_generation")) {
    const h5::Column& c =
        *std::find_if(table.columns().begin(), table.columns().end(),
                      [](const h5::Column& c) { return c.name == "parent_generation"; });
    for (size_t r = 0; r < rows.size(); ++r) {
      rows[r].parent_generation = std::holds_alternative<std::vector<int64_t>>(c.values)
                                      ? table.Ints(c.name)[r]
                                      : static_cast<int64_t>(std::isnan(table.Doubles(c.name)[r])
                                                                 ? -1
                                                                 : table.Doubles(c.name)[r]);
    }
  }
  // every other column is an extra; NaN means the row has no value there.
  for (const h5::Column& c : table.columns()) {
    if (kFixedColumns.count(c.name) > 0) continue;
    const std::vector<double>& v = table.Doubles(c.name);
    for (size_t r = 0; r < rows.size(); ++r) {
      if (!std::isnan(v[r])) rows[r].extra[c.name] = v[r];
    }
  }
  return rows;
}

void AppendArchive(const std::filesystem::path& path, const std::vector<ArchiveRow>& rows) {
  const ArchiveLock lock(path);
  std::vector<ArchiveRow> all;
  if (std::filesystem::exists(path)) all = ReadArchive(path);
  for (const ArchiveRow& row : rows) {
    auto same = [&](const ArchiveRow& old) {
      return old.generation == row.generation && old.design_id == row.design_id;
    };
    const auto it = std::find_if(all.begin(), all.end(), same);
    if (it != all.end()) {
      *it = row;
    } else {
      all.push_back(row);
    }
  }
  WriteArchive(path, all);
}

}  // namespace lemca::io

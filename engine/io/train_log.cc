// train.h5: the /iterations table, one row per training iteration of any seed, and the
// /evaluations table, one row per evaluation; their CSV copies train.csv and train_eval.csv.
#include <cmath>

#include "engine/core/check.h"
#include "engine/io/artifacts.h"
#include "engine/io/csv.h"
#include "engine/io/field_docs.h"
#include "engine/io/table.h"

namespace lemca::io {
namespace {

// the real-valued columns in table order, with their row members.
struct RealColumn {
  const char* name;
  double TrainRow::*member;
};
constexpr RealColumn kRealColumns[] = {
    {"wall_s", &TrainRow::wall_s},
    {"cpu_s", &TrainRow::cpu_s},
    {"J_eval", &TrainRow::J_eval},
    {"R_per_step", &TrainRow::R_per_step},
    {"policy_loss", &TrainRow::policy_loss},
    {"value_loss", &TrainRow::value_loss},
    {"monitor_loss", &TrainRow::monitor_loss},
    {"entropy", &TrainRow::entropy},
    {"approx_kl", &TrainRow::approx_kl},
    {"clip_frac", &TrainRow::clip_frac},
    {"monitor_acc", &TrainRow::monitor_acc},
    {"monitor_recall", &TrainRow::monitor_recall},
    {"monitor_precision", &TrainRow::monitor_precision},
    {"R_eval", &TrainRow::R_eval},
    {"occ_drift", &TrainRow::occ_drift},
};
// columns added after the first format: absent in older files, read as NaN.
bool Optional(std::string_view name) {
  return name == "monitor_recall" || name == "monitor_precision" || name == "R_eval" ||
         name == "occ_drift" || name == "cpu_s";
}

struct IntColumn {
  const char* name;
  int64_t TrainRow::*member;
};
constexpr IntColumn kIntColumns[] = {{"seed", &TrainRow::seed},
                                     {"stage", &TrainRow::stage},
                                     {"iter", &TrainRow::iter},
                                     {"env_steps", &TrainRow::env_steps}};

// the columns an evaluation fills, in /evaluations order after the integer columns.
constexpr RealColumn kEvalColumns[] = {{"wall_s", &TrainRow::wall_s},
                                       {"cpu_s", &TrainRow::cpu_s},
                                       {"J_eval", &TrainRow::J_eval},
                                       {"R_eval", &TrainRow::R_eval},
                                       {"occ_drift", &TrainRow::occ_drift}};

// the table of `rows`: the integer columns, then `reals`, then (with `occupancy`) occ_<mode>.
template <size_t N>
h5::Table RowsTable(const TrainLog& log, const std::vector<const TrainRow*>& rows,
                    const RealColumn (&reals)[N], bool occupancy) {
  h5::Table table;
  for (const IntColumn& c : kIntColumns) {
    std::vector<int64_t> v;
    for (const TrainRow* row : rows) v.push_back(row->*c.member);
    table.AddInts(c.name, std::move(v));
  }
  for (const RealColumn& c : reals) {
    std::vector<double> v;
    for (const TrainRow* row : rows) v.push_back(row->*c.member);
    table.AddDoubles(c.name, std::move(v));
  }
  // an empty occupancy row reads as NaN in every mode column.
  for (size_t m = 0; occupancy && m < log.mode_names.size(); ++m) {
    std::vector<double> v;
    for (const TrainRow* row : rows) v.push_back(row->occupancy.empty() ? kNaN : row->occupancy[m]);
    table.AddDoubles("occ_" + log.mode_names[m], std::move(v));
  }
  return table;
}

// `path` with its extension replaced by `suffix`: train.h5 -> train.csv, train_eval.csv.
std::filesystem::path Beside(const std::filesystem::path& path, const std::string& suffix) {
  return path.parent_path() / (path.stem().string() + suffix);
}

}  // namespace

void WriteTrainLog(const std::filesystem::path& path, const TrainLog& log) {
  const size_t num_modes = log.mode_names.size();
  for (size_t r = 0; r < log.rows.size(); ++r) {
    const size_t n = log.rows[r].occupancy.size();
    if (n != 0 && n != num_modes) {
      throw Error(path.string() + ": train row " + std::to_string(r) + " has " + std::to_string(n) +
                  " occupancy values for " + std::to_string(num_modes) + " modes");
    }
  }
  std::vector<const TrainRow*> all, evaluated;
  for (const TrainRow& row : log.rows) {
    all.push_back(&row);
    if (!std::isnan(row.J_eval)) evaluated.push_back(&row);
  }
  const h5::Table iterations = RowsTable(log, all, kRealColumns, true);
  const h5::Table evaluations = RowsTable(log, evaluated, kEvalColumns, false);
  h5::File::Publish(path, kTrainFormat, [&](h5::Group& root) {
    root.SetString("config_yaml", log.config_yaml);
    root.SetString("design_fingerprint", log.design_fingerprint);
    root.SetStrings("mode_names", log.mode_names);
    h5::WriteTable(root, "/iterations", iterations,
                   {.chunk_rows = 256, .title = "training iterations"});
    h5::WriteTable(root, "/evaluations", evaluations,
                   {.chunk_rows = 256, .title = "evaluations during training"});
    DescribeValues(root, "train.h5");
  });
  WriteTableCsv(Beside(path, ".csv"), iterations);
  WriteTableCsv(Beside(path, "_eval.csv"), evaluations);
}

TrainLog ReadTrainLog(const std::filesystem::path& path) {
  const h5::File file = h5::File::Open(path, kTrainFormat);
  TrainLog log;
  log.config_yaml = file.GetString("config_yaml");
  log.design_fingerprint = file.GetString("design_fingerprint");
  log.mode_names = file.GetStrings("mode_names");
  const h5::Table table = h5::ReadTable(file, "/iterations");
  log.rows.resize(table.rows());
  for (const IntColumn& c : kIntColumns) {
    const std::vector<int64_t>& v = table.Ints(c.name);
    for (size_t r = 0; r < v.size(); ++r) log.rows[r].*c.member = v[r];
  }
  for (const RealColumn& c : kRealColumns) {
    if (Optional(c.name) && !table.Has(c.name)) continue;
    const std::vector<double>& v = table.Doubles(c.name);
    for (size_t r = 0; r < v.size(); ++r) log.rows[r].*c.member = v[r];
  }
  for (const std::string& mode : log.mode_names) {
    const std::vector<double>& v = table.Doubles("occ_" + mode);
    for (size_t r = 0; r < v.size(); ++r) log.rows[r].occupancy.push_back(v[r]);
  }
  return log;
}

}  // namespace lemca::io

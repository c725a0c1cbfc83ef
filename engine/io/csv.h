// Text copies of the tables (archive.csv beside archive.h5, train.csv beside train.h5): one
// header line of column names, one line per row, so `pandas.read_csv` and a spreadsheet read
// them with no decode step. Reals in the shortest text that reads back to the same double,
// NaN as an empty cell (pandas: NaN), booleans as True/False, strings quoted when they hold a
// comma, a quote or a line break (RFC 4180).
#pragma once

#include <filesystem>
#include <string>

#include "engine/io/table.h"

namespace lemca::io {

// the table as CSV text.
std::string TableCsv(const h5::Table& table);

// publishes TableCsv(table) at `path` atomically (temp file, fsync, rename).
void WriteTableCsv(const std::filesystem::path& path, const h5::Table& table);

}  // namespace lemca::io

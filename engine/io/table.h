// Column-oriented tables stored as H5TB / PyTables-style compound datasets: one row per
// record, one named field per column, attribute CLASS="TABLE". h5py reads them as a numpy
// structured array, so `pandas.DataFrame(f["/x"][:])` gives one column per field.
// Field types: double -> f8, int64 -> i8, bool -> enum int8 {FALSE, TRUE} (numpy bool),
// string -> fixed-length null-padded UTF-8, as wide as the longest value (numpy bytes "S<n>").
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/io/h5.h"

namespace lemca::io::h5 {

struct Column {
  std::string name;
  std::variant<std::vector<double>, std::vector<int64_t>, std::vector<bool>,
               std::vector<std::string>>
      values;

  size_t size() const;
  const char* type_name() const;  // "double", "int64", "bool" or "string"
};

class Table {
 public:
  Table& AddDoubles(std::string name, std::vector<double> values);
  Table& AddInts(std::string name, std::vector<int64_t> values);
  Table& AddBools(std::string name, std::vector<bool> values);
  Table& AddStrings(std::string name, std::vector<std::string> values);

  size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  const std::vector<Column>& columns() const { return columns_; }
  bool Has(std::string_view name) const;
  std::vector<std::string> names() const;

  // the values of a column; a missing column or another type is a lemca::Error naming
  // `source()` (the file and table path it was read from).
  const std::vector<double>& Doubles(std::string_view name) const;
  const std::vector<int64_t>& Ints(std::string_view name) const;
  const std::vector<bool>& Bools(std::string_view name) const;
  const std::vector<std::string>& Strings(std::string_view name) const;

  const std::string& source() const { return source_; }
  void set_source(std::string source) { source_ = std::move(source); }

  // checks that there is at least one column, names are unique and lengths agree.
  void Validate(std::string_view where) const;

 private:
  const Column& Find(std::string_view name, const char* type) const;
  Table& Add(Column column);

  std::vector<Column> columns_;
  std::string source_;
};

struct TableOptions {
  bool compress = false;   // deflate level 6 (H5TB's)
  int64_t chunk_rows = 0;  // 0: about 64 KiB per chunk
  std::string title;       // the TITLE attribute
};

// Writes `table` as a new extendible table dataset at `path` (parents created).
void WriteTable(Group& at, std::string_view path, const Table& table,
                const TableOptions& options = {});

// Appends the rows of `rows` to an existing table; its columns must match the table's in name
// and type (in any order), and strings must fit the existing widths.
void AppendTable(Group& at, std::string_view path, const Table& rows);

// Reads a whole table; float fields read as double, integer fields as int64.
Table ReadTable(const Group& at, std::string_view path);

}  // namespace lemca::io::h5

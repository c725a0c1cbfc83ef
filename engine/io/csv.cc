// CSV copies of the tables.
#include "engine/io/csv.h"

#include <charconv>
#include <cmath>

#include "engine/core/atomic_file.h"

namespace lemca::io {
namespace {

std::string Real(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, end);
}

std::string Quoted(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

std::string Cell(const h5::Column& c, size_t r) {
  return std::visit(
      [r](const auto& v) -> std::string {
        using T = typename std::decay_t<decltype(v)>::value_type;
        if constexpr (std::is_same_v<T, double>) {
          return Real(v[r]);
        } else if constexpr (std::is_same_v<T, int64_t>) {
          return std::to_string(v[r]);
        } else if constexpr (std::is_same_v<T, bool>) {
          return v[r] ? "True" : "False";
        } else {
          return Quoted(v[r]);
        }
      },
      c.values);
}

}  // namespace

std::string TableCsv(const h5::Table& table) {
  std::string text;
  const std::vector<h5::Column>& columns = table.columns();
  for (size_t i = 0; i < columns.size(); ++i) text += (i ? "," : "") + Quoted(columns[i].name);
  text += "\n";
  for (size_t r = 0; r < table.rows(); ++r) {
    for (size_t i = 0; i < columns.size(); ++i) text += (i ? "," : "") + Cell(columns[i], r);
    text += "\n";
  }
  return text;
}

void WriteTableCsv(const std::filesystem::path& path, const h5::Table& table) {
  WriteFileAtomic(path, TableCsv(table));
}

}  // namespace lemca::io

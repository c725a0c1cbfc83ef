#include "engine/io/table.h"

#include <H5TBpublic.h>

#include <algorithm>
#include <cstring>
#include <set>

#include "engine/core/check.h"
#include "engine/io/h5_error.h"

namespace lemca::io::h5 {
namespace {

using internal::Check;

enum class Kind { kDouble, kInt, kBool, kString };

Kind KindOf(const Column& c) { return static_cast<Kind>(c.values.index()); }

// the packed row layout of a set of columns: field offsets, sizes and memory types.
struct Layout {
  std::vector<size_t> offsets;
  std::vector<size_t> sizes;
  std::vector<Handle> types;
  size_t row_size = 0;
};

Handle FixedString(size_t width) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), width);
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

size_t LongestString(const Column& c) {
  size_t n = 1;
  for (const std::string& s : std::get<std::vector<std::string>>(c.values)) {
    n = std::max(n, s.size());
  }
  return n;
}

// widths[i] is the string width of column i (ignored for other kinds).
Layout MakeLayout(const std::vector<Column>& columns, const std::vector<size_t>& widths) {
  Layout layout;
  for (size_t i = 0; i < columns.size(); ++i) {
    Handle type;
    switch (KindOf(columns[i])) {
      case Kind::kDouble:
        type = Handle(H5Tcopy(H5T_NATIVE_DOUBLE));
        break;
      case Kind::kInt:
        type = Handle(H5Tcopy(H5T_NATIVE_INT64));
        break;
      case Kind::kBool:
        type = Handle(H5Tcopy(internal::BoolEnumType()));
        break;
      case Kind::kString:
        type = FixedString(widths[i]);
        break;
    }
    const size_t size = H5Tget_size(type.get());
    layout.offsets.push_back(layout.row_size);
    layout.sizes.push_back(size);
    layout.types.push_back(std::move(type));
    layout.row_size += size;
  }
  return layout;
}

Handle CompoundType(const std::vector<Column>& columns, const Layout& layout) {
  Handle t(H5Tcreate(H5T_COMPOUND, layout.row_size));
  for (size_t i = 0; i < columns.size(); ++i) {
    H5Tinsert(t.get(), columns[i].name.c_str(), layout.offsets[i], layout.types[i].get());
  }
  return t;
}

// packs the rows of the columns into one buffer of layout.row_size bytes per row.
std::vector<char> Pack(const std::vector<Column>& columns, const Layout& layout, size_t rows) {
  std::vector<char> buf(std::max<size_t>(1, rows * layout.row_size), 0);
  for (size_t c = 0; c < columns.size(); ++c) {
    char* base = buf.data() + layout.offsets[c];
    std::visit(
        [&](const auto& values) {
          using V = typename std::decay_t<decltype(values)>::value_type;
          for (size_t r = 0; r < rows; ++r) {
            char* at = base + r * layout.row_size;
            if constexpr (std::is_same_v<V, std::string>) {
              std::memcpy(at, values[r].data(), std::min(values[r].size(), layout.sizes[c]));
            } else if constexpr (std::is_same_v<V, bool>) {
              *at = values[r] ? 1 : 0;
            } else {
              const V v = values[r];
              std::memcpy(at, &v, sizeof(V));
            }
          }
        },
        columns[c].values);
  }
  return buf;
}

std::string MemberName(hid_t type, unsigned i) {
  char* raw = H5Tget_member_name(type, i);
  std::string name = raw != nullptr ? raw : "";
  H5free_memory(raw);
  return name;
}

// an enum of two members named FALSE and TRUE (h5py's and pytables' booleans).
bool IsBoolEnum(hid_t type) {
  if (H5Tget_class(type) != H5T_ENUM || H5Tget_nmembers(type) != 2) return false;
  const std::set<std::string> names = {MemberName(type, 0), MemberName(type, 1)};
  return names == std::set<std::string>{"FALSE", "TRUE"};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// columns and tables

size_t Column::size() const {
  return std::visit([](const auto& v) { return v.size(); }, values);
}

const char* Column::type_name() const {
  static const char* kNames[] = {"double", "int64", "bool", "string"};
  return kNames[values.index()];
}

Table& Table::Add(Column column) {
  columns_.push_back(std::move(column));
  return *this;
}

Table& Table::AddDoubles(std::string name, std::vector<double> values) {
  return Add({std::move(name), std::move(values)});
}
Table& Table::AddInts(std::string name, std::vector<int64_t> values) {
  return Add({std::move(name), std::move(values)});
}
Table& Table::AddBools(std::string name, std::vector<bool> values) {
  return Add({std::move(name), std::move(values)});
}
Table& Table::AddStrings(std::string name, std::vector<std::string> values) {
  return Add({std::move(name), std::move(values)});
}

bool Table::Has(std::string_view name) const {
  return std::any_of(columns_.begin(), columns_.end(),
                     [&](const Column& c) { return c.name == name; });
}

std::vector<std::string> Table::names() const {
  std::vector<std::string> out;
  for (const Column& c : columns_) out.push_back(c.name);
  return out;
}

const Column& Table::Find(std::string_view name, const char* type) const {
  const std::string where = source_.empty() ? std::string("table") : source_;
  for (const Column& c : columns_) {
    if (c.name != name) continue;
    if (std::strcmp(c.type_name(), type) != 0) {
      throw Error(where + ": column '" + c.name + "' is " + c.type_name() + ", not " + type);
    }
    return c;
  }
  throw Error(where + ": no column '" + std::string(name) + "'");
}

const std::vector<double>& Table::Doubles(std::string_view name) const {
  return std::get<std::vector<double>>(Find(name, "double").values);
}
const std::vector<int64_t>& Table::Ints(std::string_view name) const {
  return std::get<std::vector<int64_t>>(Find(name, "int64").values);
}
const std::vector<bool>& Table::Bools(std::string_view name) const {
  return std::get<std::vector<bool>>(Find(name, "bool").values);
}
const std::vector<std::string>& Table::Strings(std::string_view name) const {
  return std::get<std::vector<std::string>>(Find(name, "string").values);
}

void Table::Validate(std::string_view where) const {
  const std::string w(where);
  if (columns_.empty()) throw Error(w + ": a table needs at least one column");
  std::set<std::string> seen;
  for (const Column& c : columns_) {
    if (c.name.empty()) throw Error(w + ": a column has an empty name");
    if (!seen.insert(c.name).second) throw Error(w + ": duplicate column '" + c.name + "'");
    if (c.size() != rows()) {
      throw Error(w + ": column '" + c.name + "' has " + std::to_string(c.size()) +
                  " rows, column '" + columns_.front().name + "' has " + std::to_string(rows()));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// writing

void WriteTable(Group& at, std::string_view path, const Table& table, const TableOptions& options) {
  internal::Quiet();
  const std::string full = at.Resolve(path);
  const std::string where = at.file() + ": " + full;
  table.Validate(where);
  if (at.Has(full)) throw Error(where + ": already exists");

  // widths, layout and the packed rows.
  const std::vector<Column>& columns = table.columns();
  std::vector<size_t> widths;
  for (const Column& c : columns)
    widths.push_back(KindOf(c) == Kind::kString ? LongestString(c) : 0);
  const Layout layout = MakeLayout(columns, widths);
  const std::vector<char> buf = Pack(columns, layout, table.rows());

  // h5tb creates the dataset and the pytables attributes below the parent group.
  const size_t slash = full.rfind('/');
  Group parent = at.CreateGroup(slash == 0 ? std::string("/") : full.substr(0, slash));
  const std::string leaf = full.substr(slash + 1);
  std::vector<const char*> names;
  std::vector<hid_t> types;
  for (size_t i = 0; i < columns.size(); ++i) {
    names.push_back(columns[i].name.c_str());
    types.push_back(layout.types[i].get());
  }
  const hsize_t chunk =
      options.chunk_rows > 0
          ? static_cast<hsize_t>(options.chunk_rows)
          : static_cast<hsize_t>(std::max<size_t>(1, (64 << 10) / layout.row_size));
  Check(H5TBmake_table(options.title.c_str(), parent.id(), leaf.c_str(), columns.size(),
                       table.rows(), layout.row_size, names.data(), layout.offsets.data(),
                       types.data(), chunk, nullptr, options.compress ? 1 : 0, buf.data()),
        where, "cannot create table");
}

void AppendTable(Group& at, std::string_view path, const Table& rows) {
  internal::Quiet();
  Dataset ds = at.OpenDataset(path);
  const std::string where = ds.Where();
  rows.Validate(where);
  Handle file_type(
      internal::CheckRead(H5Dget_type(ds.id()), ds.file(), "cannot read " + ds.path()));
  if (H5Tget_class(file_type.get()) != H5T_COMPOUND) throw Error(where + ": is not a table");

  // the columns must match the table's fields by name and type; strings must fit.
  const int nfields = H5Tget_nmembers(file_type.get());
  if (static_cast<size_t>(nfields) != rows.columns().size()) {
    throw Error(where + ": appending " + std::to_string(rows.columns().size()) +
                " columns to a table of " + std::to_string(nfields));
  }
  std::vector<size_t> widths;
  for (const Column& c : rows.columns()) {
    const int index = H5Tget_member_index(file_type.get(), c.name.c_str());
    if (index < 0) throw Error(where + ": the table has no column '" + c.name + "'");
    Handle member(H5Tget_member_type(file_type.get(), static_cast<unsigned>(index)));
    const H5T_class_t cls = H5Tget_class(member.get());
    const Kind kind = KindOf(c);
    const bool ok =
        (kind == Kind::kDouble && cls == H5T_FLOAT) || (kind == Kind::kInt && cls == H5T_INTEGER) ||
        (kind == Kind::kBool && IsBoolEnum(member.get())) ||
        (kind == Kind::kString && cls == H5T_STRING && H5Tis_variable_str(member.get()) <= 0);
    if (!ok) throw Error(where + ": column '" + c.name + "' does not hold " + c.type_name());
    widths.push_back(kind == Kind::kString ? H5Tget_size(member.get()) : 0);
    if (kind == Kind::kString && LongestString(c) > widths.back()) {
      throw Error(where + ": a value of column '" + c.name + "' is longer than its width of " +
                  std::to_string(widths.back()) + " bytes");
    }
  }
  const Layout layout = MakeLayout(rows.columns(), widths);
  Handle mem_type = CompoundType(rows.columns(), layout);
  const std::vector<char> buf = Pack(rows.columns(), layout, rows.rows());

  // extend along the rows and write the new ones into the tail.
  const hsize_t old_rows = static_cast<hsize_t>(ds.shape().at(0));
  const hsize_t add = rows.rows();
  if (add == 0) return;
  const hsize_t new_rows = old_rows + add;
  Check(H5Dset_extent(ds.id(), &new_rows), where, "cannot extend the table");
  Handle file_space(H5Dget_space(ds.id()));
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &old_rows, nullptr, &add, nullptr);
  Handle mem_space(H5Screate_simple(1, &add, nullptr));
  Handle dxpl(H5Pcreate(H5P_DATASET_XFER));
  const size_t row_bytes = std::max(layout.row_size, H5Tget_size(file_type.get()));
  H5Pset_buffer(dxpl.get(), std::max<size_t>(4096, (add + 1) * row_bytes), nullptr, nullptr);
  Check(
      H5Dwrite(ds.id(), mem_type.get(), mem_space.get(), file_space.get(), dxpl.get(), buf.data()),
      where, "cannot append to the table");
}

// ---------------------------------------------------------------------------------------------
// reading

Table ReadTable(const Group& at, std::string_view path) {
  internal::Quiet();
  Dataset ds = at.OpenDataset(path);
  const std::string where = ds.Where();
  Handle file_type(
      internal::CheckRead(H5Dget_type(ds.id()), ds.file(), "cannot read " + ds.path()));
  const Dims shape = ds.shape();
  if (H5Tget_class(file_type.get()) != H5T_COMPOUND || shape.size() != 1) {
    throw Error(where + ": is not a table");
  }
  const size_t rows = static_cast<size_t>(shape[0]);
  Table table;
  table.set_source(where);

  // one partial read per field: a memory compound holding just that field, by name. the
  // conversion buffers are sized to the table (hdf5 otherwise clears 2 MiB per read).
  const int nfields = H5Tget_nmembers(file_type.get());
  Handle dxpl(H5Pcreate(H5P_DATASET_XFER));
  const size_t row_bytes = H5Tget_size(file_type.get());
  H5Pset_buffer(dxpl.get(), std::max<size_t>(4096, (rows + 1) * row_bytes), nullptr, nullptr);
  for (int i = 0; i < nfields; ++i) {
    const std::string name = MemberName(file_type.get(), static_cast<unsigned>(i));
    Handle member(H5Tget_member_type(file_type.get(), static_cast<unsigned>(i)));
    const H5T_class_t cls = H5Tget_class(member.get());
    auto read_field = [&](hid_t field_type, void* out) {
      const size_t size = H5Tget_size(field_type);
      Handle mem(H5Tcreate(H5T_COMPOUND, size));
      H5Tinsert(mem.get(), name.c_str(), 0, field_type);
      if (rows > 0 && H5Dread(ds.id(), mem.get(), H5S_ALL, H5S_ALL, dxpl.get(), out) < 0) {
        internal::FailCorrupt(at.file(), "cannot read " + where + " column '" + name +
                                             "': " + internal::TakeHdf5Message());
      }
    };
    if (cls == H5T_FLOAT) {
      std::vector<double> v(rows);
      read_field(H5T_NATIVE_DOUBLE, v.data());
      table.AddDoubles(name, std::move(v));
    } else if (cls == H5T_INTEGER) {
      std::vector<int64_t> v(rows);
      read_field(H5T_NATIVE_INT64, v.data());
      table.AddInts(name, std::move(v));
    } else if (IsBoolEnum(member.get())) {
      std::vector<int8_t> v(rows);
      read_field(internal::BoolEnumType(), v.data());
      table.AddBools(name, std::vector<bool>(v.begin(), v.end()));
    } else if (cls == H5T_STRING && H5Tis_variable_str(member.get()) > 0) {
      std::vector<char*> v(rows, nullptr);
      read_field(internal::VlenStringType(), v.data());
      std::vector<std::string> s;
      for (char* p : v) {
        s.emplace_back(p != nullptr ? p : "");
        H5free_memory(p);
      }
      table.AddStrings(name, std::move(s));
    } else if (cls == H5T_STRING) {
      const size_t width = H5Tget_size(member.get());
      Handle mem_string = FixedString(width);
      std::vector<char> v(std::max<size_t>(1, rows * width));
      read_field(mem_string.get(), v.data());
      std::vector<std::string> s;
      for (size_t r = 0; r < rows; ++r)
        s.emplace_back(v.data() + r * width, strnlen(v.data() + r * width, width));
      table.AddStrings(name, std::move(s));
    } else {
      throw Error(where + ": column '" + name + "' has an unsupported type");
    }
  }
  return table;
}

}  // namespace lemca::io::h5

// attributes of groups and datasets: int64 / double scalars and arrays, variable-length
// UTF-8 strings (fixed-length strings written by other tools read back too).
#include <cstring>

#include "engine/core/check.h"
#include "engine/io/h5.h"
#include "engine/io/h5_error.h"

namespace lemca::io::h5 {
namespace {

using internal::Check;

struct AttrInfo {
  H5T_class_t cls;
  bool scalar;  // a scalar dataspace, or a simple one holding exactly one element
  bool simple;  // a simple (array) dataspace
  hssize_t count;
};

// creates (replacing an old one) an attribute of a type and shape and writes its values.
void WriteAttr(const Object& object, std::string_view name, hid_t type, hid_t mem_type,
               const hsize_t* length, const void* values) {
  internal::Quiet();
  const std::string key(name);
  const std::string where = object.Where() + ": attribute '" + key + "'";
  if (H5Aexists(object.id(), key.c_str()) > 0) {
    Check(H5Adelete(object.id(), key.c_str()), where, "cannot replace");
  }
  Handle space(length == nullptr
                   ? H5Screate(H5S_SCALAR)
                   : (*length == 0 ? H5Screate(H5S_NULL) : H5Screate_simple(1, length, nullptr)));
  Handle attr(
      Check(H5Acreate2(object.id(), key.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            where, "cannot create"));
  if (length == nullptr || *length > 0) {
    Check(H5Awrite(attr.get(), mem_type, values), where, "cannot write");
  }
}

Handle OpenAttr(const Object& object, std::string_view name) {
  internal::Quiet();
  const std::string key(name);
  const std::string what = "cannot read attribute '" + key + "' of " + object.path();
  if (internal::CheckRead(H5Aexists(object.id(), key.c_str()), object.file(), what) == 0) {
    throw Error(object.Where() + ": missing attribute '" + key + "'");
  }
  return Handle(
      internal::CheckRead(H5Aopen(object.id(), key.c_str(), H5P_DEFAULT), object.file(), what));
}

AttrInfo Info(const Handle& attr) {
  Handle type(H5Aget_type(attr.get()));
  Handle space(H5Aget_space(attr.get()));
  AttrInfo info{};
  info.cls = H5Tget_class(type.get());
  const H5S_class_t space_class = H5Sget_simple_extent_type(space.get());
  info.count = space_class == H5S_NULL ? 0 : H5Sget_simple_extent_npoints(space.get());
  info.simple = space_class == H5S_SIMPLE || space_class == H5S_NULL;
  info.scalar = space_class == H5S_SCALAR || (space_class == H5S_SIMPLE && info.count == 1);
  return info;
}

[[noreturn]] void WrongType(const Object& object, std::string_view name, std::string_view want) {
  throw Error(object.Where() + ": attribute '" + std::string(name) + "' is not " +
              std::string(want));
}

// reads the strings of a string attribute of any length kind.
std::vector<std::string> ReadStrings(const Object& object, std::string_view name,
                                     const Handle& attr, hssize_t count) {
  const std::string where = object.Where() + ": attribute '" + std::string(name) + "'";
  std::vector<std::string> out;
  if (count == 0) return out;
  Handle type(H5Aget_type(attr.get()));
  if (H5Tis_variable_str(type.get()) > 0) {
    std::vector<char*> ptrs(static_cast<size_t>(count), nullptr);
    Handle mem(H5Tcopy(internal::VlenStringType()));
    if (H5Aread(attr.get(), mem.get(), ptrs.data()) < 0) {
      internal::FailCorrupt(object.file(), "cannot read " + where);
    }
    for (char* p : ptrs) out.emplace_back(p != nullptr ? p : "");
    Handle space(H5Aget_space(attr.get()));
    H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, ptrs.data());
    return out;
  }
  // fixed length: null-terminated, null-padded or space-padded.
  const size_t size = H5Tget_size(type.get());
  std::vector<char> buf(size * static_cast<size_t>(count));
  Handle mem(H5Tcopy(type.get()));
  if (H5Aread(attr.get(), mem.get(), buf.data()) < 0) {
    internal::FailCorrupt(object.file(), "cannot read " + where);
  }
  const bool space_pad = H5Tget_strpad(type.get()) == H5T_STR_SPACEPAD;
  for (hssize_t i = 0; i < count; ++i) {
    const char* p = buf.data() + static_cast<size_t>(i) * size;
    size_t n = strnlen(p, size);
    while (space_pad && n > 0 && p[n - 1] == ' ') --n;
    out.emplace_back(p, n);
  }
  return out;
}

}  // namespace

void Object::SetDouble(std::string_view name, double value) {
  WriteAttr(*this, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, nullptr, &value);
}

void Object::SetInt(std::string_view name, int64_t value) {
  WriteAttr(*this, name, H5T_STD_I64LE, H5T_NATIVE_INT64, nullptr, &value);
}

void Object::SetUint(std::string_view name, uint64_t value) {
  WriteAttr(*this, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, nullptr, &value);
}

void Object::SetString(std::string_view name, std::string_view value) {
  if (value.find('\0') != std::string_view::npos) {
    throw Error(Where() + ": attribute '" + std::string(name) + "' contains a NUL byte");
  }
  const std::string copy(value);
  const char* ptr = copy.c_str();
  WriteAttr(*this, name, internal::VlenStringType(), internal::VlenStringType(), nullptr, &ptr);
}

void Object::SetDoubles(std::string_view name, const std::vector<double>& values) {
  const hsize_t n = values.size();
  WriteAttr(*this, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &n, values.data());
}

void Object::SetInts(std::string_view name, const std::vector<int64_t>& values) {
  const hsize_t n = values.size();
  WriteAttr(*this, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &n, values.data());
}

void Object::SetStrings(std::string_view name, const std::vector<std::string>& values) {
  std::vector<const char*> ptrs;
  for (const std::string& v : values) {
    if (v.find('\0') != std::string::npos) {
      throw Error(Where() + ": attribute '" + std::string(name) + "' contains a NUL byte");
    }
    ptrs.push_back(v.c_str());
  }
  const hsize_t n = ptrs.size();
  WriteAttr(*this, name, internal::VlenStringType(), internal::VlenStringType(), &n, ptrs.data());
}

bool Object::HasAttr(std::string_view name) const {
  internal::Quiet();
  const std::string key(name);
  return internal::CheckRead(H5Aexists(id(), key.c_str()), file_,
                             "cannot read attribute '" + key + "' of " + path_) > 0;
}

std::vector<std::string> Object::AttrNames() const {
  internal::Quiet();
  std::vector<std::string> names;
  hsize_t index = 0;
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  internal::CheckRead(H5Aiterate2(id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names), file_,
                      "cannot list the attributes of " + path_);
  return names;
}

AttrType Object::TypeOfAttr(std::string_view name) const {
  const AttrInfo info = Info(OpenAttr(*this, name));
  const bool array = info.simple;
  switch (info.cls) {
    case H5T_FLOAT:
      return array ? AttrType::kDoubles : AttrType::kDouble;
    case H5T_INTEGER:
      return array ? AttrType::kInts : AttrType::kInt;
    case H5T_STRING:
      return array ? AttrType::kStrings : AttrType::kString;
    default:
      return AttrType::kOther;
  }
}

double Object::GetDouble(std::string_view name) const {
  Handle attr = OpenAttr(*this, name);
  const AttrInfo info = Info(attr);
  if (!info.scalar || (info.cls != H5T_FLOAT && info.cls != H5T_INTEGER)) {
    WrongType(*this, name, "a number");
  }
  double value = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    internal::FailCorrupt(file(), "cannot read " + Where() + "@" + std::string(name));
  }
  return value;
}

int64_t Object::GetInt(std::string_view name) const {
  Handle attr = OpenAttr(*this, name);
  const AttrInfo info = Info(attr);
  if (!info.scalar || info.cls != H5T_INTEGER) WrongType(*this, name, "an integer");
  int64_t value = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, &value) < 0) {
    internal::FailCorrupt(file(), "cannot read " + Where() + "@" + std::string(name));
  }
  return value;
}

std::string Object::GetString(std::string_view name) const {
  Handle attr = OpenAttr(*this, name);
  const AttrInfo info = Info(attr);
  if (!info.scalar || info.cls != H5T_STRING) WrongType(*this, name, "a string");
  return ReadStrings(*this, name, attr, 1).front();
}

std::vector<double> Object::GetDoubles(std::string_view name) const {
  Handle attr = OpenAttr(*this, name);
  const AttrInfo info = Info(attr);
  if (info.cls != H5T_FLOAT && info.cls != H5T_INTEGER) WrongType(*this, name, "numbers");
  std::vector<double> values(static_cast<size_t>(info.count));
  if (!values.empty() && H5Aread(attr.get(), H5T_NATIVE_DOUBLE, values.data()) < 0) {
    internal::FailCorrupt(file(), "cannot read " + Where() + "@" + std::string(name));
  }
  return values;
}

std::vector<int64_t> Object::GetInts(std::string_view name) const {
  Handle attr = OpenAttr(*this, name);
  const AttrInfo info = Info(attr);
  if (info.cls != H5T_INTEGER) WrongType(*this, name, "integers");
  std::vector<int64_t> values(static_cast<size_t>(info.count));
  if (!values.empty() && H5Aread(attr.get(), H5T_NATIVE_INT64, values.data()) < 0) {
    internal::FailCorrupt(file(), "cannot read " + Where() + "@" + std::string(name));
  }
  return values;
}

std::vector<std::string> Object::GetStrings(std::string_view name) const {
  Handle attr = OpenAttr(*this, name);
  const AttrInfo info = Info(attr);
  if (info.cls != H5T_STRING) WrongType(*this, name, "strings");
  return ReadStrings(*this, name, attr, info.count);
}

}  // namespace lemca::io::h5

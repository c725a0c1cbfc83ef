// files, groups and datasets; attributes live in h5_attr.cc.
#include "engine/io/h5.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/clock.h"
#include "engine/io/h5_error.h"

namespace lemca::io::h5 {
namespace {

using internal::Check;
using internal::Fail;

// the memory and file types of each element type.
template <typename T>
struct TypeOf;
template <>
struct TypeOf<float> {
  static hid_t mem() { return H5T_NATIVE_FLOAT; }
  static hid_t file() { return H5T_IEEE_F32LE; }
  static constexpr H5T_class_t kClass = H5T_FLOAT;
};
template <>
struct TypeOf<double> {
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
  static constexpr H5T_class_t kClass = H5T_FLOAT;
};
template <>
struct TypeOf<int32_t> {
  static hid_t mem() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct TypeOf<int64_t> {
  static hid_t mem() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct TypeOf<uint8_t> {
  static hid_t mem() { return H5T_NATIVE_UINT8; }
  static hid_t file() { return H5T_STD_U8LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};

const char* ClassName(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER:
      return "integer";
    case H5T_FLOAT:
      return "float";
    case H5T_STRING:
      return "string";
    case H5T_ENUM:
      return "enum";
    case H5T_COMPOUND:
      return "compound";
    default:
      return "other";
  }
}

// a link creation property list that creates missing parent groups.
Handle IntermediateLcpl() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}

int64_t Count(const Dims& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

// datasets up to this size are stored compact (the limit of a header message is 64 KiB).
constexpr size_t kCompactBytes = 32 << 10;

// the dataset creation property list for a shape and its options.
Handle DatasetCreation(const Dims& shape, size_t element_size, const DatasetOptions& options) {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  // chunks must fit fixed dimensions: an empty fixed dataset is stored plainly.
  const bool empty = std::any_of(shape.begin(), shape.end(), [](int64_t d) { return d == 0; });
  const bool empty_inner =
      std::any_of(shape.begin() + 1, shape.end(), [](int64_t d) { return d == 0; });
  if ((!options.compress && !options.extendible) || (empty && !options.extendible) || empty_inner) {
    // small fixed datasets live inside their object header: one allocation, one read, and
    // covered by the header's checksum.
    if (static_cast<size_t>(Count(shape)) * element_size <= kCompactBytes) {
      H5Pset_layout(dcpl.get(), H5D_COMPACT);
    }
    return dcpl;
  }
  std::vector<hsize_t> chunk(shape.size());
  size_t row_bytes = element_size;
  for (size_t i = 1; i < shape.size(); ++i) {
    chunk[i] = static_cast<hsize_t>(std::max<int64_t>(1, shape[i]));
    row_bytes *= chunk[i];
  }
  int64_t rows = options.chunk_rows > 0
                     ? options.chunk_rows
                     : std::max<int64_t>(1, static_cast<int64_t>((64 << 10) / row_bytes));
  if (!options.extendible) rows = std::min<int64_t>(rows, std::max<int64_t>(1, shape[0]));
  chunk[0] = static_cast<hsize_t>(rows);
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  if (options.compress) {
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), static_cast<unsigned>(std::clamp(options.level, 1, 9)));
  }
  return dcpl;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// handles

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    Reset();
    id_ = other.Release();
  }
  return *this;
}

hid_t Handle::Release() {
  const hid_t id = id_;
  id_ = -1;
  return id;
}

void Handle::Reset() {
  if (id_ >= 0) {
    internal::Quiet();
    if (H5Iis_valid(id_) > 0) H5Idec_ref(id_);
    id_ = -1;
  }
}

std::string Object::Where() const { return file_ + ": " + path_; }

std::string DimsString(const Dims& dims) {
  std::string s = "(";
  for (size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + (dims.size() == 1 ? ",)" : ")");
}

// ---------------------------------------------------------------------------------------------
// datasets

Dims Dataset::shape() const {
  internal::Quiet();
  Handle space(internal::CheckRead(H5Dget_space(id()), file_, "cannot read " + path_));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) Fail(Where(), "cannot read the dataspace");
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return Dims(dims.begin(), dims.end());
}

std::string Dataset::dtype() const {
  internal::Quiet();
  Handle type(internal::CheckRead(H5Dget_type(id()), file_, "cannot read " + path_));
  const size_t size = H5Tget_size(type.get());
  switch (H5Tget_class(type.get())) {
    case H5T_FLOAT:
      return "f" + std::to_string(size);
    case H5T_INTEGER:
      return (H5Tget_sign(type.get()) == H5T_SGN_NONE ? "u" : "i") + std::to_string(size);
    case H5T_ENUM:
      return H5Tget_nmembers(type.get()) == 2 && size == 1 ? "bool" : "other";
    case H5T_STRING:
      return "str";
    case H5T_COMPOUND:
      return "compound";
    default:
      return "other";
  }
}

// ---------------------------------------------------------------------------------------------
// groups

std::string Group::Resolve(std::string_view path) const {
  std::string full = path.starts_with('/') ? std::string(path)
                     : path_ == "/"        ? "/" + std::string(path)
                                           : path_ + "/" + std::string(path);
  while (full.size() > 1 && full.back() == '/') full.pop_back();
  // every component must be a plain, non-empty name.
  size_t start = 1;
  while (start <= full.size() && full.size() > 1) {
    const size_t end = std::min(full.find('/', start), full.size());
    const std::string_view part(full.data() + start, end - start);
    if (part.empty() || part == "." || part == "..") {
      throw Error(file_ + ": invalid object path '" + std::string(path) + "'");
    }
    start = end + 1;
  }
  return full;
}

bool Group::Has(std::string_view path) const {
  internal::Quiet();
  const std::string full = Resolve(path);
  if (full == "/") return true;
  // H5Lexists needs every parent to exist, so walk down.
  for (size_t pos = full.find('/', 1);; pos = full.find('/', pos + 1)) {
    const std::string prefix = full.substr(0, pos);
    const htri_t exists = H5Lexists(id(), prefix.c_str(), H5P_DEFAULT);
    if (internal::CheckRead(exists, file_, "cannot read the links to " + prefix) == 0) {
      return false;
    }
    if (pos == std::string::npos) return true;
  }
}

namespace {

// the type of an object whose link exists; failing to read its header means damage.
H5O_type_t ObjectType(hid_t loc, const std::string& file, const std::string& full) {
  H5O_info_t info;
  internal::CheckRead(H5Oget_info_by_name2(loc, full.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT),
                      file, "cannot read the object header of " + full);
  return info.type;
}

}  // namespace

bool Group::IsGroup(std::string_view path) const {
  return Has(path) && ObjectType(id(), file_, Resolve(path)) == H5O_TYPE_GROUP;
}

bool Group::IsDataset(std::string_view path) const {
  return Has(path) && ObjectType(id(), file_, Resolve(path)) == H5O_TYPE_DATASET;
}

Group Group::CreateGroup(std::string_view path) {
  internal::Quiet();
  const std::string full = Resolve(path);
  if (Has(full)) return OpenGroup(full);
  Handle lcpl = IntermediateLcpl();
  Handle g(Check(H5Gcreate2(id(), full.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                 file_ + ": " + full, "cannot create group"));
  return Group(std::move(g), file_, full);
}

namespace {

// opens the object at `full` when it has the wanted type; otherwise says why not: missing,
// of the other kind, or unreadable (damage). The fast path is one H5Oopen.
Handle OpenTyped(const Group& group, const std::string& full, H5I_type_t want) {
  const char* kind = want == H5I_GROUP ? "group" : "dataset";
  const hid_t id = H5Oopen(group.id(), full.c_str(), H5P_DEFAULT);
  if (id >= 0) {
    Handle object(id);
    if (H5Iget_type(id) == want) return object;
    throw Error(group.file() + ": " + full + " is not a " + kind);
  }
  const std::string detail = internal::TakeHdf5Message();
  if (!group.Has(full)) throw Error(group.file() + ": missing " + kind + " " + full);
  internal::FailCorrupt(group.file(), "cannot open " + full + ": " + detail);
}

}  // namespace

Group Group::OpenGroup(std::string_view path) const {
  internal::Quiet();
  const std::string full = Resolve(path);
  return Group(OpenTyped(*this, full, H5I_GROUP), file_, full);
}

Dataset Group::OpenDataset(std::string_view path) const {
  internal::Quiet();
  const std::string full = Resolve(path);
  return Dataset(OpenTyped(*this, full, H5I_DATASET), file_, full);
}

std::vector<std::string> Group::Children() const {
  internal::Quiet();
  std::vector<std::string> names;
  hsize_t index = 0;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  internal::CheckRead(H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names), file_,
                      "cannot list " + path_);
  return names;
}

namespace {

// creates a dataset of a file type and writes its elements from a memory type.
Handle CreateAndWrite(Group& group, const std::string& full, hid_t file_type, hid_t mem_type,
                      const void* values, const Dims& shape, const DatasetOptions& options) {
  const std::string where = group.file() + ": " + full;
  if (shape.empty()) throw Error(where + ": a dataset needs at least one dimension");
  for (int64_t d : shape) {
    if (d < 0) throw Error(where + ": negative extent in shape " + DimsString(shape));
  }
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  std::vector<hsize_t> max_dims = dims;
  if (options.extendible) max_dims[0] = H5S_UNLIMITED;
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()));
  Handle dcpl = DatasetCreation(shape, H5Tget_size(mem_type), options);
  Handle lcpl = IntermediateLcpl();
  const hid_t id = H5Dcreate2(group.id(), full.c_str(), file_type, space.get(), lcpl.get(),
                              dcpl.get(), H5P_DEFAULT);
  if (id < 0) {
    const std::string detail = internal::TakeHdf5Message();
    if (group.Has(full)) throw Error(where + ": already exists");
    throw Error(where + ": cannot create dataset (hdf5: " + detail + ")");
  }
  Handle ds(id);
  if (Count(shape) > 0) {
    Check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), where,
          "cannot write dataset");
  }
  return ds;
}

// opens a dataset, checks its class and the expected shape; *shape receives its shape.
Dataset OpenForRead(const Group& group, const std::string& full, H5T_class_t want, size_t want_size,
                    const Dims* expected, Dims* shape) {
  Dataset ds = group.OpenDataset(full);
  const std::string where = ds.Where();
  Handle type(internal::CheckRead(H5Dget_type(ds.id()), ds.file(), "cannot read " + full));
  const H5T_class_t cls = H5Tget_class(type.get());
  const bool bool_like = want == H5T_ENUM && (cls == H5T_ENUM || cls == H5T_INTEGER);
  if (cls != want && !bool_like) {
    throw Error(where + ": expected " + ClassName(want) + " values, found " + ClassName(cls));
  }
  if (cls == H5T_INTEGER && want == H5T_INTEGER && H5Tget_size(type.get()) > want_size) {
    throw Error(where + ": " + std::to_string(8 * H5Tget_size(type.get())) +
                "-bit integers do not fit the " + std::to_string(8 * want_size) +
                "-bit values requested");
  }
  *shape = ds.shape();
  if (expected != nullptr) {
    bool ok = expected->size() == shape->size();
    for (size_t i = 0; ok && i < shape->size(); ++i) {
      ok = (*expected)[i] == kAnyDim || (*expected)[i] == (*shape)[i];
    }
    if (!ok) {
      std::string want_text = "(";
      for (size_t i = 0; i < expected->size(); ++i) {
        want_text += (i ? ", " : "") + ((*expected)[i] == kAnyDim ? std::string("*")
                                                                  : std::to_string((*expected)[i]));
      }
      want_text += expected->size() == 1 ? ",)" : ")";
      throw Error(where + ": expected shape " + want_text + ", found " + DimsString(*shape));
    }
  }
  return ds;
}

void ReadAll(hid_t ds, hid_t mem_type, void* out, int64_t count, const std::string& file,
             const std::string& full) {
  if (count == 0) return;
  // a converting read (widening, enums) clears its conversion buffers first: size them to the
  // data instead of hdf5's default 1 MiB each.
  Handle dxpl(H5Pcreate(H5P_DATASET_XFER));
  const size_t bytes = static_cast<size_t>(count) * 8;
  H5Pset_buffer(dxpl.get(), std::clamp<size_t>(bytes, 4096, 1 << 20), nullptr, nullptr);
  if (H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, dxpl.get(), out) < 0) {
    internal::FailCorrupt(file, "cannot read " + full + ": " + internal::TakeHdf5Message());
  }
}

}  // namespace

template <typename T>
Dataset Group::Write(std::string_view path, const T* values, const Dims& shape,
                     const DatasetOptions& options) {
  internal::Quiet();
  const std::string full = Resolve(path);
  Handle ds =
      CreateAndWrite(*this, full, TypeOf<T>::file(), TypeOf<T>::mem(), values, shape, options);
  return Dataset(std::move(ds), file_, full);
}

template <typename T>
Dataset Group::Write(std::string_view path, const std::vector<T>& values, const Dims& shape,
                     const DatasetOptions& options) {
  if (Count(shape) != static_cast<int64_t>(values.size())) {
    throw Error(file_ + ": " + Resolve(path) + ": " + std::to_string(values.size()) +
                " values do not fill shape " + DimsString(shape));
  }
  return Write(path, values.data(), shape, options);
}

Dataset Group::WriteBools(std::string_view path, const std::vector<bool>& values,
                          const DatasetOptions& options) {
  internal::Quiet();
  const std::vector<int8_t> bytes(values.begin(), values.end());
  const std::string full = Resolve(path);
  Handle ds = CreateAndWrite(*this, full, internal::BoolEnumType(), internal::BoolEnumType(),
                             bytes.data(), {static_cast<int64_t>(bytes.size())}, options);
  return Dataset(std::move(ds), file_, full);
}

template <typename T>
std::vector<T> Group::Read(std::string_view path, Dims* shape) const {
  internal::Quiet();
  const std::string full = Resolve(path);
  Dims dims;
  Dataset ds = OpenForRead(*this, full, TypeOf<T>::kClass, sizeof(T), nullptr, &dims);
  std::vector<T> values(static_cast<size_t>(Count(dims)));
  ReadAll(ds.id(), TypeOf<T>::mem(), values.data(), Count(dims), file_, full);
  if (shape != nullptr) *shape = dims;
  return values;
}

template <typename T>
std::vector<T> Group::Read(std::string_view path, const Dims& expected, Dims* shape) const {
  internal::Quiet();
  const std::string full = Resolve(path);
  Dims dims;
  Dataset ds = OpenForRead(*this, full, TypeOf<T>::kClass, sizeof(T), &expected, &dims);
  std::vector<T> values(static_cast<size_t>(Count(dims)));
  ReadAll(ds.id(), TypeOf<T>::mem(), values.data(), Count(dims), file_, full);
  if (shape != nullptr) *shape = dims;
  return values;
}

std::vector<bool> Group::ReadBools(std::string_view path, const Dims& expected) const {
  internal::Quiet();
  const std::string full = Resolve(path);
  Dims dims;
  Dataset ds = OpenForRead(*this, full, H5T_ENUM, 1, &expected, &dims);
  Handle type(H5Dget_type(ds.id()));
  const hid_t mem =
      H5Tget_class(type.get()) == H5T_ENUM ? internal::BoolEnumType() : H5T_NATIVE_INT8;
  std::vector<int8_t> bytes(static_cast<size_t>(Count(dims)));
  ReadAll(ds.id(), mem, bytes.data(), Count(dims), file_, full);
  return std::vector<bool>(bytes.begin(), bytes.end());
}

#define LEMCA_H5_INSTANTIATE(T)                                                          \
  template Dataset Group::Write<T>(std::string_view, const T*, const Dims&,              \
                                   const DatasetOptions&);                               \
  template Dataset Group::Write<T>(std::string_view, const std::vector<T>&, const Dims&, \
                                   const DatasetOptions&);                               \
  template std::vector<T> Group::Read<T>(std::string_view, Dims*) const;                 \
  template std::vector<T> Group::Read<T>(std::string_view, const Dims&, Dims*) const;
LEMCA_H5_INSTANTIATE(float)
LEMCA_H5_INSTANTIATE(double)
LEMCA_H5_INSTANTIATE(int32_t)
LEMCA_H5_INSTANTIATE(int64_t)
LEMCA_H5_INSTANTIATE(uint8_t)
#undef LEMCA_H5_INSTANTIATE

// ---------------------------------------------------------------------------------------------
// files

namespace {

// The core driver's memory, allocated through these callbacks so that the image H5Fclose
// leaves behind (every object flushed, the superblock's open-for-write flags cleared and its
// checksum recomputed) is handed to us instead of freed.
struct Image {
  void* data = nullptr;
  size_t size = 0;  // byte, allocated (whole increments)
  std::string bytes;
  bool closed = false;
};

void* ImageMalloc(size_t size, H5FD_file_image_op_t, void* udata) {
  auto* image = static_cast<Image*>(udata);
  void* data = std::malloc(size);
  if (data != nullptr) {
    image->data = data;
    image->size = size;
  }
  return data;
}

void* ImageMemcpy(void* dest, const void* src, size_t size, H5FD_file_image_op_t, void*) {
  return std::memcpy(dest, src, size);
}

void* ImageRealloc(void* ptr, size_t size, H5FD_file_image_op_t, void* udata) {
  auto* image = static_cast<Image*>(udata);
  void* data = std::realloc(ptr, size);
  if (data != nullptr) {
    image->data = data;
    image->size = size;
  }
  return data;
}

herr_t ImageFree(void* ptr, H5FD_file_image_op_t op, void* udata) {
  auto* image = static_cast<Image*>(udata);
  if (op == H5FD_FILE_IMAGE_OP_FILE_CLOSE && ptr != nullptr && ptr == image->data) {
    image->bytes.assign(static_cast<const char*>(ptr), image->size);
    image->closed = true;
  }
  std::free(ptr);
  return 0;
}

void* UdataCopy(void* udata) { return udata; }
herr_t UdataFree(void*) { return 0; }

// the image cut to the end-of-file address its version-2 superblock records (8-byte
// offsets: base, extension, end of file at byte 28); the image as is otherwise.
void TrimToEndOfFile(std::string* bytes) {
  static constexpr char kSignature[] = "\x89HDF\r\n\x1a\n";
  if (bytes->size() < 48 || bytes->compare(0, 8, kSignature, 8) != 0) return;
  const int version = static_cast<unsigned char>((*bytes)[8]);
  if ((version != 2 && version != 3) || (*bytes)[9] != 8) return;
  uint64_t eof = 0;
  for (int i = 7; i >= 0; --i) eof = (eof << 8) | static_cast<unsigned char>((*bytes)[28 + i]);
  if (eof >= 48 && eof <= bytes->size()) bytes->resize(static_cast<size_t>(eof));
}

}  // namespace

void File::Publish(const std::filesystem::path& path, const Format& format,
                   const std::function<void(Group& root)>& write) {
  internal::Quiet();
  const std::string name = path.string();
  PublishAtomic(path, [&](const std::filesystem::path& tmp) {
    // the file is built in memory (core driver, no backing store) and written out by us:
    // hdf5 never touches the disk, so a full disk fails our write with its errno and never
    // H5Fclose, whose failure leaves a dangling file id that crashes the library at exit.
    // strong close: closing the file closes every object still open in it.
    Image image;
    H5FD_file_image_callbacks_t callbacks = {ImageMalloc, ImageMemcpy, ImageRealloc, ImageFree,
                                             UdataCopy,   UdataFree,   &image};
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
    H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
    H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
    H5Pset_fapl_core(fapl.get(), size_t{1} << 16, /*backing_store=*/0);
    Check(H5Pset_file_image_callbacks(fapl.get(), &callbacks), name, "cannot set up the image");
    const hid_t fid = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
    if (fid < 0) Fail(name, "cannot create " + tmp.string());
    File file(Handle(fid), name, "/");
    file.SetString("format", format.name);
    file.SetInt("format_version", format.version);
    file.SetString("code_version", CodeVersion());
    file.SetString("created_utc", UtcNow());
    write(file);
    fapl.Reset();
    if (H5Fclose(file.handle_.Release()) < 0 || !image.closed) {
      Fail(name, "cannot close the file image");
    }
    TrimToEndOfFile(&image.bytes);
    WriteBytes(tmp, image.bytes, path);
  });
}

File File::Open(const std::filesystem::path& path) {
  internal::Quiet();
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(name + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw Error(name + ": is a directory");
  if (::access(path.c_str(), R_OK) != 0) throw Error(name + ": cannot open: permission denied");
  if (H5Fis_hdf5(path.c_str()) <= 0) internal::FailCorrupt(name, "no HDF5 superblock");
  const hid_t fid = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (fid < 0) {
    const std::string detail = internal::TakeHdf5Message();
    if (detail.find("unable to lock") != std::string::npos) {
      throw Error(name + ": cannot open: locked by a writer (hdf5: " + detail + ")");
    }
    internal::FailCorrupt(name, detail);
  }
  return File(Handle(fid), name, "/");
}

File File::Open(const std::filesystem::path& path, const Format& expected) {
  File file = Open(path);
  const std::string kind =
      expected.name.starts_with("lemca-") ? expected.name.substr(6) : expected.name;
  const std::string want =
      "expected '" + expected.name + "' version " + std::to_string(expected.version);
  const std::string prefix = file.file_ + ": not a lemca " + kind + " (";
  if (!file.HasAttr("format") || file.TypeOfAttr("format") != AttrType::kString) {
    throw Error(prefix + "no format attribute; " + want + ")");
  }
  const std::string name = file.GetString("format");
  const std::string version =
      file.HasAttr("format_version") && file.TypeOfAttr("format_version") == AttrType::kInt
          ? std::to_string(file.GetInt("format_version"))
          : std::string("?");
  if (name != expected.name || version != std::to_string(expected.version)) {
    throw Error(prefix + "format '" + name + "' version " + version + "; " + want + ")");
  }
  return file;
}

}  // namespace lemca::io::h5

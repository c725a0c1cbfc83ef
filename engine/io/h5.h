// A thin RAII layer over the HDF5 C API: files published atomically and stamped with a
// format, groups by path, typed n-d datasets and scalar / array / string attributes.
// Every failure is a lemca::Error naming the file and the object path; the HDF5 error stack
// is never printed. Use from one thread at a time (the Debian build locks only the C API).
#pragma once

#include <H5Ipublic.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace lemca::io::h5 {

using Dims = std::vector<int64_t>;      // a dataset shape, outermost dimension first
inline constexpr int64_t kAnyDim = -1;  // in an expected shape: any extent

// An owned HDF5 identifier of any kind, released on destruction.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& other) noexcept : id_(other.Release()) {}
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { Reset(); }

  hid_t get() const { return id_; }
  hid_t Release();
  void Reset();

 private:
  hid_t id_ = -1;
};

enum class AttrType { kDouble, kInt, kString, kDoubles, kInts, kStrings, kOther };

// A group or dataset: something that carries attributes. Strings are variable-length UTF-8;
// integers int64; reals double. Setting an existing attribute replaces it.
class Object {
 public:
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  hid_t id() const { return handle_.get(); }

  void SetDouble(std::string_view name, double value);
  void SetInt(std::string_view name, int64_t value);
  void SetUint(std::string_view name, uint64_t value);  // unsigned 64-bit (a stream key)
  void SetString(std::string_view name, std::string_view value);
  void SetDoubles(std::string_view name, const std::vector<double>& values);
  void SetInts(std::string_view name, const std::vector<int64_t>& values);
  void SetStrings(std::string_view name, const std::vector<std::string>& values);

  bool HasAttr(std::string_view name) const;
  std::vector<std::string> AttrNames() const;
  AttrType TypeOfAttr(std::string_view name) const;
  double GetDouble(std::string_view name) const;  // a real or integer scalar
  int64_t GetInt(std::string_view name) const;    // an integer scalar
  std::string GetString(std::string_view name) const;
  std::vector<double> GetDoubles(std::string_view name) const;
  std::vector<int64_t> GetInts(std::string_view name) const;
  std::vector<std::string> GetStrings(std::string_view name) const;

  // "FILE: PATH", the prefix of every message about this object.
  std::string Where() const;

 protected:
  Object(Handle handle, std::string file, std::string path)
      : handle_(std::move(handle)), file_(std::move(file)), path_(std::move(path)) {}

  Handle handle_;
  std::string file_;
  std::string path_;  // absolute path inside the file, "/" for the root
};

class Dataset : public Object {
 public:
  Dims shape() const;
  // the element type in numpy's spelling: "f4" "f8" "i4" "i8" "u1" ... "bool" "str"
  // "compound" or "other".
  std::string dtype() const;

 private:
  friend class Group;
  using Object::Object;
};

// How a dataset is stored. Compressed datasets are chunked along the first dimension
// (shuffle + deflate); extendible ones have an unlimited first dimension.
struct DatasetOptions {
  bool compress = false;
  int level = 4;            // deflate level 1..9
  int64_t chunk_rows = 0;   // 0: about 64 KiB per chunk
  bool extendible = false;  // chunked with maxdims (unlimited, ...)
};

// A group, addressed by paths relative to it ("a/b") or absolute ("/a/b").
// Element types: float, double, int32_t, int64_t, uint8_t (and bool through *Bools).
class Group : public Object {
 public:
  Group CreateGroup(std::string_view path);  // creates missing parents; opens an existing one
  Group OpenGroup(std::string_view path) const;
  Dataset OpenDataset(std::string_view path) const;
  bool Has(std::string_view path) const;  // a link exists at every level
  bool IsGroup(std::string_view path) const;
  bool IsDataset(std::string_view path) const;
  std::vector<std::string> Children() const;  // link names in name order

  template <typename T>
  Dataset Write(std::string_view path, const T* values, const Dims& shape,
                const DatasetOptions& options = {});
  // writes values with the given shape; their count must match it.
  template <typename T>
  Dataset Write(std::string_view path, const std::vector<T>& values, const Dims& shape,
                const DatasetOptions& options = {});
  // writes values as a 1-D dataset.
  template <typename T>
  Dataset Write(std::string_view path, const std::vector<T>& values) {
    return Write(path, values, Dims{static_cast<int64_t>(values.size())});
  }
  // booleans as the enum int8 {FALSE = 0, TRUE = 1}, read by h5py as numpy bool.
  Dataset WriteBools(std::string_view path, const std::vector<bool>& values,
                     const DatasetOptions& options = {});

  // reads a whole dataset, converting within its class (an int32 dataset reads as int64,
  // float as double); *shape receives the shape when given.
  template <typename T>
  std::vector<T> Read(std::string_view path, Dims* shape = nullptr) const;
  // reads and checks the rank and every extent that is not kAnyDim.
  template <typename T>
  std::vector<T> Read(std::string_view path, const Dims& expected, Dims* shape = nullptr) const;
  std::vector<bool> ReadBools(std::string_view path, const Dims& expected) const;

  // absolute path of a path relative to this group.
  std::string Resolve(std::string_view path) const;

 protected:
  friend class File;
  using Object::Object;
};

// The root attributes every lemca file carries: format, format_version, code_version,
// created_utc. A reader checks format and version before anything else.
struct Format {
  std::string name;  // "lemca-checkpoint", "lemca-rollouts", ...
  int64_t version = 1;
};

class File : public Group {
 public:
  // writes `path` through a temp file beside it: builds the file in memory, stamps the format
  // attributes on the root, runs write(root), writes the image and publishes by fsync +
  // rename. If write throws, nothing appears under `path` (an existing file there is left as
  // it was); a failed write of the image (disk full) is an EnvironmentError with its errno.
  static void Publish(const std::filesystem::path& path, const Format& format,
                      const std::function<void(Group& root)>& write);

  // opens read-only; a missing, corrupt or truncated file is a clear lemca::Error.
  static File Open(const std::filesystem::path& path);
  // opens read-only and checks the format attributes:
  // "FILE: not a lemca checkpoint (format 'x' version 2; expected 'lemca-checkpoint' version 1)"
  static File Open(const std::filesystem::path& path, const Format& expected);

 private:
  using Group::Group;
};

// Formats a shape as "(500, 2)".
std::string DimsString(const Dims& dims);

}  // namespace lemca::io::h5

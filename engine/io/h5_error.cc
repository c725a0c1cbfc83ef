#include "engine/io/h5_error.h"

#include <mutex>

#include "engine/core/check.h"

namespace lemca::io::h5::internal {
namespace {

// collects the first (innermost) description while walking the stack upward.
herr_t TakeFirst(unsigned n, const H5E_error2_t* error, void* data) {
  auto* out = static_cast<std::string*>(data);
  if (n == 0 && error->desc != nullptr) *out = error->desc;
  return 0;
}

}  // namespace

void Quiet() {
  thread_local bool quiet = false;
  if (quiet) return;
  H5open();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  quiet = true;
}

std::string TakeHdf5Message() {
  std::string message;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, TakeFirst, &message);
  H5Eclear2(H5E_DEFAULT);
  return message;
}

void Fail(std::string_view where, std::string_view what) {
  const std::string detail = TakeHdf5Message();
  std::string message = std::string(where) + ": " + std::string(what);
  if (!detail.empty()) message += " (hdf5: " + detail + ")";
  throw Error(message);
}

void FailCorrupt(std::string_view file, std::string_view detail) {
  std::string message = std::string(file) + ": corrupt or truncated HDF5 file";
  if (!detail.empty()) message += " (" + std::string(detail) + ")";
  H5Eclear2(H5E_DEFAULT);
  throw Error(message);
}

hid_t Check(hid_t id, std::string_view where, std::string_view what) {
  if (id < 0) Fail(where, what);
  return id;
}

void Check(herr_t status, std::string_view where, std::string_view what) {
  if (status < 0) Fail(where, what);
}

int64_t CheckRead(int64_t status, std::string_view file, std::string_view what) {
  if (status < 0) FailCorrupt(file, std::string(what) + ": " + TakeHdf5Message());
  return status;
}

hid_t VlenStringType() {
  // built once and kept for the life of the process.
  static const hid_t type = [] {
    Quiet();
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    H5Tlock(t);
    return t;
  }();
  return type;
}

hid_t BoolEnumType() {
  static const hid_t type = [] {
    Quiet();
    const hid_t t = H5Tenum_create(H5T_NATIVE_INT8);
    const int8_t no = 0, yes = 1;
    H5Tenum_insert(t, "FALSE", &no);
    H5Tenum_insert(t, "TRUE", &yes);
    H5Tlock(t);
    return t;
  }();
  return type;
}

}  // namespace lemca::io::h5::internal

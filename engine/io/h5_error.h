// Internal helpers of engine/io: silencing the HDF5 error stack and turning failed calls into
// lemca::Error messages. Not part of the public API.
#pragma once

#include <hdf5.h>

#include <string>
#include <string_view>

namespace lemca::io::h5::internal {

// Turns off HDF5's automatic error printing for the calling thread (the thread-safe build
// keeps one error stack per thread). Cheap after the first call on a thread.
void Quiet();

// The innermost message on the HDF5 error stack of this thread, then clears the stack.
// Empty when the stack is empty.
std::string TakeHdf5Message();

// Throws lemca::Error("<where>: <what> (hdf5: <innermost message>)").
[[noreturn]] void Fail(std::string_view where, std::string_view what);

// Throws the corrupt-file error "<file>: corrupt or truncated HDF5 file (<detail>)".
[[noreturn]] void FailCorrupt(std::string_view file, std::string_view detail);

// Returns id, or fails with `what` when id < 0.
hid_t Check(hid_t id, std::string_view where, std::string_view what);
void Check(herr_t status, std::string_view where, std::string_view what);

// For reads of a file opened read-only, where a failure means damage: returns status, or
// throws the corrupt-file error "<file>: corrupt or truncated HDF5 file (<what>: <hdf5>)".
int64_t CheckRead(int64_t status, std::string_view file, std::string_view what);

// The variable-length UTF-8 string type and the enum int8 {FALSE, TRUE} type (owned).
hid_t VlenStringType();
hid_t BoolEnumType();

}  // namespace lemca::io::h5::internal

// A numeric member of a record as an HDF5 attribute and as a line of MetricsDigest: each
// record keeps one list of these (metrics.cc, feedback.cc), so that writing, reading and
// digesting a value are one row. Internal to engine/io.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "engine/core/yaml_io.h"
#include "engine/io/h5.h"

namespace lemca::io {

template <typename Record>
struct NumericField {
  const char* attribute;             // the attribute's name
  const char* digest_key;            // its key in MetricsDigest; nullptr: not digested
  double Record::*real = nullptr;    // an f8 attribute, or
  int64_t Record::*count = nullptr;  // an i8 one

  double Get(const Record& r) const {
    return real != nullptr ? r.*real : static_cast<double>(r.*count);
  }
};

template <typename Record>
void SetFields(h5::Object& at, const Record& r, std::span<const NumericField<Record>> fields) {
  for (const NumericField<Record>& f : fields) {
    if (f.real != nullptr) {
      at.SetDouble(f.attribute, r.*f.real);
    } else {
      at.SetInt(f.attribute, r.*f.count);
    }
  }
}

template <typename Record>
void GetFields(const h5::Object& at, Record* r, std::span<const NumericField<Record>> fields) {
  for (const NumericField<Record>& f : fields) {
    if (f.real != nullptr) {
      r->*f.real = at.GetDouble(f.attribute);
    } else {
      r->*f.count = at.GetInt(f.attribute);
    }
  }
}

// one "<prefix><digest_key>=<value>" line per digested field.
template <typename Record>
void DigestFields(const Record& r, const std::string& prefix,
                  std::span<const NumericField<Record>> fields, std::string* digest) {
  for (const NumericField<Record>& f : fields) {
    if (f.digest_key == nullptr) continue;
    *digest += prefix + f.digest_key + "=" + FormatNumber(f.Get(r)) + "\n";
  }
}

// one "<key>=<value>" line of a value no list holds.
inline void DigestLine(const std::string& key, double value, std::string* digest) {
  *digest += key + "=" + FormatNumber(value) + "\n";
}

}  // namespace lemca::io

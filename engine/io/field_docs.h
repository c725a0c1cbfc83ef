// Units and descriptions beside the values of metrics.h5, train.h5, archive.h5 and the root
// of rollouts.h5, as artifacts/README.md documents them: a numeric attribute `x` gets the
// string attributes `x.units` and `x.description`; a dataset the attributes `units` and
// `description`; a table the string arrays `units` and `description`, one entry per column
// (in column order). Units "" mean a plain number (an index, a seed, a loss).
#pragma once

#include <string_view>
#include <vector>

#include "engine/io/h5.h"

namespace lemca::io {

inline constexpr const char* kUnitsAttr = "units";
inline constexpr const char* kDescriptionAttr = "description";
inline constexpr const char* kUnitsSuffix = ".units";
inline constexpr const char* kDescriptionSuffix = ".description";

struct FieldDoc {
  const char* path;  // README path: /a@x, /a/b, /t.c; <mode> and <i> match any name
  const char* units;
  const char* description;
};

// the documented values of a file kind ("metrics.h5", ...); empty for another kind.
const std::vector<FieldDoc>& FieldDocs(std::string_view file_kind);

// Writes the units and descriptions of every documented value under `root` (call it last,
// inside h5::File::Publish); `deep` false: of the root's own attributes only (rollouts.h5,
// whose per-episode datasets would grow the file by an attribute pair each).
void DescribeValues(h5::Group& root, std::string_view file_kind, bool deep = true);

}  // namespace lemca::io

// Design files (SPEC §3): strict YAML to lemca::Design and back. Parsing is schema-level
// only (keys, shapes, numbers); what a task allows is checked by ValidateDesign (validate.h).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "engine/design/design.h"

namespace lemca {

class TaskInfo;

// Parses a design. Top-level keys: task, name, modes (required), rationale, transitions,
// initial (optional; no `initial` means "start in the first mode"). Mode keys: sensors
// (required; [] or nothing = blind), planner. A sensor is a mapping with `type`; its other
// entries are kept by YAML shape: plain numbers -> numbers, other scalars -> strings,
// sequences of numbers -> lists. Throws lemca::Error "path:line:col: message" at the first
// problem (designs are capped at 1 MiB; see yaml_io.h for what the YAML layer refuses).
Design ParseDesign(std::string_view text, const std::string& path);

// Reads and parses a design file; the path in messages is path.string().
Design LoadDesignFile(const std::filesystem::path& path);

// Canonical YAML: block style, each sensor and planner a flow map, predicates double-quoted,
// the rationale a literal block. Parameters are written in the order the task's sensor type
// declares them when `task` is given, else alphabetically. ParseDesign(SaveDesign(d)) equals
// d except for marks and path.
std::string SaveDesign(const Design& design, const TaskInfo* task = nullptr);

// Equality of everything a design file says (marks and path are ignored).
bool SameDesign(const Design& a, const Design& b);

// True for a valid mode name: a letter or '_' first, then letters, digits, '_' or '-'; at most
// 64 characters.
bool IsValidModeName(std::string_view name);

}  // namespace lemca

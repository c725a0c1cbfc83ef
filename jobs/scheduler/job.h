// A job is one stage applied to one design (or to a whole generation), with declared inputs
// and outputs and a fingerprint (ninja's build log + command hash): the hash of its input
// files' contents, its upstream jobs' outcomes, the settings it depends on and the code
// version. A job is done when its record holds the current fingerprint and its outputs
// exist with the content they were published with; otherwise it reruns, its partial outputs
// deleted first.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/check.h"
#include "jobs/scheduler/file_system.h"

namespace lemca::jobs {

// An input hashed through a digest of what it means rather than its bytes: a metrics.h5 by
// its values (an HDF5 file's bytes also hold the time it was written).
struct DigestedInput {
  fs::path path;
  std::function<std::string(const fs::path&)> digest;  // canonical text; throws if unreadable
};

struct JobSpec {
  std::string stage;                    // "synthesize"
  int generation = 0;                   // -1: not part of a run (a sweep row)
  std::string design;                   // "" for a generation-level stage
  fs::path record;                      // <dir>/.lemca/<stage>.json
  std::vector<fs::path> inputs;         // files hashed by contents (a missing one hashes as such)
  std::vector<DigestedInput> digested;  // files hashed by their digest
  // records of the jobs this one depends on: their outcome is part of the fingerprint (their
  // outputs are this job's inputs, so a rerun that wrote the same outputs changes nothing).
  std::vector<fs::path> upstream;
  std::vector<std::pair<std::string, std::string>> config;  // settings the result depends on
  std::vector<fs::path> outputs;                            // must all exist when the outcome is ok
  std::vector<fs::path> scratch;  // removed before a run (partial outputs, temp folders)
  // outputs a user may edit by hand (propose's design.yaml, an input of everything after
  // it): only their existence is checked, not their content hash.
  bool editable_outputs = false;
  // folders the fingerprint names paths relative to, e.g. {"run", <run dir>}: a part is keyed
  // "input:<run>/gen_000/..." and hashed by content, so a moved, copied or symlinked run (or
  // an identical copy of the tasks folder) keeps every job fresh.
  std::vector<std::pair<std::string, fs::path>> roots;
  bool needs_ok_upstream = true;  // skip (outcome skipped) when an upstream job did not succeed

  // "gen 1 g001_o0 synthesize" / "gen 1 select" / "grid_3 sweep".
  std::string Label() const;
};

// What a finished job produced: ok; failed (a result: this design cannot be trained, say);
// skipped (an upstream job did not succeed, e.g. an invalid design is not synthesized).
enum class Outcome { kOk, kFailed, kSkipped };
const char* OutcomeName(Outcome outcome);

struct JobRecord {
  std::string stage;
  std::string fingerprint;                   // 16 hex digits
  std::map<std::string, std::string> parts;  // part name -> hash or value (explains reruns)
  // each output's content hash when it was published ("output:<run>/..." -> hash): a
  // damaged or replaced output makes the job stale, so it is redone.
  std::map<std::string, std::string> outputs;
  Outcome outcome = Outcome::kOk;
  std::string message;  // why it failed or was skipped
  // HashHex of the message with the run's folders written as "<run>": what dependents
  // fingerprint, the same wherever the run lives ("" in records of older code).
  std::string message_hash;
  double wall_s = 0.0;  // second
  std::string finished_utc;
  std::string code_version;
};

// How the fingerprint names `path`: "<root>/relative" under one of spec.roots, else as is.
std::string PathKey(const JobSpec& spec, const fs::path& path);

// The fingerprint of a job now, and its parts (e.g. "input:<run>/.../design.yaml" -> hash).
std::string ComputeFingerprint(const FileSystem& fs, const JobSpec& spec,
                               std::map<std::string, std::string>* parts = nullptr);

// The record at `path`, or nullopt when it is missing or unreadable (a torn or foreign file
// counts as no record: the job simply reruns).
std::optional<JobRecord> ReadRecord(const FileSystem& fs, const fs::path& path);
void WriteRecord(FileSystem* fs, const fs::path& path, const JobRecord& record);

struct Freshness {
  bool fresh = false;
  std::string reason;  // why not: "no record", "input design.yaml changed", ...
};
Freshness CheckJob(const FileSystem& fs, const JobSpec& spec);

// The body of a job: does the work, returns ok or a failure that is a result. Throwing
// lemca::Error means the job could not run (it is then not recorded and reruns next time).
struct BodyResult {
  Outcome outcome = Outcome::kOk;
  std::string message;
};
using JobBody = std::function<BodyResult()>;

// Thrown by a body that stops because a run-wide limit is spent (the LLM usage budget):
// neither a verdict on the design nor a fault of the machine. The job is not recorded, and
// the driver says which limit to raise before the same command resumes the run.
class LimitReached : public Error {
 public:
  using Error::Error;
};

struct JobRun {
  bool ran = false;  // false: it was fresh and skipped
  JobRecord record;
};

// Runs one job in this process: returns the record as is when fresh (unless `force`); else
// removes its scratch and temp files, throws when an upstream job has no record, records
// skipped when an upstream job did not succeed (if spec.needs_ok_upstream), otherwise runs
// `body` and records its outcome after the outputs are published. The previous outputs are
// replaced only as the new ones are published; a job recorded skipped has none, and a body
// that fails removes the outputs it did not replace (the stage knows which).
JobRun RunJob(FileSystem* fs, const JobSpec& spec, const JobBody& body, bool force);

}  // namespace lemca::jobs

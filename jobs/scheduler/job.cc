#include "jobs/scheduler/job.h"

#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>

#include "engine/core/check.h"
#include "engine/core/clock.h"
#include "engine/core/hash.h"

namespace lemca::jobs {
namespace {

Outcome ParseOutcome(const std::string& name) {
  if (name == "ok") return Outcome::kOk;
  if (name == "failed") return Outcome::kFailed;
  if (name == "skipped") return Outcome::kSkipped;
  throw Error("unknown outcome '" + name + "'");
}

}  // namespace

std::string JobSpec::Label() const {
  // generation -1: a job outside a run (a sweep row: "grid_3 sweep").
  std::string label = generation >= 0 ? "gen " + std::to_string(generation) + " " : "";
  if (!design.empty()) label += design + " ";
  return label + stage;
}

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kOk:
      return "ok";
    case Outcome::kFailed:
      return "failed";
    case Outcome::kSkipped:
      return "skipped";
  }
  return "?";
}

std::string PathKey(const JobSpec& spec, const fs::path& path) {
  for (const auto& [name, root] : spec.roots) {
    const fs::path rel = path.lexically_relative(root);
    if (!rel.empty() && *rel.begin() != "..") return "<" + name + ">/" + rel.generic_string();
  }
  return path.generic_string();
}

namespace {

// `text` with every root folder written as "<name>": a message naming a file of the run
// hashes the same wherever the run lives.
std::string Relativized(const JobSpec& spec, std::string text) {
  for (const auto& [name, root] : spec.roots) {
    const std::string from = root.generic_string();
    const std::string to = "<" + name + ">";
    if (from.empty()) continue;
    for (size_t pos = text.find(from); pos != std::string::npos;
         pos = text.find(from, pos + to.size())) {
      text.replace(pos, from.size(), to);
    }
  }
  return text;
}

// the content hashes of a job's own outputs (not the shared ones, updated in place).
std::map<std::string, std::string> OutputHashes(const FileSystem& fs, const JobSpec& spec) {
  std::map<std::string, std::string> hashes;
  if (spec.editable_outputs) return hashes;
  for (const auto& output : spec.outputs) {
    hashes["output:" + PathKey(spec, output)] =
        fs.IsFile(output) ? HashHex(fs.Read(output)) : std::string("<missing>");
  }
  return hashes;
}

}  // namespace

std::string ComputeFingerprint(const FileSystem& fs, const JobSpec& spec,
                               std::map<std::string, std::string>* parts) {
  std::map<std::string, std::string> local;
  auto& out = parts ? *parts : local;
  out.clear();
  out["stage"] = spec.stage;
  out["code_version"] = CodeVersion();
  for (const auto& [key, value] : spec.config) out["config:" + key] = value;
  for (const auto& input : spec.inputs) {
    out["input:" + PathKey(spec, input)] =
        fs.IsFile(input) ? HashHex(fs.Read(input)) : std::string("<missing>");
  }
  for (const auto& in : spec.digested) {
    std::string value = "<missing>";
    if (fs.IsFile(in.path)) {
      try {
        value = HashHex(in.digest(in.path));
      } catch (const std::exception&) {
        value = "<unreadable>";
      }
    }
    out["input:" + PathKey(spec, in.path)] = value;
  }
  for (const auto& up : spec.upstream) {
    auto record = ReadRecord(fs, up);
    std::string value = "<missing>";
    if (record) {
      value = std::string(OutcomeName(record->outcome)) + ":" +
              (record->message_hash.empty() ? HashHex(record->message) : record->message_hash);
    }
    out["upstream:" + PathKey(spec, up)] = value;
  }
  std::string all;
  for (const auto& [key, value] : out) all += key + "=" + value + "\n";
  return HashHex(all);
}

std::optional<JobRecord> ReadRecord(const FileSystem& fs, const fs::path& path) {
  if (!fs.IsFile(path)) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(fs.Read(path));
    JobRecord r;
    r.stage = j.at("stage").get<std::string>();
    r.fingerprint = j.at("fingerprint").get<std::string>();
    r.parts = j.at("parts").get<std::map<std::string, std::string>>();
    if (j.contains("outputs")) r.outputs = j["outputs"].get<std::map<std::string, std::string>>();
    r.outcome = ParseOutcome(j.at("outcome").get<std::string>());
    r.message = j.value("message", "");
    r.message_hash = j.value("message_hash", "");
    r.wall_s = j.value("wall_s", 0.0);
    r.finished_utc = j.value("finished_utc", "");
    r.code_version = j.value("code_version", "");
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void WriteRecord(FileSystem* fs, const fs::path& path, const JobRecord& r) {
  nlohmann::ordered_json j;
  j["stage"] = r.stage;
  j["fingerprint"] = r.fingerprint;
  j["outcome"] = OutcomeName(r.outcome);
  j["message"] = r.message;
  j["message_hash"] = r.message_hash;
  j["wall_s"] = r.wall_s;
  j["finished_utc"] = r.finished_utc;
  j["code_version"] = r.code_version;
  j["parts"] = r.parts;
  j["outputs"] = r.outputs;
  fs->Write(path, j.dump(2) + "\n");
}

// the first differing part names the reason, in the words a user reads in a log.
Freshness CheckJob(const FileSystem& fs, const JobSpec& spec) {
  auto record = ReadRecord(fs, spec.record);
  if (!record) return {false, "no record"};
  std::map<std::string, std::string> parts;
  const std::string fingerprint = ComputeFingerprint(fs, spec, &parts);
  if (record->fingerprint != fingerprint) {
    for (const auto& [key, value] : parts) {
      auto it = record->parts.find(key);
      if (it == record->parts.end() || it->second != value) return {false, key + " changed"};
    }
    return {false, "fingerprint changed"};
  }
  if (record->outcome == Outcome::kOk) {
    for (const auto& output : spec.outputs) {
      if (!fs.Exists(output)) return {false, "output " + output.filename().string() + " missing"};
    }
    // a finished output that no longer holds what was published (truncated, replaced) means
    // the job is not done.
    for (const auto& [key, hash] : OutputHashes(fs, spec)) {
      const auto it = record->outputs.find(key);
      if (it == record->outputs.end() || it->second != hash) {
        return {false, key.substr(7) + " changed since it was written"};
      }
    }
  }
  return {true, ""};
}

JobRun RunJob(FileSystem* fs, const JobSpec& spec, const JobBody& body, bool force) {
  if (!force) {
    if (CheckJob(*fs, spec).fresh) return {false, *ReadRecord(*fs, spec.record)};
  }
  // a rerun starts without the temp files of a killed write or scratch; the previous outputs
  // and record stay until the new ones are published (every output is published by rename),
  // so a rerun that stops half-way loses nothing: a replaced output no longer matches the old
  // record's hash, and the job reruns next time.
  std::vector<fs::path> written = spec.outputs;
  written.push_back(spec.record);
  for (const auto& path : written) {
    const std::string temp_prefix = "." + path.filename().string() + ".tmp.";
    for (const auto& name : fs->List(path.parent_path())) {
      if (name.rfind(temp_prefix, 0) == 0) fs->Remove(path.parent_path() / name);
    }
  }
  for (const auto& scratch : spec.scratch) fs->Remove(scratch);

  JobRecord record;
  record.stage = spec.stage;
  record.code_version = CodeVersion();
  const auto start = std::chrono::steady_clock::now();
  // every upstream job must have run (also for a job that takes failed ones, such as
  // summarize: a half-finished generation is not summarized).
  std::string upstream_problem;
  for (const auto& up : spec.upstream) {
    auto r = ReadRecord(*fs, up);
    if (!r) {
      throw Error(spec.Label() + ": upstream job has not run (" + up.string() + " missing)");
    }
    if (spec.needs_ok_upstream && upstream_problem.empty()) {
      if (r->outcome != Outcome::kOk) {
        upstream_problem = r->stage + " " + OutcomeName(r->outcome) +
                           (r->message.empty() ? "" : ": " + r->message);
      }
    }
  }
  if (!upstream_problem.empty()) {
    record.outcome = Outcome::kSkipped;
    record.message = upstream_problem;
  } else {
    BodyResult result = body();
    record.outcome = result.outcome;
    record.message = result.message;
    if (record.outcome == Outcome::kOk) {
      for (const auto& output : spec.outputs) {
        if (!fs->Exists(output)) {
          throw Error(spec.Label() + ": finished without writing " + output.string());
        }
      }
    }
  }
  // a skipped job leaves no outputs (not even an earlier run's).
  if (record.outcome == Outcome::kSkipped) {
    for (const auto& output : spec.outputs) fs->Remove(output);
  }
  record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record.finished_utc = UtcNow();
  // fingerprint after the body: inputs are never written by the job itself.
  record.fingerprint = ComputeFingerprint(*fs, spec, &record.parts);
  record.message_hash = HashHex(Relativized(spec, record.message));
  if (record.outcome == Outcome::kOk) record.outputs = OutputHashes(*fs, spec);
  WriteRecord(fs, spec.record, record);
  return {true, record};
}

}  // namespace lemca::jobs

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
  std::string label = "gen " + std::to_string(generation);
  if (!design.empty()) label += " " + design;
  return label + " " + stage;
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

std::string ComputeFingerprint(const FileSystem& fs, const JobSpec& spec,
                               std::map<std::string, std::string>* parts) {
  std::map<std::string, std::string> local;
  auto& out = parts ? *parts : local;
  out.clear();
  out["stage"] = spec.stage;
  out["code_version"] = CodeVersion();
  for (const auto& [key, value] : spec.config) out["config:" + key] = value;
  for (const auto& input : spec.inputs) {
    out["input:" + input.generic_string()] =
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
    out["input:" + in.path.generic_string()] = value;
  }
  for (const auto& up : spec.upstream) {
    auto record = ReadRecord(fs, up);
    out["upstream:" + up.generic_string()] =
        record ? std::string(OutcomeName(record->outcome)) + ":" + HashHex(record->message)
               : "<missing>";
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
    r.outcome = ParseOutcome(j.at("outcome").get<std::string>());
    r.message = j.value("message", "");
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
  j["wall_s"] = r.wall_s;
  j["finished_utc"] = r.finished_utc;
  j["code_version"] = r.code_version;
  j["parts"] = r.parts;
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
    for (const auto* list : {&spec.outputs, &spec.shared_outputs}) {
      for (const auto& output : *list) {
        if (!fs.Exists(output)) return {false, "output " + output.filename().string() + " missing"};
      }
    }
  }
  return {true, ""};
}

JobRun RunJob(FileSystem* fs, const JobSpec& spec, const JobBody& body, bool force) {
  if (!force) {
    if (CheckJob(*fs, spec).fresh) return {false, *ReadRecord(*fs, spec.record)};
  }
  // a rerun starts clean: no record, no partial outputs, no temp file of a killed write.
  std::vector<fs::path> written = spec.outputs;
  written.push_back(spec.record);
  for (const auto& path : written) {
    fs->Remove(path);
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
  std::string upstream_problem;
  if (spec.needs_ok_upstream) {
    for (const auto& up : spec.upstream) {
      auto r = ReadRecord(*fs, up);
      if (!r) {
        throw Error(spec.Label() + ": upstream job has not run (" + up.string() + " missing)");
      }
      if (r->outcome != Outcome::kOk) {
        upstream_problem = r->stage + " " + OutcomeName(r->outcome) +
                           (r->message.empty() ? "" : ": " + r->message);
        break;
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
      std::vector<fs::path> all = spec.outputs;
      all.insert(all.end(), spec.shared_outputs.begin(), spec.shared_outputs.end());
      for (const auto& output : all) {
        if (!fs->Exists(output)) {
          throw Error(spec.Label() + ": finished without writing " + output.string());
        }
      }
    }
  }
  record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record.finished_utc = UtcNow();
  // fingerprint after the body: inputs are never written by the job itself.
  record.fingerprint = ComputeFingerprint(*fs, spec, &record.parts);
  WriteRecord(fs, spec.record, record);
  return {true, record};
}

}  // namespace lemca::jobs

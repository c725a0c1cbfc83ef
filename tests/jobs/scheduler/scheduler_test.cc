// The job model against fakes (ninja's style): fingerprints, skipping done work, reruns of
// exactly the dependents of a changed input, child failures judged by their artifacts.
#include "jobs/scheduler/scheduler.h"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <deque>
#include <map>
#include <set>
#include <thread>

#include "engine/core/check.h"
#include "engine/core/environment_error.h"
#include "jobs/scheduler/executor.h"
#include "jobs/scheduler/file_lock.h"
#include "jobs/scheduler/file_system.h"
#include "jobs/scheduler/job.h"

namespace lemca::jobs {
namespace {

// a stage of the fake pipeline: reads `input`, writes `output` with the input's contents
// plus a tag, and counts its runs.
struct FakeStage {
  fs::path input, output, record;
  std::string tag;
};

JobSpec SpecOf(const FakeStage& s, const std::vector<fs::path>& upstream = {}) {
  JobSpec spec;
  spec.stage = s.tag;
  spec.record = s.record;
  spec.inputs = {s.input};
  spec.upstream = upstream;
  spec.outputs = {s.output};
  spec.config = {{"tag", s.tag}};
  return spec;
}

JobBody BodyOf(FileSystem* fs, const FakeStage& s, std::map<std::string, int>* runs) {
  return [fs, s, runs]() {
    ++(*runs)[s.record.string()];
    fs->Write(s.output, fs->Read(s.input) + "+" + s.tag);
    return BodyResult{};
  };
}

// a command runner that "runs" a child by doing its job on the in-memory tree, or fails it.
class FakeCommandRunner : public CommandRunner {
 public:
  explicit FakeCommandRunner(int parallelism) : parallelism_(parallelism) {}
  int CanRunMore() const override { return parallelism_ - static_cast<int>(running_.size()); }
  void Start(const Command& c) override {
    started.push_back(c.argv.back());
    running_.push_back(c);
    max_running = std::max(max_running, static_cast<int>(running_.size()));
  }
  std::optional<CommandResult> Wait() override {
    if (running_.empty()) return std::nullopt;
    const Command c = running_.front();
    running_.pop_front();
    CommandResult r;
    r.id = c.id;
    const std::string name = c.argv.back();
    if (killed.count(name)) {
      r.signal = 9;
    } else if (!silent.count(name)) {
      act(c.id);
    }
    return r;
  }
  void Abort() override { running_.clear(); }

  std::function<void(int id)> act;  // what the child does
  std::set<std::string> killed;     // children that die by SIGKILL
  std::set<std::string> silent;     // children that exit 0 without doing anything
  std::vector<std::string> started;
  int max_running = 0;

 private:
  int parallelism_;
  std::deque<Command> running_;
};

}  // namespace

TEST_CASE("a job runs once and is fresh until an input or setting or output changes",
          "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("in.txt", "a");
  const FakeStage s{"in.txt", "out.txt", ".lemca/s.json", "s"};
  std::map<std::string, int> runs;
  JobSpec spec = SpecOf(s);

  CHECK(CheckJob(fs, spec).reason == "no record");
  REQUIRE(RunJob(&fs, spec, BodyOf(&fs, s, &runs), false).ran);
  CHECK(fs.Read("out.txt") == "a+s");
  CHECK(CheckJob(fs, spec).fresh);
  CHECK_FALSE(RunJob(&fs, spec, BodyOf(&fs, s, &runs), false).ran);
  CHECK(runs[".lemca/s.json"] == 1);

  // a changed input names itself.
  fs.Write("in.txt", "b");
  CHECK(CheckJob(fs, spec).reason == "input:in.txt changed");
  REQUIRE(RunJob(&fs, spec, BodyOf(&fs, s, &runs), false).ran);
  CHECK(fs.Read("out.txt") == "b+s");

  // a changed setting, a deleted output, a torn record.
  spec.config = {{"tag", "other"}};
  CHECK(CheckJob(fs, spec).reason == "config:tag changed");
  spec = SpecOf(s);
  fs.Remove("out.txt");
  CHECK(CheckJob(fs, spec).reason == "output out.txt missing");
  RunJob(&fs, spec, BodyOf(&fs, s, &runs), false);
  fs.Write(".lemca/s.json", "{\"stage\": \"s\", \"fingerpr");
  CHECK(CheckJob(fs, spec).reason == "no record");
  CHECK(runs[".lemca/s.json"] == 3);
}

TEST_CASE("a forced job keeps its previous outputs until the new ones are published",
          "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("in.txt", "a");
  FakeStage s{"in.txt", "out.txt", ".lemca/s.json", "s"};
  std::map<std::string, int> runs;
  JobSpec spec = SpecOf(s);
  spec.scratch = {"tmp"};
  RunJob(&fs, spec, BodyOf(&fs, s, &runs), false);
  fs.Write("tmp/partial.bin", "junk");
  bool kept = false;
  RunJob(
      &fs, spec,
      [&]() {
        // scratch is gone, the good output and its record are still there.
        kept = fs.Read("out.txt") == "a+s" && !fs.Exists("tmp/partial.bin") &&
               fs.Exists(".lemca/s.json");
        fs.Write("out.txt", "again");
        return BodyResult{};
      },
      true);
  CHECK(kept);
  CHECK(CheckJob(fs, spec).fresh);
  CHECK(fs.Read("out.txt") == "again");

  // a forced rerun that stops half-way (the environment failed) keeps the old record, and
  // the output it replaced no longer matches it: the job is stale, not falsely done.
  CHECK_THROWS_AS(RunJob(
                      &fs, spec,
                      [&]() -> BodyResult {
                        fs.Write("out.txt", "half");
                        throw Error("disk full");
                      },
                      true),
                  Error);
  CHECK(fs.Exists(".lemca/s.json"));
  CHECK(CheckJob(fs, spec).reason == "out.txt changed since it was written");

  // a rerun that ends failed is a result: recorded, and fresh with what its body left.
  RunJob(
      &fs, spec,
      [&]() {
        return BodyResult{Outcome::kFailed, "diverged"};
      },
      true);
  CHECK(ReadRecord(fs, spec.record)->outcome == Outcome::kFailed);
  CHECK(CheckJob(fs, spec).fresh);
}

TEST_CASE("an output damaged after it was published makes its job stale", "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("in.txt", "a");
  const FakeStage s{"in.txt", "out.txt", ".lemca/s.json", "s"};
  std::map<std::string, int> runs;
  const JobSpec spec = SpecOf(s);
  RunJob(&fs, spec, BodyOf(&fs, s, &runs), false);
  REQUIRE(CheckJob(fs, spec).fresh);
  fs.Write("out.txt", "a+");  // truncated
  CHECK(CheckJob(fs, spec).reason == "out.txt changed since it was written");
  REQUIRE(RunJob(&fs, spec, BodyOf(&fs, s, &runs), false).ran);
  CHECK(fs.Read("out.txt") == "a+s");
  CHECK(CheckJob(fs, spec).fresh);
  CHECK(runs[".lemca/s.json"] == 2);
}

TEST_CASE("fingerprints name files relative to the run, so a moved run stays fresh",
          "[scheduler]") {
  MemoryFileSystem fs;
  const auto spec_in = [](const fs::path& run) {
    JobSpec spec;
    spec.stage = "s";
    spec.record = run / "d/.lemca/s.json";
    spec.inputs = {run / "d/design.yaml", "/elsewhere/budget.yaml"};
    spec.upstream = {run / "d/.lemca/up.json"};
    spec.outputs = {run / "d/out.txt"};
    spec.roots = {{"run", run}};
    return spec;
  };
  for (const fs::path run : {"/a/run", "/b/copy"}) {
    fs.Write(run / "d/design.yaml", "same");
    fs.Write(run / "d/out.txt", "o");
  }
  fs.Write("/elsewhere/budget.yaml", "b");
  const JobSpec a = spec_in("/a/run"), b = spec_in("/b/copy");
  // an upstream record whose message names a file of the run.
  JobSpec up = a;
  up.record = "/a/run/d/.lemca/up.json";
  up.outputs = {};
  up.upstream = {};
  RunJob(
      &fs, up,
      [] {
        return BodyResult{Outcome::kOk, "checked /a/run/d/design.yaml"};
      },
      false);
  fs.Write("/b/copy/d/.lemca/up.json", fs.Read("/a/run/d/.lemca/up.json"));
  std::map<std::string, std::string> parts;
  CHECK(ComputeFingerprint(fs, a) == ComputeFingerprint(fs, b, &parts));
  CHECK(parts.count("input:<run>/d/design.yaml"));
  CHECK(parts.count("input:/elsewhere/budget.yaml"));
  CHECK(PathKey(a, "/a/run/d/out.txt") == "<run>/d/out.txt");
  CHECK(PathKey(a, "/a/runner/x") == "/a/runner/x");
  // a finished job copied with its run is fresh in the copy.
  RunJob(
      &fs, a,
      [] {
        return BodyResult{Outcome::kOk, ""};
      },
      true);
  fs.Write("/b/copy/d/.lemca/s.json", fs.Read("/a/run/d/.lemca/s.json"));
  CHECK(CheckJob(fs, b).fresh);
  // different content in the copy is still a change.
  fs.Write("/b/copy/d/design.yaml", "other");
  CHECK(CheckJob(fs, b).reason == "input:<run>/d/design.yaml changed");
}

TEST_CASE("a body that throws leaves no record so the job reruns", "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("in.txt", "a");
  FakeStage s{"in.txt", "out.txt", ".lemca/s.json", "s"};
  JobSpec spec = SpecOf(s);
  CHECK_THROWS_AS(RunJob(
                      &fs, spec, []() -> BodyResult { throw Error("disk full"); }, false),
                  Error);
  CHECK_FALSE(fs.Exists(".lemca/s.json"));
  // a body that claims success without its outputs is an error too.
  CHECK_THROWS_WITH(RunJob(
                        &fs, spec, []() { return BodyResult{}; }, false),
                    Catch::Contains("finished without writing out.txt"));
}

TEST_CASE("a body stopped on a run-wide limit is told apart by its type, not its message",
          "[scheduler]") {
  MemoryFileSystem fs;
  FakeCommandRunner runner(1);
  const auto run_one = [&](const JobBody& body) {
    fs.Write("in.txt", "a");
    Scheduler sched(&fs, &runner);
    sched.Add(Job{SpecOf(FakeStage{"in.txt", "out.txt", ".lemca/s.json", "s"}), {}, body});
    CHECK_FALSE(sched.Run());
    REQUIRE(sched.Errors().size() == 1);
    CHECK_FALSE(fs.Exists(".lemca/s.json"));  // not recorded: the rerun resumes
    return sched.StoppedOnLimit();
  };
  CHECK(run_one([]() -> BodyResult { throw LimitReached("the budget is spent"); }));
  // an error that merely says so is no limit.
  CHECK_FALSE(
      run_one([]() -> BodyResult { throw Error("llm usage budget reached while proposing x"); }));
}

TEST_CASE("a rerun removes the temp files of a killed write", "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("in", "1");
  fs.Write("d/.metrics.h5.tmp.123.456", "half");
  fs.Write("d/.lemca/.evaluate.json.tmp.123.9", "half");
  fs.Write("d/.other.tmp.1", "not ours");
  JobSpec spec;
  spec.stage = "evaluate";
  spec.record = "d/.lemca/evaluate.json";
  spec.inputs = {"in"};
  spec.outputs = {"d/metrics.h5"};
  RunJob(
      &fs, spec,
      [&]() {
        fs.Write("d/metrics.h5", "m");
        return BodyResult{};
      },
      false);
  CHECK(fs.List("d") == std::vector<std::string>{".lemca", ".other.tmp.1", "metrics.h5"});
  CHECK(fs.List("d/.lemca") == std::vector<std::string>{"evaluate.json"});
}

TEST_CASE("a failed job is a result and its dependents are recorded skipped", "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("d/design.yaml", "bad");
  JobSpec validate;
  validate.stage = "validate";
  validate.record = "d/.lemca/validate.json";
  validate.inputs = {"d/design.yaml"};
  validate.outputs = {"d/validation.txt"};
  JobSpec train;
  train.stage = "synthesize";
  train.record = "d/.lemca/synthesize.json";
  train.inputs = {"d/design.yaml"};
  train.upstream = {validate.record};
  train.outputs = {"d/checkpoint.h5"};
  const auto v = RunJob(
      &fs, validate,
      [&]() {
        fs.Write("d/validation.txt", "line 3: bad\n");
        return BodyResult{Outcome::kFailed, "invalid: line 3: bad"};
      },
      false);
  CHECK(v.record.outcome == Outcome::kFailed);
  bool trained = false;
  const auto t = RunJob(
      &fs, train,
      [&]() {
        trained = true;
        return BodyResult{};
      },
      false);
  CHECK_FALSE(trained);
  CHECK(t.record.outcome == Outcome::kSkipped);
  CHECK(t.record.message == "validate failed: invalid: line 3: bad");
  // both are done: a failure is not retried while nothing changed.
  CHECK(CheckJob(fs, validate).fresh);
  CHECK(CheckJob(fs, train).fresh);
  // the fixed design reruns both.
  fs.Write("d/design.yaml", "good");
  CHECK(CheckJob(fs, validate).reason == "input:d/design.yaml changed");
}

// two designs, a three-stage chain each: only the chain of a changed design reruns.
TEST_CASE("the scheduler skips done work and reruns exactly the dependents of a change",
          "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("a/design.yaml", "A");
  fs.Write("b/design.yaml", "B");
  std::map<std::string, int> runs;
  auto build = [&](Scheduler* sched) {
    for (const std::string d : {"a", "b"}) {
      const FakeStage s1{d + "/design.yaml", d + "/validation.txt", d + "/.lemca/validate.json",
                         "validate"};
      const FakeStage s2{d + "/validation.txt", d + "/checkpoint.h5", d + "/.lemca/synthesize.json",
                         "synthesize"};
      const FakeStage s3{d + "/checkpoint.h5", d + "/metrics.h5", d + "/.lemca/evaluate.json",
                         "evaluate"};
      Job j1{SpecOf(s1), {}, BodyOf(&fs, s1, &runs)};
      const int i1 = sched->Add(j1);
      Job j2{SpecOf(s2, {s1.record}), {i1}, BodyOf(&fs, s2, &runs)};
      const int i2 = sched->Add(j2);
      Job j3{SpecOf(s3, {s2.record}), {i2}, BodyOf(&fs, s3, &runs)};
      sched->Add(j3);
    }
  };
  FakeCommandRunner runner(2);
  {
    Scheduler sched(&fs, &runner);
    build(&sched);
    REQUIRE(sched.Run());
  }
  CHECK(fs.Read("b/metrics.h5") == "B+validate+synthesize+evaluate");
  CHECK(runs.size() == 6);
  {
    Scheduler sched(&fs, &runner);
    build(&sched);
    REQUIRE(sched.Run());
    for (const auto& r : sched.results()) CHECK(r.state == JobResult::State::kFresh);
  }
  fs.Write("a/design.yaml", "A2");
  {
    Scheduler sched(&fs, &runner);
    build(&sched);
    REQUIRE(sched.Run());
  }
  CHECK(runs["a/.lemca/evaluate.json"] == 2);
  CHECK(runs["b/.lemca/validate.json"] == 1);
  CHECK(runs["b/.lemca/evaluate.json"] == 1);
  CHECK(fs.writes("b/metrics.h5") == 1);
  CHECK(fs.Read("a/metrics.h5") == "A2+validate+synthesize+evaluate");
}

TEST_CASE("children run at most `parallelism` at a time and are judged by their artifacts",
          "[scheduler]") {
  MemoryFileSystem fs;
  std::vector<FakeStage> stages;
  for (int i = 0; i < 5; ++i) {
    const std::string d = "d" + std::to_string(i);
    fs.Write(d + "/in", d);
    stages.push_back({d + "/in", d + "/out", d + "/.lemca/train.json", "train"});
  }
  FakeCommandRunner runner(2);
  std::map<std::string, int> runs;
  runner.act = [&](int id) {
    RunJob(&fs, SpecOf(stages[id]), BodyOf(&fs, stages[id], &runs), true);
  };
  runner.killed = {"d1"};
  runner.silent = {"d3"};
  Scheduler sched(&fs, &runner);
  for (int i = 0; i < 5; ++i) {
    Job j;
    j.spec = SpecOf(stages[i]);
    j.command = {"lemca", "stage", "train", "d" + std::to_string(i)};
    j.log = "logs/d" + std::to_string(i) + ".log";
    j.heavy = true;
    sched.Add(j);
  }
  // an in-process job after d1 is blocked when d1 dies.
  Job after;
  after.spec = SpecOf({"d1/out", "d1/next", "d1/.lemca/next.json", "next"});
  after.deps = {1};
  after.body = [] { return BodyResult{}; };
  sched.Add(after);

  CHECK_FALSE(sched.Run());
  CHECK(runner.max_running == 2);
  CHECK(runner.started.size() == 5);
  CHECK(sched.results()[0].state == JobResult::State::kRan);
  CHECK(sched.results()[5].state == JobResult::State::kBlocked);
  const auto errors = sched.Errors();
  REQUIRE(errors.size() == 2);
  CHECK(errors[0] == "gen 0 train: killed by signal 9 (Killed); log: logs/d1.log");
  CHECK(errors[1] ==
        "gen 0 train: finished but its artifacts are incomplete (no record); log: logs/d3.log");

  // the rerun starts only what is not done.
  runner.killed.clear();
  runner.silent.clear();
  runner.started.clear();
  Scheduler again(&fs, &runner);
  for (int i = 0; i < 5; ++i) {
    Job j;
    j.spec = SpecOf(stages[i]);
    j.command = {"lemca", "stage", "train", "d" + std::to_string(i)};
    again.Add(j);
  }
  CHECK(again.Run());
  CHECK(runner.started == std::vector<std::string>{"d1", "d3"});
}

TEST_CASE("the local executor splits the cores it may use under the LEMCA_THREADS cap",
          "[scheduler]") {
  MemoryFileSystem fs;
  const int cores = tbb::info::default_concurrency();
  {
    const LocalExecutor all(&fs, 0, nullptr);
    CHECK(all.Parallelism(64) == cores);
    CHECK(all.ThreadsPerJob(1) == cores);
    CHECK(all.Parallelism(1) == 1);
  }
  // under a cap of one thread (what main.cc makes of LEMCA_THREADS=1): one child at a time
  // by default, and single-threaded children however many run.
  const tbb::global_control cap(tbb::global_control::max_allowed_parallelism, 1);
  const LocalExecutor capped(&fs, 0, nullptr);
  CHECK(capped.Parallelism(64) == 1);
  CHECK(capped.ThreadsPerJob(64) == 1);
  const LocalExecutor wide(&fs, 3, nullptr);
  CHECK(wide.Parallelism(64) == 3);
  CHECK(wide.ThreadsPerJob(64) == 1);
}

TEST_CASE("a child whose upstream failed is recorded skipped without a process", "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("d/design.yaml", "x");
  JobSpec validate;
  validate.stage = "validate";
  validate.record = "d/.lemca/validate.json";
  validate.inputs = {"d/design.yaml"};
  RunJob(
      &fs, validate,
      [] {
        return BodyResult{Outcome::kFailed, "invalid: nope"};
      },
      false);
  FakeCommandRunner runner(1);
  Scheduler sched(&fs, &runner);
  Job train;
  train.spec.stage = "synthesize";
  train.spec.record = "d/.lemca/synthesize.json";
  train.spec.upstream = {validate.record};
  train.spec.outputs = {"d/checkpoint.h5"};
  train.command = {"lemca", "stage", "synthesize", "d"};
  sched.Add(train);
  CHECK(sched.Run());
  CHECK(runner.started.empty());
  CHECK(sched.results()[0].outcome == Outcome::kSkipped);
}

TEST_CASE("the in-memory filesystem lists and removes trees and counts writes", "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("run/gen_000/designs/a/design.yaml", "x");
  fs.Write("run/gen_000/designs/b/design.yaml", "y");
  fs.Write("run/gen_000/plan.yaml", "z");
  CHECK(fs.List("run/gen_000") == std::vector<std::string>{"designs", "plan.yaml"});
  CHECK(fs.Exists("run/gen_000/designs"));
  CHECK_FALSE(fs.IsFile("run/gen_000/designs"));
  fs.Remove("run/gen_000/designs/a");
  CHECK(fs.List("run/gen_000/designs") == std::vector<std::string>{"b"});
  CHECK_THROWS_WITH(fs.Read("nope"), "nope: cannot open: No such file or directory");
}

}  // namespace lemca::jobs

namespace lemca::jobs {

TEST_CASE("a held lock makes a second holder fail with a clear message", "[scheduler]") {
  const fs::path path = fs::temp_directory_path() / ("lemca_lock_" + std::to_string(::getpid()));
  {
    const FileLock first(path, "run r", 0.0);
    CHECK_THROWS_WITH(FileLock(path, "run r", 0.2),
                      "run r is busy: another lemca process holds " + path.string());
  }
  CHECK_NOTHROW(FileLock(path, "run r", 0.0));
  fs::remove(path);
}

TEST_CASE("Rename moves a file or a folder on both filesystems and names a failed target",
          "[scheduler]") {
  MemoryFileSystem mem;
  mem.Write("tmp/a.h5", "a");
  mem.Write("tmp/sub/b.txt", "b");
  mem.Rename("tmp/a.h5", "out/a.h5");
  CHECK_FALSE(mem.Exists("tmp/a.h5"));
  CHECK(mem.Read("out/a.h5") == "a");
  mem.Rename("tmp/sub", "out/sub");
  CHECK(mem.Read("out/sub/b.txt") == "b");
  CHECK(mem.List("tmp").empty());
  CHECK_THROWS_AS(mem.Rename("tmp/none", "out/none"), EnvironmentError);

  RealFileSystem real;
  const fs::path dir = fs::temp_directory_path() / ("lemca_rename_" + std::to_string(getpid()));
  real.Remove(dir);
  real.Write(dir / "tmp" / "a.h5", "a");
  real.Write(dir / "out" / "a.h5", "old");
  real.Rename(dir / "tmp" / "a.h5", dir / "out" / "a.h5");
  CHECK(real.Read(dir / "out" / "a.h5") == "a");
  CHECK_FALSE(real.Exists(dir / "tmp" / "a.h5"));
  // a target folder that does not exist: an environment fault naming the target.
  CHECK_THROWS_WITH(real.Rename(dir / "out" / "a.h5", dir / "missing" / "a.h5"),
                    Catch::StartsWith((dir / "missing" / "a.h5").string() + ": cannot move"));
  CHECK_THROWS_AS(real.Rename(dir / "out" / "a.h5", dir / "missing" / "a.h5"), EnvironmentError);
  real.Remove(dir);
}

}  // namespace lemca::jobs

namespace lemca::jobs {
namespace {

TEST_CASE("children finish and start while an in-process job (an LLM call) is running",
          "[scheduler]") {
  MemoryFileSystem fs;
  fs.Write("a/in", "a");
  fs.Write("c/in", "c");
  fs.Write("b/in", "b");
  const FakeStage a{"a/in", "a/out", "a/.lemca/train.json", "train"};
  const FakeStage c{"c/in", "c/out", "c/.lemca/train.json", "train"};
  const FakeStage b{"b/in", "b/out", "b/.lemca/propose.json", "propose"};
  std::map<std::string, int> runs;
  std::atomic<bool> c_done{false};
  FakeCommandRunner runner(1);
  runner.act = [&](int id) {
    const FakeStage& s = id == 0 ? a : c;
    RunJob(&fs, id == 0 ? SpecOf(a) : SpecOf(c, {a.record}), BodyOf(&fs, s, &runs), true);
    if (id == 2) c_done = true;
  };
  Scheduler sched(&fs, &runner);
  Job first;
  first.spec = SpecOf(a);
  first.command = {"lemca", "stage", "train", "a"};
  first.heavy = true;
  sched.Add(first);
  // the slow in-process job: it returns once the child after `first` has run (or after 5 s,
  // which a loop blocked by it would take).
  Job slow;
  slow.spec = SpecOf(b);
  bool saw_c = false;
  slow.body = [&] {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!c_done && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    saw_c = c_done;
    fs.Write(b.output, "b+propose");
    return BodyResult{};
  };
  sched.Add(slow);
  Job next;
  next.spec = SpecOf(c, {a.record});
  next.deps = {0};
  next.command = {"lemca", "stage", "train", "c"};
  next.heavy = true;
  sched.Add(next);
  const bool ok = sched.Run();
  INFO((sched.Errors().empty() ? std::string() : sched.Errors().front()));
  REQUIRE(ok);
  CHECK(saw_c);
  CHECK(runner.started == std::vector<std::string>{"a", "c"});
  for (const auto& r : sched.results()) CHECK(r.state == JobResult::State::kRan);
}

}  // namespace
}  // namespace lemca::jobs

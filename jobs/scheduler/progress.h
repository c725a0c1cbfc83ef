// Progress on stderr while a generation runs: one live line per running job (generation,
// design, stage, and the child's own latest progress line: iteration, env steps, ETA), and
// the generation's done/total with an ETA. On a terminal the lines are redrawn in place;
// otherwise each job's line is printed at most every few seconds, so logs stay readable.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <string>

namespace lemca::jobs {

class Progress {
 public:
  // `enabled` false prints nothing but Note() lines; `tty` is detected from stderr.
  explicit Progress(bool enabled);

  void BeginGeneration(int generation, int heavy_jobs, int parallelism);
  void Started(const std::string& label);
  // an in-process job: its time is measured, and it has a live line only once it sends one.
  void StartedQuietly(const std::string& label);
  void Dismiss(const std::string& label);  // an in-process job done ok: no line stays
  void Update(const std::string& label, const std::string& line);  // a child's output line
  void Finished(const std::string& label, const std::string& outcome, bool heavy);
  void Fresh(bool heavy);              // a job that was already done: it leaves the count
  void Note(const std::string& text);  // a line that stays (clears the live block first)

 private:
  using Clock = std::chrono::steady_clock;
  void Redraw();
  void Clear();
  std::string Header() const;

  bool enabled_;
  bool tty_;
  std::mutex mu_;
  std::map<std::string, std::string> live_;           // label -> latest line
  std::map<std::string, Clock::time_point> printed_;  // label -> last print (non-tty)
  std::map<std::string, Clock::time_point> started_;
  int drawn_ = 0;  // live lines on screen (tty)
  int generation_ = 0;
  int heavy_total_ = 0;
  int heavy_done_ = 0;
  int parallelism_ = 1;
  double heavy_seconds_ = 0.0;  // wall time of finished heavy jobs
  Clock::time_point begin_;
};

}  // namespace lemca::jobs

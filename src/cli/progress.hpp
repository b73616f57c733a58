// Progress of `rvmedial run` on stderr: on a terminal, one line redrawn in place (a bar, the
// phases done, what each running phase is doing); otherwise one line per finished phase.
#pragma once
#include <mutex>
#include <string>
#include <vector>

namespace rvmedial::cli {

class Progress {
 public:
  Progress(int phases, bool quiet);
  // Thread-safe: a phase starts a stage, or finishes with a one-line summary.
  void stage(int phase, const std::string& name);
  // `failed`: the line is an error, printed even when quiet.
  void done(int phase, const std::string& line, bool failed = false);
  void message(const std::string& line);  // a line of its own (e.g. a later step)
  void finish();                          // clears the bar

 private:
  void draw();  // with mutex_ held
  void clear();
  int phases_;
  bool quiet_, tty_;
  int finished_ = 0;
  std::vector<std::string> running_;  // per phase: its stage, empty when not running
  std::mutex mutex_;
};

}  // namespace rvmedial::cli

#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "cli/messages.hpp"

namespace rvmedial::cli {

Progress::Progress(int phases, bool quiet)
    : phases_(phases),
      quiet_(quiet),
      tty_(isatty(fileno(user_stderr())) != 0),
      running_(static_cast<std::size_t>(phases)) {}

void Progress::clear() {
  if (tty_) std::fputs("\r\033[K", user_stderr());
}

void Progress::draw() {
  if (!tty_ || quiet_) return;
  constexpr int kWidth = 24;
  const int filled = phases_ > 0 ? kWidth * finished_ / phases_ : kWidth;
  std::string line = "\r\033[K[" + std::string(static_cast<std::size_t>(filled), '#') +
                     std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] " +
                     std::to_string(finished_) + "/" + std::to_string(phases_) + " phases";
  for (std::size_t p = 0; p < running_.size(); ++p)
    if (!running_[p].empty()) {
      char name[32];
      std::snprintf(name, sizeof name, " | phase_%03zu: ", p);
      line += name + running_[p];
    }
  std::fputs(line.substr(0, 200).c_str(), user_stderr());
  std::fflush(user_stderr());
}

void Progress::stage(int phase, const std::string& name) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  running_[static_cast<std::size_t>(phase)] = name;
  draw();
}

void Progress::done(int phase, const std::string& line, bool failed) {
  if (quiet_) {
    if (failed) {
      std::lock_guard<std::mutex> lock(mutex_);
      std::fprintf(user_stderr(), "%s\n", line.c_str());
    }
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  running_[static_cast<std::size_t>(phase)].clear();
  ++finished_;
  clear();
  std::fprintf(user_stderr(), "%s\n", line.c_str());
  draw();
}

void Progress::message(const std::string& line) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  clear();
  std::fprintf(user_stderr(), "%s\n", line.c_str());
  draw();
}

void Progress::finish() {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  clear();
  std::fflush(user_stderr());
}

}  // namespace rvmedial::cli

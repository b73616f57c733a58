// Progress events from the library's threads to a Python callback that runs on the caller's
// own thread (see Progress).
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace rvmedial::python {

// One event: its kind and its items (none becomes Python's None).
struct ProgressEvent {
  using Value = std::variant<std::monostate, int, double, std::string>;
  std::string kind;
  std::vector<std::pair<const char*, Value>> items;
};

// A progress callback, called on the thread that made the call, in the order of the events;
// and Ctrl-C. The library posts events from its worker threads into a queue (no Python
// there); `run` computes on a thread of its own while the caller's thread, with the GIL
// released between events, hands them to the callback and (on the main thread) checks for
// signals every 20 ms.
// Python code so never runs on a library thread: a callback from a thread that Python did not
// start would need a thread state of its own for each event, and the module's first design
// that did so crashed once in several hundred runs (a segfault in CI while four heart phases
// ran beside other tests) and could not be reproduced. A KeyboardInterrupt (Ctrl-C, or any
// signal handler's exception) or the first exception the callback raises stops the
// computation at the next stage a phase starts (post() then throws Cancelled in the
// library), and is raised when the call returns; later events are not reported.
class Progress {
 public:
  explicit Progress(pybind11::object callback) : callback_(std::move(callback)) {}
  bool active() const { return !callback_.is_none(); }
  // From any thread, without the GIL: queues an event (nothing when there is no callback).
  // Throws Cancelled once the caller was interrupted or its callback raised.
  void post(ProgressEvent event);
  // With the GIL held: runs `work` on a thread of its own without the GIL, delivers the
  // events and checks for signals meanwhile, then raises the interruption or the callback's
  // first exception, or else rethrows what `work` threw.
  void run(const std::function<void()>& work);

 private:
  void deliver(std::deque<ProgressEvent>& events);  // with the GIL held
  pybind11::object callback_;
  std::optional<pybind11::error_already_set> error_;  // the callback's or a signal handler's
  std::atomic<bool> cancelled_{false};                // error_ is set: stop the library
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<ProgressEvent> queue_;
  bool finished_ = false;
};

}  // namespace rvmedial::python

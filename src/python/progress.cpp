// Progress: the event queue between the library's threads and the caller's (progress.hpp).
#include "python/progress.hpp"

#include <chrono>
#include <exception>
#include <thread>

#include "core/error.hpp"

namespace py = pybind11;

namespace rvmedial::python {

void Progress::post(ProgressEvent event) {
  if (cancelled_) throw Cancelled("interrupted");
  if (!active()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(event));
  }
  wake_.notify_one();
}

void Progress::deliver(std::deque<ProgressEvent>& events) {
  for (ProgressEvent& e : events) {
    if (error_) return;
    try {
      py::dict d;
      d["event"] = e.kind;
      for (auto& [key, value] : e.items)
        d[key] = std::visit(
            [](auto& v) -> py::object {
              using T = std::decay_t<decltype(v)>;
              if constexpr (std::is_same_v<T, std::monostate>)
                return py::none();
              else
                return py::cast(v);
            },
            value);
      callback_(d);
    } catch (py::error_already_set& x) {
      error_.emplace(std::move(x));
      cancelled_ = true;
    }
  }
}

void Progress::run(const std::function<void()>& work) {
  std::exception_ptr failure;
  std::thread worker;
  {
    py::gil_scoped_release release;
    worker = std::thread([&] {
      try {
        work();
      } catch (...) {
        failure = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        finished_ = true;
      }
      wake_.notify_one();
    });
  }
  // The worker must be joined whatever happens here (a std::thread destroyed unjoined ends
  // the process), so the delivery's own failures wait for it too.
  std::exception_ptr delivery_failure;
  // Python runs signal handlers on its main thread only: there the wait wakes every 20 ms to
  // run them; on another thread it waits for events alone (taking the GIL 50 times a second
  // for nothing slowed the caller's other threads).
  const bool main_thread =
      py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>() ==
      PyThread_get_thread_ident();
  try {
    for (bool finished = false; !finished;) {
      std::deque<ProgressEvent> events;
      {
        py::gil_scoped_release release;
        std::unique_lock<std::mutex> lock(mutex_);
        auto ready = [&] { return finished_ || !queue_.empty(); };
        if (main_thread)
          wake_.wait_for(lock, std::chrono::milliseconds(20), ready);
        else
          wake_.wait(lock, ready);
        events.swap(queue_);
        finished = finished_;  // after this swap nothing more is posted
      }
      deliver(events);
      // Ctrl-C's KeyboardInterrupt (or another handler's exception) stops the library as a
      // callback's exception does.
      if (main_thread && !error_ && PyErr_CheckSignals() != 0) {
        error_.emplace();  // takes the raised exception
        cancelled_ = true;
      }
    }
  } catch (...) {
    delivery_failure = std::current_exception();
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (error_) throw std::move(*error_);  // the library stopped for it (Cancelled), or finished
  if (failure) std::rethrow_exception(failure);
  if (delivery_failure) std::rethrow_exception(delivery_failure);
}

}  // namespace rvmedial::python

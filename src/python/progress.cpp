// Progress: the event queue between the library's threads and the caller's (progress.hpp).
#include "python/progress.hpp"

#include <exception>
#include <thread>

namespace py = pybind11;

namespace rvmedial::python {

void Progress::post(ProgressEvent event) {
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
    }
  }
}

void Progress::run(const std::function<void()>& work) {
  if (!active()) {
    py::gil_scoped_release release;
    work();
    return;
  }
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
  try {
    for (bool finished = false; !finished;) {
      std::deque<ProgressEvent> events;
      {
        py::gil_scoped_release release;
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return finished_ || !queue_.empty(); });
        events.swap(queue_);
        finished = finished_;  // after this swap nothing more is posted
      }
      deliver(events);
    }
  } catch (...) {
    delivery_failure = std::current_exception();
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (failure) std::rethrow_exception(failure);
  if (delivery_failure) std::rethrow_exception(delivery_failure);
  if (error_) throw std::move(*error_);
}

}  // namespace rvmedial::python

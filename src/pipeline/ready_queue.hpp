// Tasks that become ready as others finish, run on TBB's threads highest priority first: the
// scheduler of a run's phases, whose stages depend on each other across phases (a cycle
// partition walks the phases in order) while each stage is parallel inside.
#pragma once
#include <tbb/task_group.h>

#include <functional>
#include <mutex>
#include <queue>
#include <utility>
#include <vector>

namespace rvmedial::pipeline {

class ReadyQueue {
 public:
  // Higher first; equal priorities in the order pushed.
  using Priority = std::pair<int, int>;

  // Queues `task`; a TBB task is spawned for it, which runs whichever queued task is then of
  // highest priority (so what runs next is chosen when a thread is free, not when pushed).
  // Safe from any thread of the arena the queue runs in, including from inside a task (not
  // from another arena: its tasks would be spawned there, where wait() does not run them).
  // A task must not throw.
  void push(Priority priority, std::function<void()> task) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push({priority, -serial_++, std::move(task)});
    }
    group_.run([this] {
      std::function<void()> next;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        next = std::move(const_cast<Entry&>(queue_.top()).task);
        queue_.pop();
      }
      next();
    });
  }

  // Waits until every task pushed (also those pushed by tasks) has run.
  void wait() { group_.wait(); }

 private:
  struct Entry {
    Priority priority;
    long serial;
    std::function<void()> task;
    bool operator<(const Entry& o) const {
      return priority != o.priority ? priority < o.priority : serial < o.serial;
    }
  };
  std::mutex mutex_;
  std::priority_queue<Entry> queue_;
  long serial_ = 0;
  tbb::task_group group_;
};

}  // namespace rvmedial::pipeline

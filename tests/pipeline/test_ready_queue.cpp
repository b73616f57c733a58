// ReadyQueue: every task pushed runs once, also those pushed by tasks, and what runs next is
// the queued task of highest priority (equal ones in the order pushed).
#include "pipeline/ready_queue.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <vector>

namespace rvmedial::pipeline {
namespace {

TEST(ReadyQueue, RunsTheHighestPriorityFirstAndEqualOnesInOrder) {
  // One thread: the tasks queued while the first runs wait for it, then go by priority.
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  ReadyQueue q;
  std::vector<int> order;
  q.push({0, 0}, [&] {
    order.push_back(0);
    q.push({1, 0}, [&] { order.push_back(3); });
    q.push({2, -1}, [&] { order.push_back(2); });
    q.push({2, 0}, [&] { order.push_back(1); });
    q.push({1, 0}, [&] { order.push_back(4); });
  });
  q.wait();
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(ReadyQueue, EveryTaskRunsOnceWhenTasksPushMore) {
  tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
  ReadyQueue q;
  std::vector<std::atomic<int>> runs(1000);
  // A binary tree of tasks: task k pushes 2k + 1 and 2k + 2.
  std::function<void(int)> node = [&](int k) {
    ++runs[static_cast<std::size_t>(k)];
    for (int c : {2 * k + 1, 2 * k + 2})
      if (c < 1000) q.push({k % 3, 0}, [&node, c] { node(c); });
  };
  q.push({0, 0}, [&] { node(0); });
  q.wait();
  for (std::size_t k = 0; k < runs.size(); ++k) EXPECT_EQ(runs[k], 1) << k;
}

}  // namespace
}  // namespace rvmedial::pipeline

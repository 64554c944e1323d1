// The one thread pool: parallel_for calls the body once per index on any number of threads and
// rethrows a body's exception; TaskPool runs every task, those added while it runs included.
#include "lib/parallel_internal.h"

#include <gtest/gtest.h>

#include <atomic>
#include <deque>
#include <stdexcept>
#include <vector>

namespace lyapkit::internal {
namespace {

TEST(ParallelFor, EveryIndexOnceWhateverTheThreads) {
  for (int threads : {1, 2, 7}) {
    for (int n : {0, 1, 5, 1000}) {
      std::vector<int> calls(static_cast<size_t>(n), 0);
      parallel_for(n, threads, [&](int k) { ++calls[static_cast<size_t>(k)]; });
      EXPECT_EQ(calls, std::vector<int>(static_cast<size_t>(n), 1)) << threads << " " << n;
    }
  }
}

TEST(ParallelFor, RethrowsTheBodysException) {
  for (int threads : {1, 3})
    EXPECT_THROW(parallel_for(100, threads,
                              [](int k) {
                                if (k == 37) throw std::runtime_error("k = 37");
                              }),
                 std::runtime_error);
}

TEST(TaskPool, RunsTheTasksAddedWhileRunning) {
  for (int threads : {1, 2, 4}) {
    // Each task k > 0 adds k − 1: from {10}, 11 tasks run with values 10, 9, ..., 0.
    TaskPool<int> pool(std::deque<int>{10});
    std::atomic<int> sum{0}, count{0};
    pool.run(threads, [&](int k) {
      sum += k;
      ++count;
      if (k > 0) pool.add(k - 1);
    });
    EXPECT_EQ(count.load(), 11) << threads;
    EXPECT_EQ(sum.load(), 55) << threads;
  }
}

}  // namespace
}  // namespace lyapkit::internal

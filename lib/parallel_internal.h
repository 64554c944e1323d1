// The one thread pool of lyapkit: parallel_for over an index range, and a task pool whose
// tasks may add tasks (the provers' work stealing). Results that each task writes only to its
// own slot do not depend on the number of threads. Internal to lyapkit.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace lyapkit::internal {

// Calls body(k) for every k < n on min(threads, n) threads, the calling one included; body(k)
// must write only results of its own k, so they do not depend on the threads. An exception
// thrown by body stops the handing out of k and is rethrown here.
template <class Body>
void parallel_for(int n, int threads, const Body& body) {
  std::atomic<int> next{0};
  std::vector<std::exception_ptr> errors(static_cast<size_t>(std::max(1, threads)));
  const auto work = [&](size_t t) {
    try {
      for (int k; (k = next.fetch_add(1)) < n;) body(k);
    } catch (...) {
      errors[t] = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> helpers;
  for (size_t t = 1; t < errors.size() && static_cast<int>(t) < n; ++t)
    helpers.emplace_back(work, t);
  work(0);
  for (std::thread& helper : helpers) helper.join();
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
}

// Tasks run on a fixed number of threads (the caller's included) until none is left and none is
// running: a task may add more (add), e.g. when a thread waits for one (starving).
template <class Task>
class TaskPool {
 public:
  explicit TaskPool(std::deque<Task> tasks) : tasks_(std::move(tasks)) {}

  // work(task) on `threads` threads; returns when every task has run.
  template <class Work>
  void run(int threads, const Work& work) {
    auto loop = [&] {
      std::unique_lock<std::mutex> lock(mutex_);
      for (;;) {
        if (tasks_.empty()) {
          if (++idle_ == threads) {
            wake_.notify_all();
            return;
          }
          ++starving_;
          wake_.wait(lock, [&] { return !tasks_.empty() || idle_ == threads; });
          --starving_;
          if (tasks_.empty()) return;
          --idle_;
        }
        Task task = std::move(tasks_.front());
        tasks_.pop_front();
        lock.unlock();
        work(task);
        lock.lock();
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(loop);
    loop();
    for (std::thread& t : pool) t.join();
  }

  void add(Task task) {
    const std::lock_guard<std::mutex> lock(mutex_);
    tasks_.push_back(std::move(task));
    wake_.notify_one();
  }
  // Whether a thread waits and no task does.
  bool starving() {
    if (starving_.load(std::memory_order_relaxed) == 0) return false;
    const std::lock_guard<std::mutex> lock(mutex_);
    return tasks_.empty();
  }

 private:
  std::deque<Task> tasks_;
  std::mutex mutex_;
  std::condition_variable wake_;
  int idle_ = 0;                  // threads without a task (under mutex_)
  std::atomic<int> starving_{0};  // threads waiting for one
};

}  // namespace lyapkit::internal

#include "apps/python/interrupt.h"

#include <atomic>
#include <exception>
#include <future>
#include <memory>
#include <optional>
#include <thread>

namespace lyapkit::python {

namespace py = pybind11;

void run_interruptible(
    const std::function<void(const std::function<bool()>& should_stop)>& compute) {
  auto stop = std::make_shared<std::atomic<bool>>(false);
  const std::function<bool()> should_stop = [stop] {
    return stop->load(std::memory_order_relaxed);
  };
  std::exception_ptr failure;
  std::optional<py::error_already_set> interrupt;
  {
    py::gil_scoped_release release;
    std::promise<void> finished;
    std::future<void> done = finished.get_future();
    std::thread worker([&] {
      try {
        compute(should_stop);
      } catch (...) {
        failure = std::current_exception();
      }
      finished.set_value();
    });
    while (done.wait_for(kSignalPoll) != std::future_status::ready) {
      if (interrupt) continue;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupt.emplace();  // takes the handler's exception off the thread state
        stop->store(true, std::memory_order_relaxed);
      }
    }
    worker.join();
  }
  if (interrupt) throw *interrupt;
  if (failure) std::rethrow_exception(failure);
}

}  // namespace lyapkit::python

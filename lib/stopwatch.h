// Wall-clock timing for the `seconds` figures that results report.
#pragma once

#include <chrono>

namespace lyapkit {

// Seconds since construction (steady clock).
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace lyapkit

// The level search of certify() (issue 11, item 2), shared by the 2-state and the n-state
// provers. Internal to solvers/.
#pragma once

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/error.h"
#include "solvers/certify/certify.h"

namespace lyapkit::internal {

// From `level` (whose proof holds when `certified`) brackets the largest certified level and
// bisects the bracket to options.tolerance: upward to (1 + max_raise)·level when it holds,
// halving down to 1e-3·level when it does not. attempt(c) proves c and returns whether it
// holds; reach() is the level up to which the last certified proof (or the one at `level`) also
// holds (its own level when nothing is known beyond it), tried at once below the bracket's top.
// The search ends early when exhausted() says that the last failed proof stopped on
// options.max_boxes: more proofs would only spend the budget again (not decided), as near a
// saddle-node, where each takes seconds.
void search_level(double level, bool certified, const CertifyOptions& options,
                  const std::function<bool(double)>& attempt, const std::function<double()>& reach,
                  const std::function<bool()>& exhausted);

// CertifyOptions::should_stop for one prover: stopping() polls it (from any thread) and latches
// a true answer, so that check() on the calling thread, after the workers are joined, throws
// Cancelled even for a should_stop that said true only once.
class StopFlag {
 public:
  explicit StopFlag(const std::function<bool()>& should_stop) : should_stop_(should_stop) {}
  bool stopping() const {
    if (!stopped_.load(std::memory_order_relaxed) && should_stop_ && should_stop_())
      stopped_.store(true, std::memory_order_relaxed);
    return stopped_.load(std::memory_order_relaxed);
  }
  void check() const {
    if (stopping()) throw Cancelled("certify: stopped by its caller (CertifyOptions::should_stop)");
  }

 private:
  const std::function<bool()>& should_stop_;
  mutable std::atomic<bool> stopped_{false};
};

inline constexpr const char* kCounterexampleWhy = "a counterexample at its centre";

// Why a box x_d ∈ mid[d] ± rad[d] (n states) is not decided: split to the depth limit, and
// whether it lies next to N = ∏[−n_d, n_d] (within its own width of it).
inline std::string undecided_why(const double* mid, const double* rad, const double* n, int dims,
                                 int max_depth) {
  bool near = true;
  for (int d = 0; d < dims; ++d) near = near && std::abs(mid[d]) - rad[d] <= n[d] + 2 * rad[d];
  return fmt::format("V' neither < 0 nor >= 0 at max_depth = {}{}", max_depth,
                     near ? ", next to the local neighbourhood N" : "");
}

// The message of a proof stopped by options.max_boxes.
inline std::string budget_message(long max_boxes) {
  return fmt::format("not decided: budget of {} boxes reached", max_boxes);
}

// The message of a proof that failed on p.failing_count boxes of R: refuted (with its
// counterexample) or not decided (where: how many boxes, how many next to N, listed in
// p.failing).
inline std::string failure_message(const CertifyProof& p, int max_depth) {
  if (p.counterexample) {
    std::string at;
    for (double x : p.counterexample->point)
      at += fmt::format("{}{:.9g}", at.empty() ? "" : ", ", x);
    return fmt::format(
        "refuted: V' >= 0 at x = ({}) where V <= c (Arb balls at the point: V in [{:.6g}, {:.6g}], "
        "V' in [{:.3g}, {:.3g}]); {} failing box(es) of R",
        at, p.counterexample->v_lo, p.counterexample->v_hi, p.counterexample->vdot_lo,
        p.counterexample->vdot_hi, p.failing_count);
  }
  long near = 0;
  for (const auto& b : p.failing) near += b.why.find("local neighbourhood") != std::string::npos;
  return fmt::format(
      "not decided: V' < 0 neither proved nor refuted on {} box(es) of R, split to max_depth = "
      "{}{}",
      p.failing_count, max_depth,
      near ? fmt::format(" ({} of those listed next to the local neighbourhood N)", near) : "");
}

// The failed proofs of a search (CertifyResult), for the result's words: the
// lowest failing levels above c_certified (the search's bracket top; below it a higher level
// is proved, so a failure there is moot), refuted (with a counterexample) or not decided.
class Failures {
 public:
  void add(const CertifyProof& p) { list_.push_back({p.level, p.message, p.counterexample}); }

  // c_refuted and its counterexample, c_not_decided (only below c_refuted: at and above it the
  // counterexample decides) and its message, the decision at r.level and the message.
  void finish(CertifyResult& r) const {
    const double floor = r.c_certified.value_or(-HUGE_VAL);
    for (const Failure& f : list_) {
      if (!(f.level > floor)) continue;
      if (f.counterexample) {
        if (!r.c_refuted || f.level < *r.c_refuted) {
          r.c_refuted = f.level;
          r.counterexample = f.counterexample;
        }
      } else if (!r.c_not_decided || f.level < *r.c_not_decided) {
        r.c_not_decided = f.level;
        r.not_decided = f.message;
      }
    }
    if (r.c_refuted && r.c_not_decided && *r.c_not_decided >= *r.c_refuted) {
      r.c_not_decided.reset();
      r.not_decided.clear();
    }
    r.decision = r.proof.decision();
    if (!r.c_certified) {
      r.message = fmt::format("no level certified; at c = {:.6g}: {}", r.level, r.proof.message);
      return;
    }
    r.message = fmt::format("certified up to c = {:.6g}", *r.c_certified);
    if (r.c_not_decided) r.message += fmt::format("; not decided at {:.6g}", *r.c_not_decided);
    if (r.c_refuted) r.message += fmt::format("; refuted at {:.6g}", *r.c_refuted);
  }

 private:
  struct Failure {
    double level;
    std::string message;
    std::optional<CertifyCounterexample> counterexample;
  };
  std::vector<Failure> list_;
};

}  // namespace lyapkit::internal

// The closing check shared by critical_level (2 states) and critical_level_n. Internal to
// solvers/.
#pragma once

#include <optional>
#include <string>

#include "solvers/critical_level.h"

namespace lyapkit::internal {

inline constexpr int kMaxRechecks = 10;

template <class Candidate>
struct CheckedLevel {
  Candidate best;
  std::string problem;  // why the check failed; empty when it passed
  int rechecks = 0;
};

// Checks the level best.value by verify(c, &violation), which returns the problem (empty when
// the sublevel set passes). A check direction that meets V̇ ≥ 0 inside {V < c} has exposed a
// thin sliver between the search directions: take refine(violation), and while that is lower
// than best, check again (at most kMaxRechecks times).
template <class Violation, class Candidate, class Verify, class Refine>
CheckedLevel<Candidate> check_level(Candidate best, const Verify& verify, const Refine& refine) {
  CheckedLevel<Candidate> out;
  for (;;) {
    std::optional<Violation> violation;
    out.problem = verify(best.value, &violation);
    if (out.problem.empty() || !violation || out.rechecks >= kMaxRechecks) break;
    const Candidate c = refine(*violation);
    if (!(c.value < best.value)) break;
    best = c;
    ++out.rechecks;
  }
  out.best = best;
  return out;
}

// Sets c, x_star, rechecks, verified (check passed and c > 0) and status of `result`.
template <class Result, class Candidate>
void set_verdict(Result& result, const CheckedLevel<Candidate>& checked) {
  result.c = checked.best.value;
  result.x_star = checked.best.x;
  result.rechecks = checked.rechecks;
  result.verified = checked.problem.empty() && checked.best.value > 0;
  result.status = result.verified ? CriticalLevelStatus::kOk : CriticalLevelStatus::kUnverified;
}

}  // namespace lyapkit::internal

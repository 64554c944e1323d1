#include "solvers/omega_cr.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "lib/units.h"

namespace lyapkit {

LineLos line_los(const StabilityDomain& domain, double omega, double zero_gap) {
  LineLos line{omega, std::nullopt, 0.0, 0.0};
  const auto intervals = domain.slice(omega);
  const Box& box = domain.trace_box();
  if (intervals.empty()) {
    line.fraction = 1.0;
    line.widest_gap = 2 * kPi;
    line.gap_center = domain.sep_delta();
    return line;
  }
  if (intervals.front().first <= box.delta_lo || intervals.back().second >= box.delta_hi)
    return line;  // clipped by the box: unknown
  // Project onto one period starting at the first interval; gaps are the LOS states.
  const double origin = intervals.front().first;
  std::vector<std::pair<double, double>> projected;
  for (const auto& [a, b] : intervals) {
    const double shift = 2 * kPi * std::floor((a - origin) / (2 * kPi));
    projected.emplace_back(a - shift, std::min(b - shift, origin + 2 * kPi));
  }
  std::sort(projected.begin(), projected.end());
  double covered = 0.0, reach = origin;
  auto gap = [&](double from, double to) {
    if (to - from > line.widest_gap) {
      line.widest_gap = to - from;
      line.gap_center = 0.5 * (from + to);
    }
  };
  for (const auto& [a, b] : projected) {
    if (a > reach) gap(reach, a);
    covered += std::max(0.0, b - std::max(a, reach));
    reach = std::max(reach, b);
  }
  gap(reach, origin + 2 * kPi);
  const double missing = std::max(0.0, 2 * kPi - covered);
  line.fraction = missing < zero_gap ? 0.0 : missing / (2 * kPi);
  return line;
}

namespace {

// Bisects [ok, bad] in ω on `good(line)` to tol; returns the final bracket.
std::pair<double, double> refine(const std::function<bool(double)>& good, double ok, double bad,
                                 double tol) {
  while (bad - ok > tol) {
    const double mid = 0.5 * (ok + bad);
    (good(mid) ? ok : bad) = mid;
  }
  return {ok, bad};
}

}  // namespace

OmegaCrResult omega_cr(const StabilityDomain& domain, const OmegaCrOptions& options) {
  OmegaCrResult result;
  const double bottom = domain.box().omega_lo + options.step;
  const double top = options.omega_top.value_or(domain.box().omega_hi - 0.5 * options.step);
  for (double w = bottom; w <= top + 1e-12; w += options.step)
    result.lines.push_back(line_los(domain, w, options.zero_gap));

  auto fraction_at = [&](double w) { return line_los(domain, w, options.zero_gap).fraction; };
  auto strict_ok = [&](double w) {
    const auto f = fraction_at(w);
    return f && *f == 0.0;
  };
  auto practical_ok = [&](double w) {
    const auto f = fraction_at(w);
    return f && *f < options.los_tolerance;
  };

  // Scan upward; the first failing line closes the bracket. Clipped lines count as failing.
  auto find = [&](const std::function<bool(double)>& ok, std::optional<double>& value,
                  std::optional<double>(&bracket)[2]) {
    std::optional<double> last_ok;
    for (const auto& line : result.lines) {
      if (ok(line.omega)) {
        last_ok = line.omega;
        continue;
      }
      if (last_ok) {
        const auto [a, b] = refine(ok, *last_ok, line.omega, options.refine_tol);
        value = a;
        bracket[0] = a;
        bracket[1] = b;
      } else {
        bracket[1] = line.omega;
      }
      return;
    }
    value = last_ok;  // no failing line up to omega_top
    bracket[0] = last_ok;
  };
  find(strict_ok, result.strict, result.strict_bracket);
  find(practical_ok, result.practical, result.practical_bracket);
  result.clipped_lines = static_cast<int>(std::count_if(
      result.lines.begin(), result.lines.end(), [](const LineLos& l) { return !l.fraction; }));
  return result;
}

}  // namespace lyapkit

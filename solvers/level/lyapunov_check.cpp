#include "solvers/level/lyapunov_check.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "lib/error.h"

namespace lyapkit {

void LyapunovCheckOptions::validate(const char* where) const {
  const auto require = [where](bool ok, const char* field, const char* rule, double got) {
    if (!ok) throw Error(fmt::format("{}: {} must be {}, got {:g}", where, field, rule, got));
  };
  require(std::isfinite(delta_max) && delta_max > 0, "delta_max", "a finite number > 0 (rad)",
          delta_max);
  require(std::isfinite(omega_max) && omega_max > 0, "omega_max", "a finite number > 0 (rad/s)",
          omega_max);
  require(samples >= 3 && samples <= kMaxCheckSamples && samples % 2 == 1, "samples",
          "odd, 3..10001", samples);
}

std::vector<LyapunovViolation> lyapunov_violations(const ScalarField& V, double c,
                                                   const VectorField& f,
                                                   const LyapunovCheckOptions& o) {
  o.validate("lyapunov_check");
  const int n = o.samples;
  auto point = [&](int a, int b) {
    return Vec2(o.delta_max * (2.0 * a / (n - 1) - 1.0), o.omega_max * (2.0 * b / (n - 1) - 1.0));
  };
  // Flood fill of the grid cells with V < c that connect to the origin's cell.
  std::vector<char> seen(static_cast<size_t>(n * n), 0);
  std::vector<std::pair<int, int>> stack = {{n / 2, n / 2}};
  std::vector<LyapunovViolation> violations;
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (a < 0 || b < 0 || a >= n || b >= n || seen[static_cast<size_t>(a * n + b)]) continue;
    seen[static_cast<size_t>(a * n + b)] = 1;
    const Vec2 x = point(a, b);
    const double v = V(x);
    if (!(v < c)) continue;
    const Vec2 fx = f(x);
    const double h = 1e-6 * (1.0 + x.norm());
    const double vdot = (V(x + h * fx) - V(x - h * fx)) / (2.0 * h);  // ∇V·f
    if (vdot > 0) violations.push_back(LyapunovViolation{x, vdot, v});
    stack.insert(stack.end(), {{a + 1, b}, {a - 1, b}, {a, b + 1}, {a, b - 1}});
  }
  return violations;
}

std::optional<LyapunovViolation> worst_violation(const std::vector<LyapunovViolation>& violations) {
  std::optional<LyapunovViolation> worst;
  for (const LyapunovViolation& v : violations)
    if (!worst || v.vdot > worst->vdot) worst = v;
  return worst;
}

}  // namespace lyapkit

// Shared test fixture: the van der Pol limit cycle by the test's own integration, and plane
// geometry on it (models/vanderpol.toml: its inside is the reversed system's exact domain).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace lyapkit::test {

// The limit cycle of the forward van der Pol system x1' = x2, x2' = −x1 + (1 − x1²) x2 (μ = 1),
// by RK4: 60 s from (2, 0) onto the cycle, then exactly one lap (period 6.66 s) sampled every
// step, from one downward crossing of x2 = 0 at x1 > 0 to the next. Reversed in time
// (models/vanderpol.toml) the cycle bounds the origin's region of attraction exactly.
inline std::vector<Eigen::Vector2d> limit_cycle() {
  const double h = 1e-3;
  auto f = [](const Eigen::Vector2d& x) {
    return Eigen::Vector2d(x[1], -x[0] + (1 - x[0] * x[0]) * x[1]);
  };
  auto step = [&](const Eigen::Vector2d& x) {
    const Eigen::Vector2d k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2),
                          k4 = f(x + h * k3);
    return Eigen::Vector2d(x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
  };
  auto crosses_down = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a[1] > 0 && b[1] <= 0 && b[0] > 0;
  };
  Eigen::Vector2d x(2.0, 0.0);
  for (int k = 0; k < 60000; ++k) x = step(x);
  for (Eigen::Vector2d next = step(x); !crosses_down(x, next); next = step(x)) x = next;
  std::vector<Eigen::Vector2d> lap;
  for (Eigen::Vector2d next = step(x);; next = step(x)) {
    lap.push_back(x = next);
    if (lap.size() > 1 && crosses_down(lap[lap.size() - 2], lap.back())) break;
  }
  lap.pop_back();  // the next lap's first point
  return lap;
}

inline bool inside_polygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i][1] > p[1]) != (poly[j][1] > p[1]) &&
        p[0] < (poly[j][0] - poly[i][0]) * (p[1] - poly[i][1]) / (poly[j][1] - poly[i][1]) +
                   poly[i][0])
      in = !in;
  return in;
}

inline double distance_to(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  double d = HUGE_VAL;
  for (const auto& q : poly) d = std::min(d, (q - p).norm());
  return d;
}

// Area enclosed by a closed polygon (shoelace formula).
inline double polygon_area(const std::vector<Eigen::Vector2d>& poly) {
  double twice = 0;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    twice += poly[j][0] * poly[i][1] - poly[i][0] * poly[j][1];
  return 0.5 * std::abs(twice);
}

}  // namespace lyapkit::test

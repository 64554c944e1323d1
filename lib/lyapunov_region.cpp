#include "lib/lyapunov_region.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "lib/error.h"
#include "lib/poly/two_variable_internal.h"
#include "lib/units.h"

namespace lyapkit {

namespace {

// b[i] = Σ_{j ≤ i} C(i, j)/C(n, j) a[j]: the Bernstein coefficients on [0, 1] of Σ a[j] s^j
// (a Pascal triangle over a[j]/C(n, j)).
void to_bernstein(double* a, int n) {
  for (int j = 0; j <= n; ++j) a[j] /= binomial(n, j);
  for (int k = 1; k <= n; ++k)
    for (int i = n; i >= k; --i) a[i] += a[i - 1];
}

// de Casteljau at s = 1/2: the Bernstein coefficients of b (degree n) on the left and right
// halves; w is scratch of n + 1 numbers.
void split(const double* b, int n, double* left, double* right, double* w) {
  for (int i = 0; i <= n; ++i) w[i] = b[i];
  left[0] = w[0];
  right[n] = w[n];
  for (int k = 1; k <= n; ++k) {
    for (int i = 0; i <= n - k; ++i) w[i] = (w[i] + w[i + 1]) * 0.5;
    left[k] = w[0];
    right[n - k] = w[n - k];
  }
}

void require_vanishing_to_second_order(bool low_terms, const char* what) {
  if (low_terms)
    throw Error(fmt::format(
        "{}: V must vanish to second order at the SEP (no terms of degree 0 or 1)", what));
}

}  // namespace

double binomial(int n, int k) {
  LYAPKIT_ASSERT(n >= 0 && n <= 62 && k >= 0 && k <= n);
  std::uint64_t r = 1;
  for (int i = 1; i <= k; ++i) r = r * static_cast<std::uint64_t>(n - k + i) / i;
  return static_cast<double>(r);
}

std::vector<double> box_domain(double delta_max, double omega_max) {
  return {1.0 / (delta_max * delta_max), 0.0, 0.0, 1.0 / (omega_max * omega_max)};
}

std::vector<double> level_domain(const Polynomial& V, double radius) {
  const int n = V.dimension();
  if (n < 2) throw Error(fmt::format("region: V must have >= 2 variables, got {}", n));
  const Eigen::MatrixXd p = quadratic_form(n, V.part(2));
  std::vector<double> d(static_cast<size_t>(n * n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) d[static_cast<size_t>(i * n + j)] = p(i, j) / (radius * radius);
  return d;
}

bool in_domain(const std::vector<double>& domain, const double* y, int n) {
  LYAPKIT_ASSERT(domain.size() == static_cast<size_t>(n * n));
  double r = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) r += domain[static_cast<size_t>(i * n + j)] * y[i] * y[j];
  return r <= 1;
}

SegmentVerdict segment_verdict(const std::vector<double>& v, double c) {
  const int m = static_cast<int>(v.size()) - 1, d = m - 2;
  LYAPKIT_ASSERT(m >= 2 && m <= 62);
  const size_t width = static_cast<size_t>(2 * m);  // p − c: m + 1 numbers, q: m − 1
  // The depth-first stack of subintervals (at most one pending right half per level).
  constexpr size_t kWidth = 2 * 62;
  double stack[kWidth * (kSegmentDepth + 1)], w[kWidth], node[kWidth];
  int depth[kSegmentDepth + 1];
  stack[0] = v[0] - c;
  for (int i = 1; i <= m; ++i) stack[i] = v[static_cast<size_t>(i)];
  for (int i = 0; i <= d; ++i) stack[m + 1 + i] = v[static_cast<size_t>(i + 2)];
  to_bernstein(stack, m);
  to_bernstein(stack + m + 1, d);
  depth[0] = 0;
  int top = 1, nodes = 0;
  while (top > 0) {
    --top;
    const double* b = stack + width * static_cast<size_t>(top);
    std::copy(b, b + width, node);
    const double* p = node;
    const double* q = node + m + 1;
    if (++nodes > kSegmentNodes) return SegmentVerdict::kUndecided;
    if (!(p[0] <= 0) || !(p[m] <= 0)) return SegmentVerdict::kAboveLevel;
    if (!(q[0] > 0) || !(q[d] > 0)) return SegmentVerdict::kNotPositive;
    bool clear = true;
    for (int i = 0; i <= m; ++i) clear = clear && p[i] <= 0;
    for (int i = 0; i <= d; ++i) clear = clear && q[i] > 0;
    if (clear) continue;
    const int next = depth[top] + 1;
    if (next > kSegmentDepth) return SegmentVerdict::kUndecided;
    // The right half below the left one: the left is examined first.
    double* right = stack + width * static_cast<size_t>(top);
    double* left = right + width;
    split(p, m, left, right, w);
    split(q, d, left + m + 1, right + m + 1, w);
    depth[top] = depth[top + 1] = next;
    top += 2;
  }
  return SegmentVerdict::kInside;
}

double shifted_coordinate(double x, double equilibrium, const std::optional<double>& period) {
  double y = x - equilibrium;
  if (!period) return y;
  const double p = *period, half = p / 2;
  if (y > half || y <= -half) y -= p * std::ceil((y - half) / p);
  return y;
}

Eigen::VectorXd shifted_state(const Eigen::VectorXd& x, const Eigen::VectorXd& equilibrium,
                              const std::vector<std::optional<double>>& periods) {
  if (x.size() != equilibrium.size() ||
      (!periods.empty() && periods.size() != static_cast<size_t>(x.size())))
    throw Error(
        fmt::format("region: a state of {} numbers for {} states", x.size(), equilibrium.size()));
  Eigen::VectorXd y(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i)
    y[i] = shifted_coordinate(x[i], equilibrium[i],
                              periods.empty() ? std::nullopt : periods[static_cast<size_t>(i)]);
  return y;
}

LyapunovRegion::LyapunovRegion(Polynomial V, double c, Eigen::VectorXd equilibrium,
                               std::vector<std::optional<double>> periods,
                               std::vector<double> domain)
    : V(std::move(V)),
      c(c),
      equilibrium(std::move(equilibrium)),
      periods(std::move(periods)),
      domain(std::move(domain)) {
  if (this->V.dimension() == 2)
    v2_ = std::make_shared<const Polynomial2>(dense2(this->V, "region"));
}

double LyapunovRegion::value(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd y = shifted_state(x, equilibrium, periods);
  if (v2_) return v2_->value(y[0], y[1]);
  return V.value(y);
}

bool LyapunovRegion::contains(const Eigen::VectorXd& x) const {
  const int n = V.dimension();
  bool low = V.degree() < 2;
  for (int d = 0; d < 2 && !low; ++d)
    for (const double t : V.part(d)) low = low || t != 0;
  require_vanishing_to_second_order(low, "region");
  if (equilibrium.size() != n)
    throw Error(fmt::format("region: equilibrium has {} numbers for the {} states of V",
                            equilibrium.size(), n));
  if (domain.size() != static_cast<size_t>(n * n))
    throw Error(fmt::format("region: domain has {} numbers for the {} states of V (need {})",
                            domain.size(), n, n * n));
  const Eigen::VectorXd y = shifted_state(x, equilibrium, periods);
  if (!in_domain(domain, y.data(), n)) return false;
  if (y.isZero(0)) return true;
  // The 2-state kernel's ray coefficients for n = 2 (the 2-argument header's operations).
  const std::vector<double> v =
      v2_ ? v2_->along(y[0], y[1]).coefficients() : V.along(y).coefficients();
  return segment_verdict(v, c) == SegmentVerdict::kInside;
}

}  // namespace lyapkit

#include "solvers/trm.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/error.h"
#include "lib/units.h"

namespace lyapkit {

namespace {

using Intervals = std::vector<std::pair<double, double>>;

Intervals intersect(const Intervals& a, const Intervals& b) {
  Intervals out;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].first, b[j].first);
    const double hi = std::min(a[i].second, b[j].second);
    if (lo < hi) out.emplace_back(lo, hi);
    (a[i].second < b[j].second ? i : j)++;
  }
  return out;
}

// Counter-clockwise perimeter coordinate in [0, 4) of a point on the box edge.
double perimeter_coordinate(const Box& b, const Vec2& p) {
  const double w = b.delta_hi - b.delta_lo, h = b.omega_hi - b.omega_lo;
  const double d_bottom = std::abs(p[1] - b.omega_lo), d_right = std::abs(p[0] - b.delta_hi);
  const double d_top = std::abs(p[1] - b.omega_hi), d_left = std::abs(p[0] - b.delta_lo);
  const double m = std::min({d_bottom, d_right, d_top, d_left});
  if (m == d_bottom) return std::clamp((p[0] - b.delta_lo) / w, 0.0, 1.0);
  if (m == d_right) return 1.0 + std::clamp((p[1] - b.omega_lo) / h, 0.0, 1.0);
  if (m == d_top) return 2.0 + std::clamp((b.delta_hi - p[0]) / w, 0.0, 1.0);
  return 3.0 + std::clamp((b.omega_hi - p[1]) / h, 0.0, 1.0);
}

Vec2 nearest_edge_point(const Box& b, const Vec2& p) {
  const double s = perimeter_coordinate(b, p);
  if (s < 1) return {p[0], b.omega_lo};
  if (s < 2) return {b.delta_hi, p[1]};
  if (s < 3) return {p[0], b.omega_hi};
  return {b.delta_lo, p[1]};
}

// Appends the box corners met walking counter-clockwise from perimeter coordinate `from`
// to `to`.
void walk_perimeter(const Box& b, double from, double to, std::vector<Vec2>& polygon) {
  const Vec2 corners[4] = {{b.delta_hi, b.omega_lo},
                           {b.delta_hi, b.omega_hi},
                           {b.delta_lo, b.omega_hi},
                           {b.delta_lo, b.omega_lo}};  // at s = 1, 2, 3, 4
  if (to < from) to += 4.0;
  for (int c = 1; c <= 8; ++c)
    if (c > from && c < to) polygon.push_back(corners[(c - 1) % 4]);
}

using Tangents = std::array<Vec2, 2>;

bool is_straight(const Tangents& m) {
  return m[0][0] == 0 && m[0][1] == 0 && m[1][0] == 0 && m[1][1] == 0;
}

// One edge p → q of a separator: straight, or the cubic Hermite segment
// P(s) = p + c1 s + c2 s² + c3 s³, s ∈ [0, 1], with P'(0) = m0, P'(1) = m1. Its ω-component is
// split at its interior extrema into monotone pieces [s_k, s_k+1] (ω values y_k; the end values
// are exactly p[1], q[1], so that the half-open rule matches the neighbouring edges).
struct Edge {
  Vec2 p, c1, c2, c3;
  bool straight;
  int pieces = 1;
  double s[4], y[4];
  double lo, hi;  // ω range

  Edge(const Vec2& p_, const Vec2& q, const Tangents& m) : p(p_) {
    straight = is_straight(m);
    s[0] = 0.0;
    y[0] = p[1];
    if (!straight) {
      c1 = m[0];
      c2 = 3.0 * (q - p) - 2.0 * m[0] - m[1];
      c3 = 2.0 * (p - q) + m[0] + m[1];
      // ω'(s) = c1 + 2 c2 s + 3 c3 s² = 0 in (0, 1).
      const double a = 3.0 * c3[1], b = 2.0 * c2[1], c = c1[1];
      double roots[2];
      int n = 0;
      if (std::abs(a) > 1e-300) {
        const double disc = b * b - 4 * a * c;
        if (disc > 0) {
          const double sq = std::sqrt(disc);
          const double t = -0.5 * (b + std::copysign(sq, b));
          if (t != 0) {
            roots[n++] = t / a;
            roots[n++] = c / t;
          } else {
            roots[n++] = 0.0;
          }
        }
      } else if (b != 0) {
        roots[n++] = -c / b;
      }
      if (n == 2 && roots[0] > roots[1]) std::swap(roots[0], roots[1]);
      for (int k = 0; k < n; ++k)
        if (roots[k] > 0 && roots[k] < 1 && roots[k] > s[pieces - 1]) {
          s[pieces] = roots[k];
          y[pieces] = omega_at(roots[k]);
          ++pieces;
        }
    }
    s[pieces] = 1.0;
    y[pieces] = q[1];
    lo = *std::min_element(y, y + pieces + 1);
    hi = *std::max_element(y, y + pieces + 1);
    q_ = q;
  }

  double omega_at(double t) const { return p[1] + t * (c1[1] + t * (c2[1] + t * c3[1])); }
  double delta_at(double t) const { return p[0] + t * (c1[0] + t * (c2[0] + t * c3[0])); }
  double domega_at(double t) const { return c1[1] + t * (2.0 * c2[1] + t * 3.0 * c3[1]); }

  // Appends δ of every crossing with ω = omega (half-open rule on each monotone piece).
  void cross(double omega, std::vector<double>& xs) const {
    if (straight) {
      if ((p[1] > omega) != (q_[1] > omega))
        xs.push_back(p[0] + (omega - p[1]) * (q_[0] - p[0]) / (q_[1] - p[1]));
      return;
    }
    for (int k = 0; k < pieces; ++k) {
      const double ya = y[k], yb = y[k + 1];
      if ((ya > omega) == (yb > omega)) continue;
      // ω is monotone on [a, b]: safeguarded Newton from the linear estimate.
      double a = s[k], b = s[k + 1];
      const bool rising = yb > ya;
      double t = a + (omega - ya) / (yb - ya) * (b - a);
      for (int it = 0; it < 60; ++it) {
        const double f = omega_at(t) - omega;
        if (f == 0) break;
        ((f < 0) == rising ? a : b) = t;
        const double d = domega_at(t);
        double next = t - f / d;
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (std::abs(next - t) <= 1e-15 || b - a <= 1e-15) {
          t = next;
          break;
        }
        t = next;
      }
      xs.push_back(delta_at(t));
    }
  }

 private:
  Vec2 q_;
};

std::vector<Edge> edges_of(const std::vector<Vec2>& polygon,
                           const std::vector<Tangents>& tangents) {
  std::vector<Edge> edges;
  edges.reserve(polygon.size());
  for (size_t k = 0, n = polygon.size(); k < n; ++k)
    edges.emplace_back(polygon[k], polygon[(k + 1) % n], tangents[k]);
  return edges;
}

// δ where the polygon's edges cross the line ω = omega (half-open rule), unsorted.
std::vector<double> crossings(const std::vector<Vec2>& polygon,
                              const std::vector<Tangents>& tangents, double omega) {
  std::vector<double> xs;
  for (size_t k = 0, n = polygon.size(); k < n; ++k) {
    const Vec2& p = polygon[k];
    const Vec2& q = polygon[(k + 1) % n];
    // Cheap rejection: a Hermite segment stays within its control polygon's hull.
    const double y1 = p[1] + tangents[k][0][1] / 3.0, y2 = q[1] - tangents[k][1][1] / 3.0;
    if (std::max({p[1], q[1], y1, y2}) < omega || std::min({p[1], q[1], y1, y2}) > omega) continue;
    Edge(p, q, tangents[k]).cross(omega, xs);
  }
  return xs;
}

ManifoldBranch trace_branch(const StageModel& stage, const Box& box, double uep, int shift,
                            int side, const std::vector<double>& equilibria,
                            const TrmOptions& options) {
  const Vec2 u(uep, 0.0);
  Eigen::EigenSolver<Eigen::Matrix2d> eig(stage.jacobian(u));
  const Eigen::Vector2d values = eig.eigenvalues().real();
  LYAPKIT_ASSERT(values.minCoeff() < 0 && values.maxCoeff() > 0);  // the UEP is a saddle
  int stable = values[0] < values[1] ? 0 : 1;
  const Vec2 v = eig.eigenvectors().col(stable).real().normalized();

  ManifoldBranch branch;
  branch.uep_shift = shift;
  branch.side = side;
  auto reversed = [&stage](const Vec2& x) -> Vec2 { return -stage.rhs(x); };
  auto add = [&branch, &reversed](double t, const Vec2& x) {
    branch.points.push_back(x);
    branch.times.push_back(t);
    branch.velocities.push_back(reversed(x));
  };
  branch.points.push_back(u);
  branch.times.push_back(std::numeric_limits<double>::quiet_NaN());
  branch.velocities.push_back(Vec2::Zero());
  const Vec2 start = u + side * options.epsilon * v;
  add(0.0, start);
  auto leaves_box = [&box](double, const Vec2& x) {
    return std::min(
        {x[0] - box.delta_lo, box.delta_hi - x[0], x[1] - box.omega_lo, box.omega_hi - x[1]});
  };
  auto observe = [&](double t, const Vec2& x) {
    add(t, x);
    const double r2 = options.equilibrium_radius * options.equilibrium_radius;
    for (double e : equilibria)
      if (e != uep && (x[0] - e) * (x[0] - e) + x[1] * x[1] < r2) return false;
    return true;
  };
  const auto end =
      integrate(reversed, start, 0.0, options.t_max, options.ode, {leaves_box}, observe);
  if (end.event == 0) {
    branch.end = ManifoldBranch::End::kBox;
    add(end.t, nearest_edge_point(box, end.x));
  } else {
    branch.end =
        end.observer_stop ? ManifoldBranch::End::kEquilibrium : ManifoldBranch::End::kTimeLimit;
  }
  return branch;
}

}  // namespace

const char* branch_end_name(ManifoldBranch::End end) {
  switch (end) {
    case ManifoldBranch::End::kBox:
      return "box";
    case ManifoldBranch::End::kEquilibrium:
      return "equilibrium";
    case ManifoldBranch::End::kTimeLimit:
      return "time limit";
  }
  return "?";
}

StabilityDomain::StabilityDomain(const Box& box, const Box& trace_box, double sep_delta,
                                 double uep_delta, std::vector<ManifoldBranch> branches)
    : box_(box),
      trace_box_(trace_box),
      sep_(sep_delta),
      uep_(uep_delta),
      branches_(std::move(branches)) {
  // Pair the two branches of each UEP into one curve E_minus → UEP → E_plus, then close it
  // counter-clockwise along the box from E_plus back to E_minus.
  for (const auto& plus : branches_) {
    if (plus.side != 1) continue;
    const auto minus = std::find_if(branches_.begin(), branches_.end(), [&](const auto& b) {
      return b.side == -1 && b.uep_shift == plus.uep_shift;
    });
    LYAPKIT_ASSERT(minus != branches_.end());
    // The end tangents of branch segment i (points i → i + 1), zero when it is straight.
    auto segment = [](const ManifoldBranch& b, size_t i) -> Tangents {
      const Tangents straight{Vec2::Zero(), Vec2::Zero()};
      if (b.times.size() != b.points.size() || b.velocities.size() != b.points.size())
        return straight;
      const double t0 = b.times[i], t1 = b.times[i + 1];
      if (!std::isfinite(t0) || !std::isfinite(t1)) return straight;
      const double h = t1 - t0;
      return {Vec2(h * b.velocities[i]), Vec2(h * b.velocities[i + 1])};
    };
    const Tangents straight{Vec2::Zero(), Vec2::Zero()};
    Separator s;
    const size_t size = minus->points.size() + plus.points.size() + 8;
    s.polygon.reserve(size);
    s.tangents.reserve(size);
    // tangents[k] belongs to the edge leaving polygon[k]; the last one closes the polygon.
    auto append = [&s](const Vec2& x, const Tangents& into) {
      if (!s.polygon.empty()) s.tangents.back() = into;
      s.polygon.push_back(x);
      s.tangents.push_back({Vec2::Zero(), Vec2::Zero()});
    };
    const Vec2 e_minus = nearest_edge_point(trace_box_, minus->points.back());
    const Vec2 e_plus = nearest_edge_point(trace_box_, plus.points.back());
    if (minus->end != ManifoldBranch::End::kBox) append(e_minus, straight);
    for (size_t j = minus->points.size(); j-- > 0;) {
      Tangents into = straight;  // minus segment j → j + 1, walked backwards
      if (j + 1 < minus->points.size()) {
        const Tangents m = segment(*minus, j);
        into = {Vec2(-m[1]), Vec2(-m[0])};
      }
      append(minus->points[j], into);
    }
    for (size_t i = 1; i < plus.points.size(); ++i) append(plus.points[i], segment(plus, i - 1));
    if (plus.end != ManifoldBranch::End::kBox) append(e_plus, straight);
    walk_perimeter(trace_box_, perimeter_coordinate(trace_box_, e_plus),
                   perimeter_coordinate(trace_box_, e_minus), s.polygon);
    s.tangents.resize(s.polygon.size(), straight);
    const auto xs = crossings(s.polygon, s.tangents, 0.0);
    s.sep_inside = std::count_if(xs.begin(), xs.end(), [&](double x) { return x > sep_; }) % 2 == 1;
    separators_.push_back(std::move(s));
  }
}

bool StabilityDomain::contains(const Vec2& x) const {
  if (!box_.contains(x)) return false;
  for (const auto& s : separators_) {
    const auto xs = crossings(s.polygon, s.tangents, x[1]);
    const bool inside =
        std::count_if(xs.begin(), xs.end(), [&](double c) { return c > x[0]; }) % 2 == 1;
    if (inside != s.sep_inside) return false;
  }
  return true;
}

Intervals StabilityDomain::sep_side(const Separator& separator, std::vector<double> xs) const {
  std::sort(xs.begin(), xs.end());
  Intervals inside;
  for (size_t k = 0; k + 1 < xs.size(); k += 2) inside.emplace_back(xs[k], xs[k + 1]);
  if (separator.sep_inside) return inside;
  Intervals outside;  // complement within the trace box
  double from = trace_box_.delta_lo;
  for (const auto& [a, b] : inside) {
    if (a > from) outside.emplace_back(from, a);
    from = b;
  }
  if (trace_box_.delta_hi > from) outside.emplace_back(from, trace_box_.delta_hi);
  return outside;
}

Intervals StabilityDomain::slice(double omega) const {
  if (omega < box_.omega_lo || omega > box_.omega_hi) return {};
  Intervals result = {{trace_box_.delta_lo, trace_box_.delta_hi}};
  for (const auto& s : separators_)
    result = intersect(result, sep_side(s, crossings(s.polygon, s.tangents, omega)));
  return result;
}

double StabilityDomain::area(int rows) const {
  LYAPKIT_ASSERT(rows > 0);
  const double h = (box_.omega_hi - box_.omega_lo) / rows;
  auto row_omega = [&](long i) { return box_.omega_lo + (static_cast<double>(i) + 0.5) * h; };
  // Crossings of every row with each separator, one pass over its edges.
  std::vector<std::vector<std::vector<double>>> row_xs(separators_.size(),
                                                       std::vector<std::vector<double>>(rows));
  for (size_t k = 0; k < separators_.size(); ++k) {
    for (const Edge& edge : edges_of(separators_[k].polygon, separators_[k].tangents)) {
      long first = std::max(0L, static_cast<long>(std::floor((edge.lo - box_.omega_lo) / h - 0.5)));
      for (long i = first; i < rows && row_omega(i) < edge.hi; ++i)
        edge.cross(row_omega(i), row_xs[k][static_cast<size_t>(i)]);
    }
  }
  double area = 0.0;
  for (int i = 0; i < rows; ++i) {
    Intervals row = {{box_.delta_lo, box_.delta_hi}};
    for (size_t k = 0; k < separators_.size(); ++k)
      row = intersect(row, sep_side(separators_[k], row_xs[k][static_cast<size_t>(i)]));
    for (const auto& [a, b] : row) area += (b - a) * h;
  }
  return area;
}

StabilityDomain trm(const GflModel& model, const TrmOptions& options) {
  const double sep = model.sep_delta(), uep = model.uep_delta();
  const Box box{sep - options.delta_left, sep + options.delta_right, options.omega_lo,
                options.omega_hi};
  if (!(box.delta_lo < sep && sep < box.delta_hi && box.omega_lo < 0 && 0 < box.omega_hi))
    throw Error(
        "sd: the box must contain the SEP (delta_left, delta_right > 0, omega_lo < 0 < omega_hi)");
  if (!(options.trace_margin_delta >= 0 && options.trace_margin_omega >= 0))
    throw Error("sd: trace margins must be >= 0");
  if (!(options.delta_left <= kMaxBoxDelta && options.delta_right <= kMaxBoxDelta &&
        std::abs(options.omega_lo) <= kMaxBoxOmega && std::abs(options.omega_hi) <= kMaxBoxOmega &&
        options.trace_margin_delta <= kMaxBoxDelta && options.trace_margin_omega <= kMaxBoxOmega))
    throw Error(
        fmt::format("sd: the box must be finite: --delta-left, --delta-right, --trace-margin "
                    "<= {} rad; |--omega-lo|, |--omega-hi| <= {} rad/s",
                    kMaxBoxDelta, kMaxBoxOmega));
  const Box trace{
      box.delta_lo - options.trace_margin_delta, box.delta_hi + options.trace_margin_delta,
      box.omega_lo - options.trace_margin_omega, box.omega_hi + options.trace_margin_omega};
  // Every equilibrium near the box, to stop branches that run into one.
  std::vector<double> equilibria;
  const int k_lo = static_cast<int>(std::floor((trace.delta_lo - uep) / (2 * kPi)));
  const int k_hi = static_cast<int>(std::ceil((trace.delta_hi - uep) / (2 * kPi)));
  for (int k = k_lo; k <= k_hi; ++k)
    for (double e : {uep + 2 * kPi * k, sep + 2 * kPi * k})
      if (e > trace.delta_lo && e < trace.delta_hi) equilibria.push_back(e);
  const StageModel& stage = model.stage(Stage::kPostFault);
  // ∂A is the union of the stable manifolds of the UEPs on it: the neighbours δ_u, δ_u − 2π.
  std::vector<ManifoldBranch> branches;
  for (int k : {-1, 0})
    for (int side : {1, -1})
      branches.push_back(
          trace_branch(stage, trace, uep + 2 * kPi * k, k, side, equilibria, options));
  return StabilityDomain(box, trace, sep, uep, std::move(branches));
}

}  // namespace lyapkit

#include "solvers/domain/trm.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "lib/enum_names.h"
#include "lib/error.h"
#include "lib/units.h"
#include "solvers/flow/classify_internal.h"
#include "solvers/flow/integrator_internal.h"

namespace lyapkit {

namespace {

using Intervals = std::vector<std::pair<double, double>>;

// Two crossings (mod 2π) closer than this with the same fates are one curve traced twice (the
// branches of δ_u and δ_u − 2π are 2π shifts of each other); rad, above the tracing error.
constexpr double kSameCrossing = 1e-7;
// Crossings closer than this (rad) may be out of order by tracing error.
constexpr double kSwapWidth = 1e-6;
// An arc wider than this (rad) whose ends disagree shows a crossing the tracing missed (a branch
// stopped at the trace box before it crossed the line again), not an ordering error.
constexpr double kMissedCrossingWidth = 1e-3;
constexpr size_t kMaxSwapPairs = 10;
// An arc whose ends disagree is bisected by simulation down to this width (rad).
constexpr double kResolveWidth = 1e-7;
// Simulations allowed per line before the remaining open arcs are split at their midpoints.
constexpr int kLineSimulationBudget = 400;
// Area refinement: a trapezoid cell is halved while its two estimates differ by more than
// kAreaRelTol of the cell and kAreaAbsTol of the whole (rad²/s), at most kAreaDepth times.
constexpr double kAreaRelTol = 1e-3, kAreaAbsTol = 1e-7;
constexpr int kAreaDepth = 24;

using Tangents = std::array<Vec2, 2>;
using MaybeFate = std::optional<Fate>;

MaybeFate shift(const MaybeFate& f, int k) { return f ? MaybeFate(f->shifted(k)) : f; }

bool is_straight(const Tangents& m) {
  return m[0][0] == 0 && m[0][1] == 0 && m[1][0] == 0 && m[1][1] == 0;
}

// One edge p → q of a separator: straight, or the cubic Hermite segment
// P(s) = p + c1 s + c2 s² + c3 s³, s ∈ [0, 1], with P'(0) = m0, P'(1) = m1. Its ω-component is
// split at its interior extrema into monotone pieces [s_k, s_k+1] (ω values y_k; the end values
// are exactly p[1], q[1], so that the half-open rule matches the neighbouring edges).
struct Edge {
  Vec2 p, c1 = Vec2::Zero(), c2 = Vec2::Zero(), c3 = Vec2::Zero();  // c: zero when straight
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

  // Appends every crossing with ω = omega (half-open rule on each monotone piece): its δ and
  // whether ω rises there along the edge.
  void cross(double omega, std::vector<std::pair<double, bool>>& xs) const {
    if (straight) {
      if ((p[1] > omega) != (q_[1] > omega))
        xs.emplace_back(p[0] + (omega - p[1]) * (q_[0] - p[0]) / (q_[1] - p[1]), q_[1] > p[1]);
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
      xs.emplace_back(delta_at(t), rising);
    }
  }

 private:
  Vec2 q_;
};

// The distance of x to the nearest edge of `box` (negative outside): the event of leaving it.
double box_margin(const Box& box, const Vec2& x) {
  return std::min(
      {x[0] - box.delta_lo, box.delta_hi - x[0], x[1] - box.omega_lo, box.omega_hi - x[1]});
}

// A saddle's eigenvalues (stable first, 1/s) and unit eigenvectors.
struct Saddle {
  std::array<double, 2> values;
  Vec2 stable, unstable;
};

// The saddle at the UEP u; throws Error when it is not one (degenerate or non-finite dynamics).
Saddle saddle_at(const TrmDynamics& dynamics, const Vec2& u) {
  const Eigen::Matrix2d j = dynamics.jacobian(u);
  if (!j.allFinite())
    throw Error("trm: the post-fault dynamics are not finite at the UEP (parameters overflow)");
  Eigen::EigenSolver<Eigen::Matrix2d> eig(j);
  const Eigen::Vector2d values = eig.eigenvalues().real();
  const int stable = values[0] < values[1] ? 0 : 1;
  const double ls = values[stable], lu = values[1 - stable];
  // Both rates must be resolvable against each other in double precision.
  if (!(ls < 0 && lu > 0 && std::max(-ls, lu) < 1e10 * std::min(-ls, lu)))
    throw Error(fmt::format(
        "trm: the UEP ({:.6g}, {:.6g}) is not a resolvable saddle of the post-fault dynamics "
        "(eigenvalues {:.3g} and {:.3g} 1/s)",
        u[0], u[1], values[0], values[1]));
  return {{ls, lu},
          eig.eigenvectors().col(stable).real().normalized(),
          eig.eigenvectors().col(1 - stable).real().normalized()};
}

// Where the branch's last step (a cubic Hermite segment) crosses the section δ ≡ δ_s (mod P) of
// the rotating orbits (they start on it, PeriodicOrbit::points.front()): ω there, if it does.
std::optional<double> section_omega(const ManifoldBranch& b, double delta_s, double period) {
  const size_t n = b.points.size();
  if (n < 3) return std::nullopt;  // the first step starts at the UEP (no time there)
  const Vec2 &p = b.points[n - 2], &q = b.points[n - 1];
  const double kp = std::floor((p[0] - delta_s) / period),
               kq = std::floor((q[0] - delta_s) / period);
  if (kp == kq) return std::nullopt;
  const double target = delta_s + period * std::max(kp, kq), h = b.times[n - 1] - b.times[n - 2];
  const Edge edge(p, q, {Vec2(h * b.velocities[n - 2]), Vec2(h * b.velocities[n - 1])});
  double lo = 0, hi = 1;
  const bool rising = q[0] > p[0];
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (lo + hi);
    ((edge.delta_at(m) < target) == rising ? lo : hi) = m;
  }
  return edge.omega_at(0.5 * (lo + hi));
}

// A branch this close to a rotating orbit at its section (relative to the orbit's ω there) stops:
// the orbit attracts it in reversed time (about 25-80x per turn near X_c = 0.3), so its further
// turns lie within the tracing error (about 1e-6 rad/s there) of the orbit, whose own traced curve
// bounds the LOS side. Their crossings would fall on the wrong side of the orbit's, and every line
// they cut would be bisected by simulation; the states between the last turn and the orbit take
// the fate of the last turn's orbit side (they settle on a neighbouring SEP: no LOS is lost).
constexpr double kOrbitContact = 1e-5;

// Branch `side` of the stable manifold of the saddle u (UEP `index`, shifted by `shift` periods),
// traced in reversed time until it leaves `box`, comes within equilibrium_radius of another of
// the `equilibria`, within kOrbitContact of one of the rotating `orbits`, or t_max passes.
ManifoldBranch trace_branch(const TrmDynamics& dynamics, const Box& box, const Vec2& u, int index,
                            int shift, int side, const std::vector<Vec2>& equilibria,
                            const std::vector<PeriodicOrbit>& orbits,
                            const std::array<Fate, 2>& unstable_fates, const TrmOptions& options) {
  const Saddle saddle = saddle_at(dynamics, u);
  const Vec2 v = saddle.stable;

  ManifoldBranch branch;
  branch.uep_index = index;
  branch.uep_shift = shift;
  branch.side = side;
  // The states left of the outward direction side·v leave along the unstable branch there.
  const Vec2 outward = side * v, left_normal(-outward[1], outward[0]);
  const bool plus_left = saddle.unstable.dot(left_normal) > 0;
  branch.left = unstable_fates[plus_left ? 0 : 1].shifted(shift);
  branch.right = unstable_fates[plus_left ? 1 : 0].shifted(shift);
  auto reversed = [&dynamics](const Vec2& x) -> Vec2 { return -dynamics.rhs(x); };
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
  auto leaves_box = [&box](double, const Vec2& x) { return box_margin(box, x); };
  bool over_budget = false, on_orbit = false;
  auto observe = [&](double t, const Vec2& x) {
    add(t, x);
    if (static_cast<long>(branch.points.size()) > kMaxBranchSteps) {
      over_budget = true;
      return false;
    }
    const double r2 = options.equilibrium_radius * options.equilibrium_radius;
    for (const Vec2& e : equilibria)
      if (e != u && (x[0] - e[0]) * (x[0] - e[0]) + (x[1] - e[1]) * (x[1] - e[1]) < r2)
        return false;
    for (const PeriodicOrbit& o : orbits) {
      if (o.sign == 0) continue;
      const double w = o.points.front()[1];
      const auto at = section_omega(branch, o.points.front()[0], *dynamics.period);
      if (at && std::abs(*at - w) <= kOrbitContact * std::abs(w)) {
        on_orbit = true;
        return false;
      }
    }
    return true;
  };
  const auto end = internal::integrate_field(reversed, start, 0.0, options.t_max, options.ode,
                                             {leaves_box}, observe);
  if (over_budget)
    throw Error(fmt::format(
        "trm: a boundary branch needs more than {} integration steps: the post-fault dynamics are "
        "too stiff to trace (eigenvalues at the UEP {:.3g} and {:.3g} 1/s)",
        kMaxBranchSteps, saddle.values[0], saddle.values[1]));
  if (end.event == 0) {
    branch.end = ManifoldBranch::End::kBox;
    // The event is located to 1e-12 s; put the end on the box edge it crossed.
    add(end.t, Vec2(std::clamp(end.x[0], box.delta_lo, box.delta_hi),
                    std::clamp(end.x[1], box.omega_lo, box.omega_hi)));
  } else {
    branch.end = on_orbit            ? ManifoldBranch::End::kOrbit
                 : end.observer_stop ? ManifoldBranch::End::kEquilibrium
                                     : ManifoldBranch::End::kTimeLimit;
  }
  return branch;
}

// One turn of a Poincaré map from x (on its section) back to the section, recording the turn's
// trajectory in `record` when given; false when the turn fails.
using OrbitTurn = std::function<bool(Vec2& x, PeriodicOrbit* record)>;

// Poincaré iteration x ← turn(x) from x until the section coordinate x[c] changes by at most
// kOrbitTol (relative) in one turn; then the orbit, one turn from on_section(x) recorded. Empty
// when a turn fails, or the contraction is too slow to converge within kOrbitPeriods turns.
std::optional<PeriodicOrbit> iterate_to_orbit(Vec2 x, int c, const OrbitTurn& turn,
                                              const std::function<void(Vec2&)>& on_section) {
  constexpr int kOrbitPeriods = 400;
  constexpr double kOrbitTol = 1e-8;  // relative change per turn at convergence (rtol 1e-10)
  constexpr double kSlowContraction = 0.98;
  double change = INFINITY;
  for (int k = 0; k < kOrbitPeriods; ++k) {
    const double before = x[c];
    if (!turn(x, nullptr)) return std::nullopt;
    const double next = std::abs(x[c] - before);
    // Too slow a contraction to converge within the turns left: no orbit to report.
    if (k >= 40 && next < 1e-3 * std::abs(x[c]) && next > kSlowContraction * change)
      return std::nullopt;
    change = next;
    if (change <= kOrbitTol * std::abs(x[c])) {
      PeriodicOrbit orbit;
      on_section(x);
      if (!turn(x, &orbit)) return std::nullopt;
      return orbit;
    }
  }
  return std::nullopt;
}

// Appends (t, x) and f(x) to `record`, when given.
void record_point(PeriodicOrbit* record, double t, const Vec2& x, const internal::Field2& f) {
  if (!record) return;
  record->points.push_back(x);
  record->times.push_back(t);
  record->velocities.push_back(f(x));
}

// An observer appending every step to `record` (none without one), up to kMaxBranchSteps.
internal::StepObserver2 record_steps(PeriodicOrbit* record, const internal::Field2& f) {
  if (!record) return {};
  return [record, f](double t, const Vec2& y) {
    record_point(record, t, y, f);
    return static_cast<long>(record->points.size()) < kMaxBranchSteps;
  };
}

// Poincaré iteration in the direction `time_sign` (+1 forward, −1 reversed) from (δ_s, omega0):
// the rotating orbit it converges to (kept as one traced period), if any, within kOrbitPeriods
// turns without ω reaching 0 or running beyond 1.5 |omega0|.
std::optional<PeriodicOrbit> find_orbit(const TrmDynamics& dynamics, double omega0, int time_sign,
                                        const TrmOptions& options) {
  const int sign = omega0 > 0 ? 1 : -1;
  const double delta_ref = dynamics.sep[0];
  const internal::Field2 f = [&dynamics, time_sign](const Vec2& x) -> Vec2 {
    return time_sign * dynamics.rhs(x);
  };
  const double step = *dynamics.period * sign * time_sign;  // δ advance per turn
  // One turn from x; false if ω reaches 0 or leaves the plausible range first.
  const OrbitTurn turn = [&](Vec2& x, PeriodicOrbit* record) {
    const double target = x[0] + step;
    auto reached = [&](double, const Vec2& y) { return (target - y[0]) * sign * time_sign; };
    auto stalls = [&](double, const Vec2& y) { return y[1] * sign; };
    auto runs_away = [&](double, const Vec2& y) { return 1.5 * std::abs(omega0) - std::abs(y[1]); };
    record_point(record, 0.0, x, f);
    const auto end =
        internal::integrate_field(f, x, 0.0, options.t_max, options.ode,
                                  {reached, stalls, runs_away}, record_steps(record, f));
    if (end.event != 0) return false;
    x = end.x;
    record_point(record, end.t, x, f);
    return true;
  };
  auto orbit = iterate_to_orbit(Vec2(delta_ref, omega0), 1, turn,
                                [delta_ref](Vec2& x) { x[0] = delta_ref; });
  if (orbit) orbit->sign = sign;
  return orbit;
}

// A closed orbit about the SEP that the reversed flow from SEP + (r, 0) converges to (an
// unstable limit cycle of the forward flow: the boundary of A), by Poincaré iteration on the
// half-line {x2 = x2_s, x1 > x1_s}; empty when the reversed trajectory leaves `box`, stops
// winding about the SEP, or does not converge.
std::optional<PeriodicOrbit> find_closed_orbit(const TrmDynamics& dynamics, const Box& box,
                                               double r, const TrmOptions& options) {
  const Vec2 sep = dynamics.sep;
  const internal::Field2 f = [&dynamics](const Vec2& x) -> Vec2 { return -dynamics.rhs(x); };
  auto crosses = [&sep](double, const Vec2& y) { return y[1] - sep[1]; };
  auto leaves_box = [&box](double, const Vec2& x) { return box_margin(box, x); };
  // Half a turn: from one crossing of x2 = x2_s to the next, which must be on the other side.
  auto half = [&](Vec2& x, double& t, PeriodicOrbit* record, int side) {
    const auto end = internal::integrate_field(f, x, t, t + options.t_max, options.ode,
                                               {crosses, leaves_box}, record_steps(record, f));
    if (end.event != 0 || (end.x[0] - sep[0]) * side <= 0) return false;
    x = end.x;
    t = end.t;
    record_point(record, t, x, f);
    return true;
  };
  const OrbitTurn turn = [&](Vec2& x, PeriodicOrbit* record) {
    double t = 0;
    record_point(record, t, x, f);
    return half(x, t, record, -1) && half(x, t, record, 1);
  };
  Vec2 x = sep + Vec2(r, 0.0);
  const double v = f(x)[1];
  if (!(v != 0 && std::isfinite(v))) return std::nullopt;
  x[1] += std::copysign(1e-9 * r, v);  // just past the section, the way the flow crosses it
  auto orbit = iterate_to_orbit(x, 0, turn, [](Vec2&) {});
  if (orbit) orbit->sign = 0;
  return orbit;
}

}  // namespace

const char* branch_end_name(ManifoldBranch::End end) {
  using End = ManifoldBranch::End;
  static constexpr EnumNames<End, 4> kNames{{{End::kBox, "box"},
                                             {End::kEquilibrium, "equilibrium"},
                                             {End::kTimeLimit, "time limit"},
                                             {End::kOrbit, "orbit"}}};
  return enum_name(kNames, end);
}

void TrmOptions::validate(const char* where) const {
  auto check = [where](const char* field, double value, double lo, double hi, const char* unit,
                       bool open_lo) {
    const bool ok = std::isfinite(value) && (open_lo ? value > lo : value >= lo) && value <= hi;
    if (!ok)
      throw Error(fmt::format("{}: {} must be a finite number in {}{:g}, {:g}] {}, got {:g}", where,
                              field, open_lo ? "(" : "[", lo, hi, unit, value));
  };
  check("delta_left", delta_left, 0, kMaxBoxDelta, "rad", true);
  check("delta_right", delta_right, 0, kMaxBoxDelta, "rad", true);
  check("omega_lo", omega_lo, -kMaxBoxOmega, kMaxBoxOmega, "rad/s", false);
  check("omega_hi", omega_hi, -kMaxBoxOmega, kMaxBoxOmega, "rad/s", false);
  if (!(omega_lo < 0 && 0 < omega_hi))
    throw Error(fmt::format(
        "{}: the box must contain the SEP: omega_lo < 0 < omega_hi rad/s, got {:g} and {:g}", where,
        omega_lo, omega_hi));
  check("trace_margin_delta", trace_margin_delta, 0, kMaxBoxDelta, "rad", false);
  check("trace_margin_omega", trace_margin_omega, 0, kMaxBoxOmega, "rad/s", false);
  check("epsilon", epsilon, 0, 1e-3, "rad", true);
  check("t_max", t_max, 0, 1e3, "s", true);
  check("equilibrium_radius", equilibrium_radius, 0, 1, "rad", true);
  ode.validate(where);
}

StabilityDomain::StabilityDomain(const Box& box, const Box& trace_box, TrmDynamics dynamics,
                                 std::vector<Vec2> ueps, std::vector<ManifoldBranch> branches,
                                 std::vector<PeriodicOrbit> orbits,
                                 const ClassifyOptions& classify_options)
    : box_(box),
      trace_box_(trace_box),
      dynamics_(std::move(dynamics)),
      ueps_(std::move(ueps)),
      branches_(std::move(branches)),
      orbits_(std::move(orbits)),
      classify_(classify_options) {
  // Edge k (points k → k + 1) is Hermite where both times are finite, else straight.
  auto tangents_of = [](const std::vector<Vec2>& points, const std::vector<double>& times,
                        const std::vector<Vec2>& velocities) {
    std::vector<Tangents> out;
    const bool hermite = times.size() == points.size() && velocities.size() == points.size();
    for (size_t i = 0; i + 1 < points.size(); ++i) {
      Tangents m{Vec2::Zero(), Vec2::Zero()};
      if (hermite && std::isfinite(times[i]) && std::isfinite(times[i + 1])) {
        const double h = times[i + 1] - times[i];
        m = {Vec2(h * velocities[i]), Vec2(h * velocities[i + 1])};
      }
      out.push_back(m);
    }
    return out;
  };
  // Branches of one side of one UEP are period shifts of one trajectory from the same start:
  // label lines with the copy traced furthest (longest reversed time), which contains the others.
  for (const ManifoldBranch& b : branches_) {
    const bool longest = std::none_of(branches_.begin(), branches_.end(), [&](const auto& o) {
      return &o != &b && o.uep_index == b.uep_index && o.side == b.side &&
             o.times.size() == o.points.size() && b.times.size() == b.points.size() &&
             (o.times.back() > b.times.back() ||
              (o.times.back() == b.times.back() && o.uep_shift > b.uep_shift));
    });
    if (longest)
      curves_.push_back({b.points, tangents_of(b.points, b.times, b.velocities), b.left, b.right});
  }
  const Fate los{true, 0}, in_a{false, 0};
  for (const PeriodicOrbit& o : orbits_) {
    Curve c{o.points, tangents_of(o.points, o.times, o.velocities), {}, {}};
    if (o.sign != 0) {
      // Travelling towards +δ, the left of the curve is above it: LOS lies beyond (|ω| larger).
      const double delta_direction = o.points.back()[0] > o.points.front()[0] ? 1.0 : -1.0;
      (o.sign * delta_direction > 0 ? c.left : c.right) = los;
    } else {
      // A counter-clockwise closed curve has its inside on its left (shoelace sign).
      double twice_area = 0;
      for (size_t i = 0; i + 1 < o.points.size(); ++i)
        twice_area += o.points[i][0] * o.points[i + 1][1] - o.points[i + 1][0] * o.points[i][1];
      c.left = twice_area > 0 ? in_a : los;
      c.right = twice_area > 0 ? los : in_a;
    }
    curves_.push_back(std::move(c));
  }
  curves_omega_lo_ = INFINITY;
  curves_omega_hi_ = -INFINITY;
  for (const Curve& c : curves_)
    for (size_t k = 0; k < c.points.size(); ++k) {
      // A Hermite segment stays within its control polygon's hull.
      double y[3] = {c.points[k][1], c.points[k][1], c.points[k][1]};
      if (k + 1 < c.points.size()) {
        y[1] = c.points[k][1] + c.tangents[k][0][1] / 3.0;
        y[2] = c.points[k + 1][1] - c.tangents[k][1][1] / 3.0;
      }
      curves_omega_lo_ = std::min({curves_omega_lo_, y[0], y[1], y[2]});
      curves_omega_hi_ = std::max({curves_omega_hi_, y[0], y[1], y[2]});
    }
}

Outcome StabilityDomain::simulate(const Vec2& x) const {
  if (++simulations_ > kDomainSimulationBudget)
    throw Error(fmt::format(
        "trm: the traced boundary leaves more than {} trajectories to simulate (arcs of lines "
        "whose ends disagree; traced with margins {:g} rad and {:g} rad/s about the box): the "
        "domain is not resolved; narrow the box's omega range (omega_lo, omega_hi)",
        kDomainSimulationBudget, box_.delta_lo - trace_box_.delta_lo,
        box_.omega_lo - trace_box_.omega_lo));
  return dynamics_.classify(x, classify_);
}

Fate StabilityDomain::uncrossed_fate(double omega, double delta) const {
  // Above (below) every curve, the states of the box form one connected set without boundary.
  const int side = curves_.empty() || omega > curves_omega_hi_ ? 1
                   : omega < curves_omega_lo_                  ? 0
                                                               : -1;
  if (side >= 0 && uncrossed_[side]) return *uncrossed_[side];
  const Outcome o = simulate({delta, omega});
  const Fate f{!o.settled, o.sep_index};
  if (side >= 0) uncrossed_[side] = f;
  return f;
}

std::vector<std::vector<StabilityDomain::Crossing>> StabilityDomain::crossings(
    const std::vector<double>& omegas) const {
  LYAPKIT_ASSERT(std::is_sorted(omegas.begin(), omegas.end()));
  std::vector<std::vector<Crossing>> out(omegas.size());
  std::vector<std::pair<double, bool>> xs;
  for (const Curve& c : curves_) {
    for (size_t k = 0; k + 1 < c.points.size(); ++k) {
      const Vec2& p = c.points[k];
      const Vec2& q = c.points[k + 1];
      // A Hermite segment stays within its control polygon's hull.
      const double y1 = p[1] + c.tangents[k][0][1] / 3.0, y2 = q[1] - c.tangents[k][1][1] / 3.0;
      const double lo = std::min({p[1], q[1], y1, y2}), hi = std::max({p[1], q[1], y1, y2});
      auto i =
          static_cast<size_t>(std::lower_bound(omegas.begin(), omegas.end(), lo) - omegas.begin());
      if (i == omegas.size() || omegas[i] > hi) continue;
      const Edge edge(p, q, c.tangents[k]);
      for (; i < omegas.size() && omegas[i] <= hi; ++i) {
        xs.clear();
        edge.cross(omegas[i], xs);
        for (const auto& [delta, rising] : xs)
          // Rising along the curve, the states right of the crossing are on its right.
          out[i].push_back(rising ? Crossing{delta, c.left, c.right}
                                  : Crossing{delta, c.right, c.left});
      }
    }
  }
  return out;
}

DomainLine StabilityDomain::line(double omega, bool verify) const {
  return label(std::move(crossings({omega})[0]), omega, verify);
}

std::vector<StabilityDomain::Crossing> StabilityDomain::ordered(std::vector<Crossing> xs) const {
  // One period about the SEP; without a periodic first state, the box's δ range.
  const bool periodic = dynamics_.period.has_value();
  const double period = periodic ? *dynamics_.period : box_.delta_hi - box_.delta_lo;
  const double x0 = periodic ? dynamics_.sep[0] - 0.5 * period : box_.delta_lo;
  // Fates are period-equivariant: the state δ − Pm ends on SEP k − m when δ ends on SEP k.
  // Without a period, crossings outside the box's δ range are dropped.
  std::vector<Crossing> kept;
  for (Crossing& c : xs) {
    const int m = static_cast<int>(std::floor((c.delta - x0) / period));
    if (!periodic && m != 0) continue;
    c.delta -= period * m;
    c.below = shift(c.below, -m);
    c.above = shift(c.above, -m);
    kept.push_back(c);
  }
  std::sort(kept.begin(), kept.end(),
            [](const Crossing& a, const Crossing& b) { return a.delta < b.delta; });
  std::vector<Crossing> unique;
  for (const Crossing& c : kept)
    if (unique.empty() || c.delta - unique.back().delta >= kSameCrossing ||
        c.below != unique.back().below || c.above != unique.back().above)
      unique.push_back(c);
  if (periodic && unique.size() > 1 &&
      unique.front().delta + period - unique.back().delta < kSameCrossing &&
      shift(unique.front().below, 1) == unique.back().below &&
      shift(unique.front().above, 1) == unique.back().above)
    unique.pop_back();

  // Two crossings closer than kSwapWidth may be out of order by tracing error (a ribbon of A
  // thinner than that): give such pairs the order under which the fewest arcs have ends that
  // disagree (all orders tried for up to kMaxSwapPairs pairs).
  const size_t n = unique.size();
  auto agree = [](const MaybeFate& a, const MaybeFate& b) { return !a || !b || *a == *b; };
  auto disagreements = [&] {
    int bad = 0;
    for (size_t i = 0; i < n; ++i)
      bad += !agree(unique[i].above, i + 1 < n  ? unique[i + 1].below
                                     : periodic ? shift(unique[0].below, 1)
                                                : MaybeFate());
    return bad;
  };
  std::vector<size_t> pairs;
  for (size_t i = 0; i + 1 < n; ++i)
    if (unique[i + 1].delta - unique[i].delta < kSwapWidth &&
        (pairs.empty() || pairs.back() + 1 < i))
      pairs.push_back(i);
  if (!pairs.empty() && pairs.size() <= kMaxSwapPairs) {
    auto swap_fates = [&](unsigned mask) {
      for (size_t k = 0; k < pairs.size(); ++k)
        if (mask >> k & 1u) {
          std::swap(unique[pairs[k]].below, unique[pairs[k] + 1].below);
          std::swap(unique[pairs[k]].above, unique[pairs[k] + 1].above);
        }
    };
    unsigned best = 0;
    int fewest = disagreements();
    for (unsigned mask = 1; fewest > 0 && mask < (1u << pairs.size()); ++mask) {
      swap_fates(mask);
      const int bad = disagreements();
      swap_fates(mask);
      if (bad < fewest) {
        fewest = bad;
        best = mask;
      }
    }
    swap_fates(best);
  }
  return unique;
}

int StabilityDomain::lines_missing_crossings(int lines) const {
  LYAPKIT_ASSERT(lines > 0);
  const bool periodic = dynamics_.period.has_value();
  std::vector<double> omegas;
  for (int i = 0; i < lines; ++i)
    omegas.push_back(box_.omega_lo + (box_.omega_hi - box_.omega_lo) * (i + 0.5) / lines);
  auto xs = crossings(omegas);
  int missing = 0;
  for (auto& x : xs) {
    const std::vector<Crossing> c = ordered(std::move(x));
    const size_t n = c.size();
    for (size_t i = 0; i < n && (periodic || i + 1 < n); ++i) {
      const bool last = i + 1 == n;
      const MaybeFate next = last ? shift(c[0].below, 1) : c[i + 1].below;
      const double width = (last ? c[0].delta + *dynamics_.period : c[i + 1].delta) - c[i].delta;
      if (c[i].above && next && *c[i].above != *next && width > kMissedCrossingWidth) {
        ++missing;
        break;
      }
    }
  }
  return missing;
}

DomainLine StabilityDomain::label(std::vector<Crossing> xs, double omega, bool verify) const {
  DomainLine line;
  // One period about the SEP; without a periodic first state, the box's δ range.
  const bool periodic = dynamics_.period.has_value();
  const double period = periodic ? *dynamics_.period : box_.delta_hi - box_.delta_lo;
  const double x0 = periodic ? dynamics_.sep[0] - 0.5 * period : box_.delta_lo;
  const std::vector<Crossing> unique = ordered(std::move(xs));

  auto fate_at = [&](double delta) {
    ++line.simulations;
    const Outcome o = simulate({delta, omega});
    return Fate{!o.settled, o.sep_index};
  };
  std::vector<Arc> arcs;
  // Appends [a, b) given the fates just inside its ends, bisecting by simulation if they differ.
  std::function<void(double, Fate, double, Fate)> resolve = [&](double a, Fate fa, double b,
                                                                Fate fb) {
    if (fa == fb) {
      arcs.push_back({a, b, fa});
      return;
    }
    const double m = 0.5 * (a + b);
    if (b - a <= kResolveWidth || line.simulations >= kLineSimulationBudget) {
      arcs.push_back({a, m, fa});
      arcs.push_back({m, b, fb});
      return;
    }
    const Fate fm = fate_at(m);
    resolve(a, fa, m, fm);
    resolve(m, fm, b, fb);
  };
  // An arc with a known fate at one end only has it throughout; with none, it is simulated.
  auto arc = [&](double a, const MaybeFate& fa, double b, const MaybeFate& fb) {
    if (!fa && !fb) {
      const Fate f = fate_at(0.5 * (a + b));
      return resolve(a, f, b, f);
    }
    resolve(a, fa ? *fa : *fb, b, fb ? *fb : *fa);
  };
  if (unique.empty()) {
    // No boundary: one fate throughout, which period-equivariance allows only for LOS (a line
    // the tracing missed entirely fails the verification below); without a period, the fate of
    // the states above or below every curve.
    arcs.push_back(
        {x0, x0 + period, periodic ? Fate{true, 0} : uncrossed_fate(omega, x0 + 0.5 * period)});
  } else if (periodic) {
    for (size_t i = 0; i < unique.size(); ++i) {
      const bool last = i + 1 == unique.size();
      const double b = last ? unique.front().delta + period : unique[i + 1].delta;
      arc(unique[i].delta, unique[i].above, b,
          last ? shift(unique.front().below, 1) : unique[i + 1].below);
    }
  } else {
    // The line's ends carry no fate: the arcs next to them take their crossing's.
    arc(x0, std::nullopt, unique.front().delta, unique.front().below);
    for (size_t i = 0; i + 1 < unique.size(); ++i)
      arc(unique[i].delta, unique[i].above, unique[i + 1].delta, unique[i + 1].below);
    arc(unique.back().delta, unique.back().above, x0 + period, std::nullopt);
  }
  auto merge = [](std::vector<Arc>& v) {
    std::vector<Arc> out;
    for (const Arc& a : v)
      if (!out.empty() && out.back().fate == a.fate && out.back().hi == a.lo)
        out.back().hi = a.hi;
      else if (a.hi > a.lo)
        out.push_back(a);
    v = std::move(out);
  };
  merge(arcs);
  // The widest LOS arc must lose synchronism when simulated: where its midpoint settles, a pair
  // of crossings was missed, and the arc is resolved around that midpoint.
  while (verify) {
    int widest = -1;
    for (size_t k = 0; k < arcs.size(); ++k)
      if (arcs[k].fate.los &&
          (widest < 0 || arcs[k].hi - arcs[k].lo > arcs[widest].hi - arcs[widest].lo))
        widest = static_cast<int>(k);
    if (widest < 0) break;
    const Arc los = arcs[static_cast<size_t>(widest)];
    const double m = 0.5 * (los.lo + los.hi);
    ++line.simulations;
    const Outcome o = simulate({m, omega});
    if (!o.settled) {
      line.widest_los = widest;
      line.widest_los_outcome = o;
      break;
    }
    const Fate fm{false, o.sep_index};
    std::vector<Arc> tail(arcs.begin() + widest + 1, arcs.end());
    arcs.resize(static_cast<size_t>(widest));
    // Budget spent, or an arc the bisection cannot split (it would halve it without end): the
    // simulated fate stands.
    if (line.simulations >= kLineSimulationBudget || los.hi - los.lo <= kResolveWidth) {
      arcs.push_back({los.lo, los.hi, fm});
    } else {
      resolve(los.lo, los.fate, m, fm);
      resolve(m, fm, los.hi, los.fate);
    }
    arcs.insert(arcs.end(), tail.begin(), tail.end());
    merge(arcs);
  }
  line.arcs = std::move(arcs);
  return line;
}

Intervals StabilityDomain::part_of_a(const DomainLine& line) const {
  Intervals out;
  // Basin k is A + Pk: an arc ending on SEP k, moved by −Pk, is part of A.
  const double period = dynamics_.period.value_or(0.0);
  for (const Arc& a : line.arcs) {
    if (a.fate.los) continue;
    const double lo = std::max(a.lo - period * a.fate.sep, box_.delta_lo);
    const double hi = std::min(a.hi - period * a.fate.sep, box_.delta_hi);
    if (lo < hi) out.emplace_back(lo, hi);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Intervals StabilityDomain::slice(double omega) const {
  if (!(omega >= box_.omega_lo && omega <= box_.omega_hi)) return {};
  return part_of_a(line(omega, false));
}

bool StabilityDomain::contains(const Vec2& x) const {
  if (!box_.contains(x)) return false;
  for (const auto& [lo, hi] : slice(x[1]))
    if (x[0] >= lo && x[0] < hi) return true;
  return false;
}

double StabilityDomain::area(int rows) const {
  LYAPKIT_ASSERT(rows > 1);
  auto length = [&](const DomainLine& line) {
    double sum = 0;
    for (const auto& [lo, hi] : part_of_a(line)) sum += hi - lo;
    return sum;
  };
  // Nodes on both sides of the SEP's ω, so that the line through the SEP (always in A) is one of
  // them, and the cells' midpoints: all labelled in one pass over the curves.
  const double span = box_.omega_hi - box_.omega_lo, w = sep()[1];
  const int below =
      std::clamp(static_cast<int>(std::lround(rows * (w - box_.omega_lo) / span)), 1, rows - 1);
  std::vector<double> grid;
  for (int i = 0; i < 2 * below; ++i)
    grid.push_back(w + (box_.omega_lo - w) * (1.0 - 0.5 * i / below));
  for (int i = 0; i <= 2 * (rows - below); ++i)
    grid.push_back(w + (box_.omega_hi - w) * 0.5 * i / (rows - below));
  auto xs = crossings(grid);
  std::vector<double> lengths(grid.size());
  for (size_t i = 0; i < grid.size(); ++i)
    lengths[i] = length(label(std::move(xs[i]), grid[i], false));
  double coarse = 0;
  for (size_t i = 0; i + 2 < grid.size(); i += 2)
    coarse += 0.5 * (grid[i + 2] - grid[i]) * (lengths[i] + lengths[i + 2]);
  const double abs_tol = kAreaAbsTol * coarse;
  // Trapezoid on [a, b] against its halves; refined where they disagree.
  std::function<double(double, double, double, double, double, double, int)> cell =
      [&](double a, double la, double m, double lm, double b, double lb, int depth) {
        const double t1 = 0.5 * (b - a) * (la + lb), t2 = 0.25 * (b - a) * (la + 2 * lm + lb);
        if (depth >= kAreaDepth || std::abs(t2 - t1) <= std::max(kAreaRelTol * t2, abs_tol))
          return t2;
        const double m1 = 0.5 * (a + m), m2 = 0.5 * (m + b);
        return cell(a, la, m1, length(line(m1, false)), m, lm, depth + 1) +
               cell(m, lm, m2, length(line(m2, false)), b, lb, depth + 1);
      };
  double area = 0;
  for (size_t i = 0; i + 2 < grid.size(); i += 2)
    area += cell(grid[i], lengths[i], grid[i + 1], lengths[i + 1], grid[i + 2], lengths[i + 2], 0);
  return area;
}

namespace {

// The box of `options` about the SEP, and the trace box around it.
std::pair<Box, Box> trm_boxes(const Vec2& sep, const TrmOptions& options) {
  const Box box{sep[0] - options.delta_left, sep[0] + options.delta_right, options.omega_lo,
                options.omega_hi};
  const Box trace{
      box.delta_lo - options.trace_margin_delta, box.delta_hi + options.trace_margin_delta,
      box.omega_lo - options.trace_margin_omega, box.omega_hi + options.trace_margin_omega};
  return {box, trace};
}

// Classification that resolves the SEP's basin, whose size is about `gap` (the distance to the
// nearest other equilibrium), and its settling (a_sep: the Jacobian there). Throws Error when
// the SEP is damped too lightly or too heavily; `lighter` and `heavier` end those messages.
ClassifyOptions domain_classification(const Eigen::Matrix2d& a_sep, double gap,
                                      const std::string& lighter, const std::string& heavier) {
  ClassifyOptions classify_options;
  classify_options.capture_radius = std::min(classify_options.capture_radius, 0.2 * gap);
  // ... and near a saddle-node the SEP's decay rate (half the Jacobian's trace) is slow.
  const double decay = -0.5 * a_sep.trace();
  if (decay > 0) classify_options.t_max = std::max(classify_options.t_max, 10.0 / decay);
  const double omega_n = std::sqrt(std::max(0.0, a_sep.determinant()));
  if (!(decay > 0) || classify_options.t_max * omega_n > kMaxSettlePhase)
    throw Error(fmt::format(
        "trm: the SEP is too lightly damped to classify trajectories (decay rate {:.3g} 1/s, "
        "natural frequency {:.3g} rad/s: settling takes about {:.3g} rad of oscillation, more "
        "than {:g}){}",
        decay, omega_n, classify_options.t_max * omega_n, kMaxSettlePhase, lighter));
  if (decay > kMaxDampingRatio * omega_n)
    throw Error(fmt::format(
        "trm: the SEP is too heavily damped to trace its domain (damping ratio {:.3g}, more than "
        "{:g}: the stable manifolds follow the slow manifold too closely){}",
        decay / omega_n, kMaxDampingRatio, heavier));
  return classify_options;
}

// Traces the domain of dynamics.sep: both branches of each UEP (and, with a period, of its copy
// one period left), the rotating orbits (with a period) and a closed orbit about the SEP.
// equilibria: every equilibrium in the trace box (branches stop near them); gap: the SEP's
// distance to the nearest.
StabilityDomain trace_domain(TrmDynamics dynamics, const std::vector<Vec2>& ueps,
                             const std::vector<Vec2>& equilibria, const Box& box, const Box& trace,
                             double gap, const ClassifyOptions& classify_options,
                             const TrmOptions& options) {
  // LOS lies beyond any rotating orbit; the repelling ones bound basins (and stop the branches
  // that converge onto them). They attract in reversed time: look for one from the trace box's top
  // and bottom.
  std::vector<PeriodicOrbit> orbits;
  if (dynamics.period)
    for (double omega0 : {trace.omega_hi, trace.omega_lo})
      if (auto orbit = find_orbit(dynamics, omega0, -1, options))
        orbits.push_back(std::move(*orbit));
  TrmOptions trace_options = options;
  trace_options.equilibrium_radius = std::min(options.equilibrium_radius, 0.1 * gap);
  const double offset = std::min(1e-5, 1e-2 * gap);
  std::vector<ManifoldBranch> branches;
  for (size_t i = 0; i < ueps.size(); ++i) {
    // The fates of the UEP's two unstable branches give the fates on both sides of its stable
    // manifold (and, shifted, of every shifted copy's).
    const Saddle saddle = saddle_at(dynamics, ueps[i]);
    std::array<Fate, 2> unstable;
    for (int k = 0; k < 2; ++k) {
      const Outcome o = dynamics.classify(ueps[i] + (k == 0 ? 1 : -1) * offset * saddle.unstable,
                                          classify_options);
      unstable[k] = Fate{!o.settled, o.sep_index};
    }
    // With a period, ∂A holds the stable manifolds of the UEPs on both sides of the SEP: u and
    // u − P (for the GFL model the neighbours δ_u, δ_u − 2π).
    const std::vector<int> shifts = dynamics.period ? std::vector<int>{-1, 0} : std::vector<int>{0};
    for (int k : shifts)
      for (int side : {1, -1})
        branches.push_back(trace_branch(
            dynamics, trace, ueps[i] + Vec2(dynamics.period.value_or(0.0) * k, 0.0),
            static_cast<int>(i), k, side, equilibria, orbits, unstable, trace_options));
  }
  // A repelling closed orbit about the SEP bounds A: the reversed flow from the SEP goes to it.
  if (auto orbit =
          find_closed_orbit(dynamics, trace, 10 * classify_options.capture_radius, options))
    orbits.push_back(std::move(*orbit));
  return StabilityDomain(box, trace, std::move(dynamics), ueps, std::move(branches),
                         std::move(orbits), classify_options);
}

// Retraces with wider trace margins (both doubled, at least to the defaults, within their
// bounds), at most this many times, while the traced curves miss crossings of the box's lines;
// kProbeLines lines of the box are checked for a missed crossing.
constexpr int kMaxTraceWidenings = 3;
constexpr int kProbeLines = 64;

// The domain `trace` gives for `options`, or for wider trace margins where those miss fewer
// crossings: a branch that leaves a too small trace box and would come back into the box's lines
// is followed further. A retrace that fails (a branch beyond kMaxBranchSteps) keeps the last one.
StabilityDomain widened(const TrmOptions& options,
                        const std::function<StabilityDomain(const TrmOptions&)>& trace) {
  // A branch that left the trace box among the box's lines (through a δ edge, or through an ω
  // edge without margin) would cross them again, unless it was winding onto a rotating orbit
  // (its later turns only approach the orbit); a missed crossing also shows on a probe line.
  const auto gaps = [](const StabilityDomain& d) {
    auto along_orbit = [&d](double w) {
      return std::any_of(d.orbits().begin(), d.orbits().end(), [w](const PeriodicOrbit& o) {
        const auto [lo, hi] =
            std::minmax_element(o.points.begin(), o.points.end(),
                                [](const Vec2& a, const Vec2& b) { return a[1] < b[1]; });
        return o.sign != 0 && w >= (*lo)[1] && w <= (*hi)[1];
      });
    };
    int n = d.lines_missing_crossings(kProbeLines);
    for (const ManifoldBranch& b : d.boundary()) {
      const double w = b.points.back()[1];
      n += b.end == ManifoldBranch::End::kBox && w >= d.box().omega_lo && w <= d.box().omega_hi &&
           !along_orbit(w);
    }
    return n;
  };
  StabilityDomain domain = trace(options);
  int missing = gaps(domain);
  TrmOptions wider = options;
  for (int k = 0; k < kMaxTraceWidenings && missing > 0; ++k) {
    const TrmOptions defaults;
    const double delta =
        std::min(std::max(2 * wider.trace_margin_delta, defaults.trace_margin_delta), kMaxBoxDelta);
    const double omega =
        std::min(std::max(2 * wider.trace_margin_omega, defaults.trace_margin_omega), kMaxBoxOmega);
    if (delta == wider.trace_margin_delta && omega == wider.trace_margin_omega) break;
    wider.trace_margin_delta = delta;
    wider.trace_margin_omega = omega;
    try {
      StabilityDomain next = trace(wider);
      const int next_missing = gaps(next);
      if (next_missing < missing) {
        domain = std::move(next);
        missing = next_missing;
      }
    } catch (const Error&) {
      break;
    }
  }
  return domain;
}

// Every equilibrium Newton finds from a kUepStarts × kUepStarts grid over one period of the
// first state about the SEP (over the trace box without a period) and the trace box's range of
// the second, without repeats; with a period, each is reduced to (δ_s − P/2, δ_s + P/2].
std::vector<Vec2> find_equilibria(const System& system, const TrmDynamics& d, const Box& trace) {
  constexpr double kSameEquilibrium = 1e-8;  // relative distance of one equilibrium found twice
  const double lo0 = d.period ? d.sep[0] - 0.5 * *d.period : trace.delta_lo;
  const double span0 = d.period ? *d.period : trace.delta_hi - trace.delta_lo;
  const double span1 = trace.omega_hi - trace.omega_lo;
  std::vector<Vec2> found;
  for (int i = 0; i < kUepStarts; ++i)
    for (int j = 0; j < kUepStarts; ++j) {
      const Eigen::Vector2d guess(lo0 + span0 * (i + 0.5) / kUepStarts,
                                  trace.omega_lo + span1 * (j + 0.5) / kUepStarts);
      const auto x = newton_equilibrium(system, guess);
      if (!x) continue;
      Vec2 e((*x)[0], (*x)[1]);
      if (d.period) e[0] -= *d.period * std::ceil((e[0] - d.sep[0]) / *d.period - 0.5);
      const bool repeated = std::any_of(found.begin(), found.end(), [&](const Vec2& f) {
        return (f - e).norm() <= kSameEquilibrium * (1.0 + e.norm());
      });
      if (!repeated) found.push_back(e);
    }
  return found;
}

// The domain of `scenario`'s post-fault SEP traced for `options` (see trm). A stage in the swing
// form (eq. (3): the built-in GFL) has its UEP in closed form, δ_u = θ1 + π − asin(P_m/P_e).
StabilityDomain trace_scenario(const FaultScenario& scenario, const TrmOptions& options) {
  options.validate("trm");
  if (scenario.dimension() != 2)
    throw Error(fmt::format("trm: trajectory reversing needs a 2-state model, {} has {} states",
                            scenario.stage(Stage::kPostFault).name(), scenario.dimension()));
  const System& post = scenario.stage(Stage::kPostFault);
  if (post.states()[1].period)
    throw Error(fmt::format(
        "trm: {}: only the first state may be periodic (its second state '{}' has a period)",
        post.name(), post.states()[1].name));
  TrmDynamics dynamics = trm_dynamics(scenario);
  const Vec2 sep = dynamics.sep;
  if (!(options.omega_lo < sep[1] && sep[1] < options.omega_hi))
    throw Error(fmt::format(
        "trm: the box must contain the SEP: omega_lo < {:g} < omega_hi ({}), got {:g} and {:g}",
        sep[1], post.states()[1].name, options.omega_lo, options.omega_hi));
  const auto [box, trace] = trm_boxes(sep, options);
  // The UEPs are the saddles among the equilibria (det J < 0); with a period, one period's, in
  // (δ_s, δ_s + P]. Branches stop near every equilibrium (and its period shifts) in the box.
  const std::optional<SwingForm> form = post.swing_form();
  std::vector<Vec2> ueps, found, equilibria;
  double gap = INFINITY;
  if (form) {
    ueps = {Vec2(form->theta1 + kPi - std::asin(form->Pm / form->Pe), 0.0)};
    found = {sep, ueps[0]};
    gap = std::abs(ueps[0][0] - sep[0]);
    if (!(gap >= kMinEquilibriumGap))
      throw Error(fmt::format(
          "trm: the SEP and UEP are only {:.3g} rad apart (1 - P_m/P_e = {:.3g}): too close to "
          "the saddle-node to resolve the domain (needs >= {:g} rad)",
          gap, 1.0 - form->Pm / form->Pe, kMinEquilibriumGap));
  } else {
    found = find_equilibria(post, dynamics, trace);
    for (const Vec2& e : found) {
      if ((e - sep).norm() <= 1e-8 * (1.0 + sep.norm())) continue;  // the SEP itself
      gap = std::min(gap, (e - sep).norm());
      if (dynamics.jacobian(e).determinant() < 0)
        ueps.push_back(dynamics.period && e[0] <= sep[0] ? Vec2(e[0] + *dynamics.period, e[1]) : e);
    }
    std::sort(ueps.begin(), ueps.end(), [](const Vec2& a, const Vec2& b) { return a[0] < b[0]; });
    if (!(gap >= kMinEquilibriumGap))
      throw Error(fmt::format(
          "trm: {}: the SEP and the nearest other equilibrium are only {:.3g} apart: too close "
          "to the saddle-node to resolve the domain (needs >= {:g})",
          post.name(), gap, kMinEquilibriumGap));
  }
  if (dynamics.period) {
    const double p = *dynamics.period;
    for (const Vec2& e : found) {
      const int k_lo = static_cast<int>(std::floor((trace.delta_lo - e[0]) / p));
      const int k_hi = static_cast<int>(std::ceil((trace.delta_hi - e[0]) / p));
      for (int k = k_lo; k <= k_hi; ++k)
        if (e[0] + p * k > trace.delta_lo && e[0] + p * k < trace.delta_hi)
          equilibria.emplace_back(e[0] + p * k, e[1]);
    }
  } else {
    equilibria = found;
  }
  const ClassifyOptions classify_options =
      domain_classification(dynamics.jacobian(sep), gap, form ? "; raise Kp or lower Ki" : "",
                            form ? "; lower Kp or raise Ki" : "");
  return trace_domain(std::move(dynamics), ueps, equilibria, box, trace, gap, classify_options,
                      options);
}

}  // namespace

TrmDynamics trm_dynamics(const FaultScenario& scenario) {
  const auto kept = std::make_shared<const FaultScenario>(scenario);
  const System* system = &kept->stage(Stage::kPostFault);
  const Eigen::VectorXd sep = kept->post_fault_equilibrium();
  TrmDynamics d;
  d.jacobian = [kept, system](const Vec2& x) -> Eigen::Matrix2d {
    return system->jacobian(Eigen::VectorXd(x));
  };
  if (const std::optional<SwingForm> form = system->swing_form()) {
    d.rhs = [form = *form](const Vec2& x) {
      const auto f = form.rhs(x[0], x[1]);
      return Vec2(f[0], f[1]);
    };
    d.classify = [form = *form, delta = sep[0]](const Vec2& x, const ClassifyOptions& o) {
      return internal::classify_swing(form, delta, x, o);
    };
  } else {
    d.rhs = [kept, system](const Vec2& x) {
      Vec2 dx;
      system->rhs(x.data(), dx.data());
      return dx;
    };
    d.classify = [kept, system, sep](const Vec2& x, const ClassifyOptions& o) {
      return classify(*system, sep, Eigen::VectorXd(x), o);
    };
  }
  d.sep = Vec2(sep[0], sep[1]);
  d.period = system->states()[0].period;
  return d;
}

StabilityDomain trm(const FaultScenario& scenario, const TrmOptions& options) {
  return widened(options, [&scenario](const TrmOptions& o) { return trace_scenario(scenario, o); });
}

}  // namespace lyapkit

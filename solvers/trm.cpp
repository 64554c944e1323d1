#include "solvers/trm.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "lib/error.h"
#include "lib/units.h"

namespace lyapkit {

namespace {

using Intervals = std::vector<std::pair<double, double>>;

// Two crossings (mod 2π) closer than this with the same fates are one curve traced twice (the
// branches of δ_u and δ_u − 2π are 2π shifts of each other); rad, above the tracing error.
constexpr double kSameCrossing = 1e-7;
// Crossings closer than this (rad) may be out of order by tracing error.
constexpr double kSwapWidth = 1e-6;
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

// A saddle's eigenvalues (stable first, 1/s) and unit eigenvectors.
struct Saddle {
  std::array<double, 2> values;
  Vec2 stable, unstable;
};

// The saddle at the UEP u; throws Error when it is not one (degenerate or non-finite dynamics).
Saddle saddle_at(const StageModel& stage, const Vec2& u) {
  const Eigen::Matrix2d j = stage.jacobian(u);
  if (!j.allFinite())
    throw Error("trm: the post-fault dynamics are not finite at the UEP (parameters overflow)");
  Eigen::EigenSolver<Eigen::Matrix2d> eig(j);
  const Eigen::Vector2d values = eig.eigenvalues().real();
  const int stable = values[0] < values[1] ? 0 : 1;
  const double ls = values[stable], lu = values[1 - stable];
  // Both rates must be resolvable against each other in double precision.
  if (!(ls < 0 && lu > 0 && std::max(-ls, lu) < 1e10 * std::min(-ls, lu)))
    throw Error(fmt::format(
        "trm: the UEP at {:.6g} rad is not a resolvable saddle of the post-fault dynamics "
        "(eigenvalues {:.3g} and {:.3g} 1/s)",
        u[0], values[0], values[1]));
  return {{ls, lu},
          eig.eigenvectors().col(stable).real().normalized(),
          eig.eigenvectors().col(1 - stable).real().normalized()};
}

ManifoldBranch trace_branch(const StageModel& stage, const Box& box, double uep, int shift,
                            int side, const std::vector<double>& equilibria,
                            const std::array<Fate, 2>& unstable_fates, const TrmOptions& options) {
  const Vec2 u(uep, 0.0);
  const Saddle saddle = saddle_at(stage, u);
  const Vec2 v = saddle.stable;

  ManifoldBranch branch;
  branch.uep_shift = shift;
  branch.side = side;
  // The states left of the outward direction side·v leave along the unstable branch there.
  const Vec2 outward = side * v, left_normal(-outward[1], outward[0]);
  const bool plus_left = saddle.unstable.dot(left_normal) > 0;
  branch.left = unstable_fates[plus_left ? 0 : 1].shifted(shift);
  branch.right = unstable_fates[plus_left ? 1 : 0].shifted(shift);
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
  bool over_budget = false;
  auto observe = [&](double t, const Vec2& x) {
    add(t, x);
    if (static_cast<long>(branch.points.size()) > kMaxBranchSteps) {
      over_budget = true;
      return false;
    }
    const double r2 = options.equilibrium_radius * options.equilibrium_radius;
    for (double e : equilibria)
      if (e != uep && (x[0] - e) * (x[0] - e) + x[1] * x[1] < r2) return false;
    return true;
  };
  const auto end =
      integrate(reversed, start, 0.0, options.t_max, options.ode, {leaves_box}, observe);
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
    branch.end =
        end.observer_stop ? ManifoldBranch::End::kEquilibrium : ManifoldBranch::End::kTimeLimit;
  }
  return branch;
}

// Poincaré iteration in the direction `time_sign` (+1 forward, −1 reversed) from (δ_ref, omega0):
// the rotating orbit it converges to (kept as one traced period), if any, within kOrbitPeriods
// turns without ω reaching 0 or running beyond 1.5 |omega0|.
std::optional<RotatingOrbit> find_orbit(const StageModel& stage, double delta_ref, double omega0,
                                        int time_sign, const TrmOptions& options) {
  constexpr int kOrbitPeriods = 400;
  constexpr double kOrbitTol = 1e-8;  // relative change of ω per turn at convergence (rtol 1e-10)
  constexpr double kSlowContraction = 0.98;
  const int sign = omega0 > 0 ? 1 : -1;
  auto f = [&stage, time_sign](const Vec2& x) -> Vec2 { return time_sign * stage.rhs(x); };
  const double step = 2 * kPi * sign * time_sign;  // δ advance per turn
  // One turn from x; false if ω reaches 0 or leaves the plausible range first.
  auto turn = [&](Vec2& x, RotatingOrbit* record) {
    const double target = x[0] + step;
    auto reached = [&](double, const Vec2& y) { return (target - y[0]) * sign * time_sign; };
    auto stalls = [&](double, const Vec2& y) { return y[1] * sign; };
    auto runs_away = [&](double, const Vec2& y) { return 1.5 * std::abs(omega0) - std::abs(y[1]); };
    double t0 = 0;
    StepObserver observe;
    if (record) {
      record->points = {x};
      record->times = {0.0};
      record->velocities = {f(x)};
      observe = [&](double t, const Vec2& y) {
        record->points.push_back(y);
        record->times.push_back(t);
        record->velocities.push_back(f(y));
        return static_cast<long>(record->points.size()) < kMaxBranchSteps;
      };
    }
    const auto end =
        integrate(f, x, t0, options.t_max, options.ode, {reached, stalls, runs_away}, observe);
    if (end.event != 0) return false;
    x = end.x;
    if (record) {
      record->points.push_back(x);
      record->times.push_back(end.t);
      record->velocities.push_back(f(x));
    }
    return true;
  };
  Vec2 x(delta_ref, omega0);
  double change = INFINITY;
  for (int k = 0; k < kOrbitPeriods; ++k) {
    const double before = x[1];
    if (!turn(x, nullptr)) return std::nullopt;
    const double next = std::abs(x[1] - before);
    // Too slow a contraction to converge within the turns left: no orbit to report.
    if (k >= 40 && next < 1e-3 * std::abs(x[1]) && next > kSlowContraction * change)
      return std::nullopt;
    change = next;
    if (change <= kOrbitTol * std::abs(x[1])) {
      RotatingOrbit orbit;
      orbit.sign = sign;
      x[0] = delta_ref;
      if (!turn(x, &orbit)) return std::nullopt;
      return orbit;
    }
  }
  return std::nullopt;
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

void TrmOptions::validate() const {
  auto check = [](const char* field, double value, double lo, double hi, const char* unit,
                  bool open_lo) {
    const bool ok = std::isfinite(value) && (open_lo ? value > lo : value >= lo) && value <= hi;
    if (!ok)
      throw Error(fmt::format("trm: {} must be a finite number in {}{:g}, {:g}] {}, got {:g}",
                              field, open_lo ? "(" : "[", lo, hi, unit, value));
  };
  check("delta_left", delta_left, 0, kMaxBoxDelta, "rad", true);
  check("delta_right", delta_right, 0, kMaxBoxDelta, "rad", true);
  check("omega_lo", omega_lo, -kMaxBoxOmega, kMaxBoxOmega, "rad/s", false);
  check("omega_hi", omega_hi, -kMaxBoxOmega, kMaxBoxOmega, "rad/s", false);
  if (!(omega_lo < 0 && 0 < omega_hi))
    throw Error(fmt::format(
        "trm: the box must contain the SEP: omega_lo < 0 < omega_hi rad/s, got {:g} and {:g}",
        omega_lo, omega_hi));
  check("trace_margin_delta", trace_margin_delta, 0, kMaxBoxDelta, "rad", false);
  check("trace_margin_omega", trace_margin_omega, 0, kMaxBoxOmega, "rad/s", false);
  check("epsilon", epsilon, 0, 1e-3, "rad", true);
  check("t_max", t_max, 0, 1e3, "s", true);
  check("equilibrium_radius", equilibrium_radius, 0, 1, "rad", true);
  ode.validate("trm");
}

StabilityDomain::StabilityDomain(const Box& box, const Box& trace_box, const StageModel& stage,
                                 double sep_delta, double uep_delta,
                                 std::vector<ManifoldBranch> branches,
                                 std::vector<RotatingOrbit> orbits,
                                 const ClassifyOptions& classify_options)
    : box_(box),
      trace_box_(trace_box),
      stage_(stage),
      sep_(sep_delta),
      uep_(uep_delta),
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
  // Branches of one side are 2π shifts of one trajectory from the same start: label lines with
  // the copy traced furthest (longest reversed time), which contains the others.
  for (const ManifoldBranch& b : branches_) {
    const bool longest = std::none_of(branches_.begin(), branches_.end(), [&](const auto& o) {
      return &o != &b && o.side == b.side && o.times.size() == o.points.size() &&
             b.times.size() == b.points.size() &&
             (o.times.back() > b.times.back() ||
              (o.times.back() == b.times.back() && o.uep_shift > b.uep_shift));
    });
    if (longest)
      curves_.push_back({b.points, tangents_of(b.points, b.times, b.velocities), b.left, b.right});
  }
  for (const RotatingOrbit& o : orbits_) {
    Curve c{o.points, tangents_of(o.points, o.times, o.velocities), {}, {}, o.sign};
    c.delta_direction = o.points.back()[0] > o.points.front()[0] ? 1.0 : -1.0;
    curves_.push_back(std::move(c));
  }
}

Outcome StabilityDomain::simulate(const Vec2& x) const {
  if (++simulations_ > kDomainSimulationBudget)
    throw Error(fmt::format(
        "trm: the traced boundary leaves more than {} trajectories to simulate: the domain is not "
        "resolved (widen trace_margin_delta / trace_margin_omega)",
        kDomainSimulationBudget));
  return classify(stage_, sep_, x, classify_);
}

std::vector<std::vector<StabilityDomain::Crossing>> StabilityDomain::crossings(
    const std::vector<double>& omegas) const {
  LYAPKIT_ASSERT(std::is_sorted(omegas.begin(), omegas.end()));
  std::vector<std::vector<Crossing>> out(omegas.size());
  std::vector<std::pair<double, bool>> xs;
  const Fate los{true, 0};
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
        for (const auto& [delta, rising] : xs) {
          if (c.orbit_sign != 0) {
            // W rises through ω where ω and δ advance together along the curve; the states
            // right of the crossing are beyond the orbit where sign·W' < 0.
            const double slope = rising ? c.delta_direction : -c.delta_direction;
            if (c.orbit_sign * slope < 0)
              out[i].push_back({delta, std::nullopt, los});
            else
              out[i].push_back({delta, los, std::nullopt});
          } else {
            // Rising along the outward curve, the states right of the crossing are on its right.
            out[i].push_back(rising ? Crossing{delta, c.left, c.right}
                                    : Crossing{delta, c.right, c.left});
          }
        }
      }
    }
  }
  return out;
}

DomainLine StabilityDomain::line(double omega, bool verify) const {
  return label(std::move(crossings({omega})[0]), omega, verify);
}

DomainLine StabilityDomain::label(std::vector<Crossing> xs, double omega, bool verify) const {
  DomainLine line;
  const double period = 2 * kPi, x0 = sep_ - kPi;
  using MaybeFate = std::optional<Fate>;
  auto shift = [](const MaybeFate& f, int k) { return f ? MaybeFate(f->shifted(k)) : f; };
  // Fates are 2π-equivariant: the state δ − 2πm ends on SEP k − m when δ ends on SEP k.
  for (Crossing& c : xs) {
    const int m = static_cast<int>(std::floor((c.delta - x0) / period));
    c.delta -= period * m;
    c.below = shift(c.below, -m);
    c.above = shift(c.above, -m);
  }
  std::sort(xs.begin(), xs.end(),
            [](const Crossing& a, const Crossing& b) { return a.delta < b.delta; });
  std::vector<Crossing> unique;
  for (const Crossing& c : xs)
    if (unique.empty() || c.delta - unique.back().delta >= kSameCrossing ||
        c.below != unique.back().below || c.above != unique.back().above)
      unique.push_back(c);
  if (unique.size() > 1 && unique.front().delta + period - unique.back().delta < kSameCrossing &&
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
      bad += !agree(unique[i].above, i + 1 < n ? unique[i + 1].below : shift(unique[0].below, 1));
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
    // No boundary: one fate throughout, which 2π-equivariance allows only for LOS (a line the
    // tracing missed entirely fails the verification below).
    arcs.push_back({x0, x0 + period, Fate{true, 0}});
  } else {
    for (size_t i = 0; i < unique.size(); ++i) {
      const bool last = i + 1 == unique.size();
      const double b = last ? unique.front().delta + period : unique[i + 1].delta;
      arc(unique[i].delta, unique[i].above, b,
          last ? shift(unique.front().below, 1) : unique[i + 1].below);
    }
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
    if (line.simulations >= kLineSimulationBudget) {
      arcs.push_back({los.lo, los.hi, fm});  // budget spent: the simulated fate stands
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
  // Basin k is A + 2πk: an arc ending on SEP k, moved by −2πk, is part of A.
  for (const Arc& a : line.arcs) {
    if (a.fate.los) continue;
    const double lo = std::max(a.lo - 2 * kPi * a.fate.sep, box_.delta_lo);
    const double hi = std::min(a.hi - 2 * kPi * a.fate.sep, box_.delta_hi);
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
  // Nodes on both sides of ω = 0, so that the line through the SEP (always in A) is one of
  // them, and the cells' midpoints: all labelled in one pass over the curves.
  const double span = box_.omega_hi - box_.omega_lo;
  const int below =
      std::clamp(static_cast<int>(std::lround(rows * -box_.omega_lo / span)), 1, rows - 1);
  std::vector<double> grid;
  for (int i = 0; i < 2 * below; ++i) grid.push_back(box_.omega_lo * (1.0 - 0.5 * i / below));
  for (int i = 0; i <= 2 * (rows - below); ++i)
    grid.push_back(box_.omega_hi * 0.5 * i / (rows - below));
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

StabilityDomain trm(const GflModel& model, const TrmOptions& options) {
  options.validate();
  const double sep = model.sep_delta(), uep = model.uep_delta();
  const StageModel& stage = model.stage(Stage::kPostFault);
  const double gap = std::abs(uep - sep);
  if (!(gap >= kMinEquilibriumGap))
    throw Error(fmt::format(
        "trm: the SEP and UEP are only {:.3g} rad apart (1 - P_m/P_e = {:.3g}): too close to the "
        "saddle-node to resolve the domain (needs >= {:g} rad)",
        gap, 1.0 - stage.Pm / stage.Pe, kMinEquilibriumGap));
  const Box box{sep - options.delta_left, sep + options.delta_right, options.omega_lo,
                options.omega_hi};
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
  TrmOptions trace_options = options;
  trace_options.equilibrium_radius = std::min(options.equilibrium_radius, 0.1 * gap);
  // Classification near the SEP must stay well inside its basin, whose size is about the gap.
  ClassifyOptions classify_options;
  classify_options.capture_radius = std::min(classify_options.capture_radius, 0.2 * gap);
  // ... and near a saddle-node the SEP's decay rate (half the Jacobian's trace) is slow.
  const double decay = -0.5 * stage.jacobian({sep, 0.0}).trace();
  if (decay > 0) classify_options.t_max = std::max(classify_options.t_max, 10.0 / decay);
  const double omega_n = std::sqrt(std::max(0.0, stage.jacobian({sep, 0.0}).determinant()));
  if (!(decay > 0) || classify_options.t_max * omega_n > kMaxSettlePhase)
    throw Error(fmt::format(
        "trm: the SEP is too lightly damped to classify trajectories (decay rate {:.3g} 1/s, "
        "natural frequency {:.3g} rad/s: settling takes about {:.3g} rad of oscillation, more "
        "than {:g}); raise Kp or lower Ki",
        decay, omega_n, classify_options.t_max * omega_n, kMaxSettlePhase));
  if (decay > kMaxDampingRatio * omega_n)
    throw Error(fmt::format(
        "trm: the SEP is too heavily damped to trace its domain (damping ratio {:.3g}, more than "
        "{:g}: the stable manifolds follow the slow manifold too closely); lower Kp or raise Ki",
        decay / omega_n, kMaxDampingRatio));
  // The fates of the UEP's two unstable branches give the fates on both sides of its stable
  // manifold (and, shifted, of every UEP's).
  const Saddle saddle = saddle_at(stage, {uep, 0.0});
  const double offset = std::min(1e-5, 1e-2 * gap);
  std::array<Fate, 2> unstable;
  for (int k = 0; k < 2; ++k) {
    const Outcome o =
        classify(stage, sep, Vec2(uep, 0.0) + (k == 0 ? 1 : -1) * offset * saddle.unstable,
                 classify_options);
    unstable[k] = Fate{!o.settled, o.sep_index};
  }
  // ∂A is the union of the stable manifolds of the UEPs on it: the neighbours δ_u, δ_u − 2π.
  std::vector<ManifoldBranch> branches;
  for (int k : {-1, 0})
    for (int side : {1, -1})
      branches.push_back(trace_branch(stage, trace, uep + 2 * kPi * k, k, side, equilibria,
                                      unstable, trace_options));
  // LOS lies beyond any rotating orbit; the repelling ones bound basins. They attract in
  // reversed time: look for one from the trace box's top and bottom.
  std::vector<RotatingOrbit> orbits;
  for (double omega0 : {trace.omega_hi, trace.omega_lo})
    if (auto orbit = find_orbit(stage, sep, omega0, -1, options))
      orbits.push_back(std::move(*orbit));
  return StabilityDomain(box, trace, stage, sep, uep, std::move(branches), std::move(orbits),
                         classify_options);
}

}  // namespace lyapkit

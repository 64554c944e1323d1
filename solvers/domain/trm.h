// Exact stability domain of the SEP by trajectory reversing (TRM, paper §III.A, SPEC §2) of
// any 2-state system: the built-in GFL model or the post-fault stage of a FaultScenario. The
// boundary is the union of the stable manifolds of the UEPs (saddles) on it, traced by
// integrating the reversed system (4) from each UEP along its stable eigenvector, and of the
// closed orbits about the SEP that the reversed flow from the SEP converges to (the limit cycle
// of a reversed van der Pol oscillator). Which basin lies on each side of a traced branch is
// known from the fates of the UEP's unstable branches, so every line x2 = c is cut into arcs of
// known fate without closing the curves along a box. Where the first state is periodic (δ of a
// PLL or a machine, SPEC §8 `periodic`), the basin of the SEP shifted by k periods is A shifted.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lib/system.h"
#include "lib/units.h"
#include "solvers/flow/classify.h"
#include "solvers/flow/integrator.h"

namespace lyapkit {

// An axis-aligned box in absolute coordinates: δ in rad, ω in rad/s (for a model file: its
// first and second state, each in its unit).
struct Box {
  double delta_lo, delta_hi, omega_lo, omega_hi;
  bool contains(const Vec2& x) const {
    return x[0] >= delta_lo && x[0] <= delta_hi && x[1] >= omega_lo && x[1] <= omega_hi;
  }
};

// Largest box extents accepted (rad, rad/s): far beyond any PLL state of interest.
inline constexpr double kMaxBoxDelta = 100.0, kMaxBoxOmega = 1000.0;
// Work bound of one traced branch (accepted steps); a stiffer system is refused.
inline constexpr long kMaxBranchSteps = 200000;
// Closest SEP–UEP distance (rad) at which the domain is still resolved: nearer a saddle-node
// the domain is smaller than the tracing and classification tolerances can follow.
inline constexpr double kMinEquilibriumGap = 1e-3;
// Most trajectories one domain may simulate to settle arcs (about 0.5 ms each): beyond it the
// traced curves leave too much open, and the domain is reported unresolved (Error).
inline constexpr long kDomainSimulationBudget = 10000;
// Most SEP oscillations (radians of ω_n·t) one classification may need to settle: a lighter
// damped SEP makes every simulation minutes long, and the domain is refused (Error).
inline constexpr double kMaxSettlePhase = 2e4;
// Largest damping ratio ζ = decay rate / natural frequency of the SEP whose domain is traced:
// beyond it the stable manifolds hug the slow manifold too closely to follow (Error).
inline constexpr double kMaxDampingRatio = 10.0;

struct TrmOptions {
  // Box relative to the SEP: δ ∈ [δ_s − delta_left, δ_s + delta_right], ω ∈ [omega_lo, omega_hi]
  // (for a model file: its first state about the SEP's, its second state absolute).
  double delta_left = 3.0 * kPi;             // rad
  double delta_right = 5.0 * kPi;            // rad
  double omega_lo = -40.0, omega_hi = 40.0;  // rad/s
  // The manifolds are traced in the box widened by these margins, so that a branch that dips
  // out of the box (they oscillate as they descend) and comes back is still followed. A
  // crossing missed by the tracing shows as an arc whose two ends disagree, and such arcs are
  // classified by simulation; trm() retraces with wider margins (StabilityDomain::trace_box())
  // when a branch left the trace box among the box's lines or a line misses a crossing. A dip
  // beyond a margin chosen smaller than its default is not seen.
  double trace_margin_delta = 4.0 * kPi;  // rad
  double trace_margin_omega = 30.0;       // rad/s
  double epsilon = 1e-7;                  // start offset from the UEP along the stable eigenvector
  double t_max = 100.0;                   // s of reversed time per branch
  double equilibrium_radius = 1e-3;  // a branch ending this close to an equilibrium stops there
  // Each traced step is interpolated by the cubic Hermite polynomial through its end points and
  // their velocities; max_step bounds that interpolant's error.
  OdeOptions ode{1e-10, 1e-12, 4e-3, 1e-4, 1e-12};

  // Throws Error naming the field (with units) when an option is out of range (ode:
  // OdeOptions::validate).
  void validate(const char* where) const;
};

// Where a state ends (SPEC §2): settles on SEP k (δ_s + kP, P the period of the first state; k = 0
// without one), or loss of synchronism (for a non-periodic model: does not settle on the SEP).
struct Fate {
  bool los = false;
  int sep = 0;  // k, when not LOS
  Fate shifted(int k) const { return los ? *this : Fate{false, sep + k}; }
  bool operator==(const Fate& o) const { return los == o.los && (los || sep == o.sep); }
  bool operator!=(const Fate& o) const { return !(*this == o); }
};

// One branch of a UEP's stable manifold, ordered from the UEP outward (reversed time).
struct ManifoldBranch {
  int uep_index = 0;  // which of the domain's UEPs (StabilityDomain::ueps)
  int uep_shift = 0;  // the UEP is that one shifted by uep_shift periods (δ_u + 2π·uep_shift)
  int side = 1;       // +1 / −1 along the stable eigenvector
  std::vector<Vec2> points;
  // Optional, parallel to `points`: the reversed time (s) of each point and dx/dt of the
  // reversed system there; NaN time for the UEP. A segment between two points with finite
  // times is the cubic Hermite interpolant of the trajectory; others are straight. Left empty,
  // the branch is a polyline.
  std::vector<double> times;
  std::vector<Vec2> velocities;
  // kOrbit: converged onto a rotating orbit (its further turns follow the orbit's curve).
  enum class End { kBox, kEquilibrium, kTimeLimit, kOrbit } end = End::kBox;
  // Fates of the states just left and right of the branch, looking outward from the UEP: those
  // of the UEP's unstable branches on either side.
  Fate left, right;
};
const char* branch_end_name(ManifoldBranch::End end);

// A periodic orbit, one period of the trajectory, Hermite-interpolated like a branch (points,
// reversed-or-forward times, velocities d/dt along the traced direction). Either rotating
// (sign ±1): ω = W(δ), W(δ + 2π) = W(δ) ≠ 0, the states beyond it (ω > W > 0, or ω < W < 0)
// rotate for ever (LOS) and those on the SEPs' side may settle; or closed about the SEP (sign 0):
// its inside is A and the states outside it do not settle on the SEP (labelled LOS).
struct PeriodicOrbit {
  int sign = 1;  // sign of ω on a rotating orbit; 0 for a closed orbit about the SEP
  std::vector<Vec2> points;
  std::vector<double> times;
  std::vector<Vec2> velocities;
};

// A δ-interval [lo, hi) of one line ω = c (rad) whose states share one fate.
struct Arc {
  double lo, hi;
  Fate fate;
};

// One line ω = c cut into arcs over one 2π period (over the box's δ range when the first state is
// not periodic), with what it cost.
struct DomainLine {
  std::vector<Arc> arcs;  // sorted, contiguous, spanning exactly one period (or the box)
  int simulations = 0;    // trajectories simulated to settle arcs the curves left open
  // The widest LOS arc (index into arcs, −1 if none) and the simulated outcome of its
  // midpoint, which loses synchronism.
  int widest_los = -1;
  Outcome widest_los_outcome;
};

// The dynamics a domain is traced for: a 2-state field (the post-fault stage), its Jacobian, its
// SEP, the period of the first state (if periodic), and the simulated fate of a state.
struct TrmDynamics {
  std::function<Vec2(const Vec2&)> rhs;
  std::function<Eigen::Matrix2d(const Vec2&)> jacobian;
  // Simulated fate of x (absolute states): classify (solvers/flow/classify.h; its swing kernel for
  // the GFL stage).
  std::function<Outcome(const Vec2& x, const ClassifyOptions&)> classify;
  Vec2 sep = Vec2::Zero();
  std::optional<double> period;  // of the first state
};

// The domain A of the SEP, reported inside a box.
class StabilityDomain {
 public:
  // box: where results are reported; trace_box ⊇ box: where the branches were traced;
  // dynamics: those whose SEP is given, for the simulations that check arcs; ueps: the saddles
  // whose branches are given (ManifoldBranch::uep_index).
  StabilityDomain(const Box& box, const Box& trace_box, TrmDynamics dynamics,
                  std::vector<Vec2> ueps, std::vector<ManifoldBranch> branches,
                  std::vector<PeriodicOrbit> orbits = {},
                  const ClassifyOptions& classify_options = {});

  const Box& box() const { return box_; }
  const Box& trace_box() const { return trace_box_; }
  const Vec2& sep() const { return dynamics_.sep; }
  // The UEPs whose stable manifolds were traced (for a periodic first state: one period's, in
  // (δ_s, δ_s + P]).
  const std::vector<Vec2>& ueps() const { return ueps_; }
  // The first state's period; empty when it is not periodic.
  const std::optional<double>& period() const { return dynamics_.period; }
  // Both branches of each UEP u and, with a periodic first state, of u − P (for the GFL model
  // the four branches of the neighbouring UEPs δ_u and δ_u − 2π, SPEC §2), each traced until it
  // leaves the trace box or converges onto a rotating orbit.
  const std::vector<ManifoldBranch>& boundary() const { return branches_; }
  // Periodic orbits found: rotating ones above and below the SEPs (LOS lies beyond each), and a
  // closed one about the SEP (A is its inside).
  const std::vector<PeriodicOrbit>& orbits() const { return orbits_; }

  // The line ω = omega over one period: arcs between the curves' crossings, each with the fate
  // its bounding curves give; an arc whose two ends disagree (a crossing the tracing missed),
  // a line without crossings, and the widest LOS arc are settled by simulation.
  // verify = false skips the simulation of the widest LOS arc (area and membership).
  DomainLine line(double omega, bool verify = true) const;
  // Whether x (absolute δ, ω) lies in A (and in the box).
  bool contains(const Vec2& x) const;
  // A ∩ {ω = omega} inside the box's δ range, as sorted disjoint δ-intervals (rad); empty for
  // ω outside the box.
  std::vector<std::pair<double, double>> slice(double omega) const;
  // Area of A inside the box (rad²/s; for a model file the product of its states' units):
  // trapezoid rule on `rows` lines (one through the SEP),
  // each cell refined where it does not resolve A (a small domain between two lines, a tip).
  double area(int rows = 2000) const;
  // How many of `lines` lines evenly spaced over the box's ω range have an arc wider than 1e-3
  // rad whose two ends disagree: a crossing the tracing missed (a branch left the trace box
  // before it crossed the line again). Found without simulation.
  int lines_missing_crossings(int lines) const;
  // Simulated fate of x under the stage's dynamics (SPEC §2). Throws Error once the domain
  // has simulated kDomainSimulationBudget trajectories (not thread-safe: counts them).
  Outcome simulate(const Vec2& x) const;

 private:
  // One traced branch or orbit as Hermite/straight edges, with the fates on its sides where they
  // are known (an orbit's: LOS beyond it; the other side's comes from the next crossing).
  struct Curve {
    std::vector<Vec2> points;
    std::vector<std::array<Vec2, 2>> tangents;
    std::optional<Fate> left, right;
  };
  struct Crossing {
    double delta;
    std::optional<Fate> below, above;  // fates just left (δ−) and right (δ+), when known
  };
  // Crossings of each line in `omegas` (ascending), in one pass over the curves' edges.
  std::vector<std::vector<Crossing>> crossings(const std::vector<double>& omegas) const;
  // The crossings of one line reduced to one period (the box's δ range without a period),
  // sorted, without repeats, the near pairs put in their most consistent order.
  std::vector<Crossing> ordered(std::vector<Crossing> xs) const;
  // The arcs of the line ω = omega with these crossings (see line()).
  DomainLine label(std::vector<Crossing> xs, double omega, bool verify) const;
  // A ∩ line inside the box's δ range, sorted.
  std::vector<std::pair<double, double>> part_of_a(const DomainLine& line) const;

  // The fate of a line ω = omega that no curve crosses, for a non-periodic first state, by
  // simulating its state at delta; above (uncrossed_[1]) or below (uncrossed_[0]) every curve
  // the states form one connected set without boundary: one simulation each, kept.
  Fate uncrossed_fate(double omega, double delta) const;

  Box box_, trace_box_;
  TrmDynamics dynamics_;
  std::vector<Vec2> ueps_;
  std::vector<ManifoldBranch> branches_;
  std::vector<PeriodicOrbit> orbits_;
  std::vector<Curve> curves_;
  double curves_omega_lo_ = 0, curves_omega_hi_ = 0;  // ω range of every curve's points
  ClassifyOptions classify_;
  mutable long simulations_ = 0;  // all simulate() calls so far, against the budget
  mutable std::optional<Fate> uncrossed_[2];
};

// The post-fault stage of a 2-state scenario as TRM dynamics about its SEP (the domain keeps a
// copy of the scenario); a stage in the swing form (System::swing_form: the built-in GFL) runs
// its closed form and classify's swing kernel.
TrmDynamics trm_dynamics(const FaultScenario& scenario);

// Most Newton starts of the UEP search of a System's domain (kUepStarts per state, on a grid).
inline constexpr int kUepStarts = 24;

// The domain of the post-fault SEP of a 2-state scenario (the built-in GFL model, gfl_scenario,
// or a model file, SPEC §8). Its UEPs are the saddles found by Newton from a kUepStarts ×
// kUepStarts grid over one period of the first state about the SEP (over the box without a
// periodic state) and the trace box's range of the second; for a stage in the swing form the one
// UEP δ_u = θ1 + π − asin(P_m/P_e) (eq. (3)) and its period shifts. Fates are those of classify
// (solvers/flow/classify.h). Where the traced curves miss crossings of the box's lines, it traces
// again with both trace margins doubled (at least to their defaults, within kMaxBoxDelta /
// kMaxBoxOmega, at most 3 times). Throws Error for invalid options, a scenario that has not 2
// states or a periodic second state, a box (omega_lo, omega_hi) that does not hold the SEP's
// second state, when the SEP and the nearest other equilibrium are closer than
// kMinEquilibriumGap (too near a saddle-node to resolve), when a branch needs more than
// kMaxBranchSteps (too stiff), or the SEP is damped so lightly that settling takes more than
// kMaxSettlePhase radians of its oscillation, or so heavily that its damping ratio exceeds
// kMaxDampingRatio.
StabilityDomain trm(const FaultScenario& scenario, const TrmOptions& options = {});

}  // namespace lyapkit

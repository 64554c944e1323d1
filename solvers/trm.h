// Exact stability domain of the SEP by trajectory reversing (TRM, paper §III.A, SPEC §2):
// the boundary is the union of the stable manifolds of the UEPs on it, traced by integrating
// the reversed system (4) from each UEP along its stable eigenvector.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "lib/model.h"
#include "lib/units.h"
#include "solvers/integrator.h"

namespace lyapkit {

// An axis-aligned box in absolute coordinates: δ in rad, ω in rad/s.
struct Box {
  double delta_lo, delta_hi, omega_lo, omega_hi;
  bool contains(const Vec2& x) const {
    return x[0] >= delta_lo && x[0] <= delta_hi && x[1] >= omega_lo && x[1] <= omega_hi;
  }
};

// Largest box extents accepted (rad, rad/s): far beyond any PLL state of interest.
inline constexpr double kMaxBoxDelta = 100.0, kMaxBoxOmega = 1000.0;

struct TrmOptions {
  // Box relative to the SEP: δ ∈ [δ_s − delta_left, δ_s + delta_right], ω ∈ [omega_lo, omega_hi].
  double delta_left = 3.0 * kPi;             // rad
  double delta_right = 5.0 * kPi;            // rad
  double omega_lo = -40.0, omega_hi = 40.0;  // rad/s
  // The manifolds are traced in the box widened by these margins, so that a branch that dips
  // out of the box (they oscillate as they descend) and comes back is still followed.
  double trace_margin_delta = 2.0 * kPi;  // rad
  double trace_margin_omega = 30.0;       // rad/s
  double epsilon = 1e-7;                  // start offset from the UEP along the stable eigenvector
  double t_max = 100.0;                   // s of reversed time per branch
  double equilibrium_radius = 1e-3;  // a branch ending this close to an equilibrium stops there
  // Each traced step is interpolated by the cubic Hermite polynomial through its end points and
  // their velocities; max_step bounds that interpolant's error.
  OdeOptions ode{1e-10, 1e-12, 4e-3, 1e-4, 1e-12};
};

// One branch of a UEP's stable manifold, ordered from the UEP outward (reversed time).
struct ManifoldBranch {
  int uep_shift = 0;  // the UEP is δ_u + 2π·uep_shift
  int side = 1;       // +1 / −1 along the stable eigenvector
  std::vector<Vec2> points;
  // Optional, parallel to `points`: the reversed time (s) of each point and dx/dt of the
  // reversed system there; NaN time for the UEP. A segment between two points with finite
  // times is the cubic Hermite interpolant of the trajectory; others are straight. Left empty,
  // the branch is a polyline.
  std::vector<double> times;
  std::vector<Vec2> velocities;
  enum class End { kBox, kEquilibrium, kTimeLimit } end = End::kBox;
};
const char* branch_end_name(ManifoldBranch::End end);

// The domain A of the SEP (δ_s, 0) inside a box.
class StabilityDomain {
 public:
  // box: where results are reported; trace_box ⊇ box: where the branches were traced.
  StabilityDomain(const Box& box, const Box& trace_box, double sep_delta, double uep_delta,
                  std::vector<ManifoldBranch> branches);

  const Box& box() const { return box_; }
  const Box& trace_box() const { return trace_box_; }
  double sep_delta() const { return sep_; }
  double uep_delta() const { return uep_; }
  // The four branches of the neighbouring UEPs δ_u and δ_u − 2π (SPEC §2), each traced
  // until it leaves the trace box.
  const std::vector<ManifoldBranch>& boundary() const { return branches_; }

  // Whether x (absolute δ, ω) lies in A: on the SEP's side of both traced manifolds.
  bool contains(const Vec2& x) const;
  // A ∩ {ω = omega} as sorted disjoint δ-intervals (rad), over the trace box's δ range (A's
  // slice can be wider than the box); empty for ω outside the box.
  std::vector<std::pair<double, double>> slice(double omega) const;
  // Area of A inside the box (rad²/s), by `rows` horizontal scan lines.
  double area(int rows = 4000) const;

 private:
  // A traced UEP manifold closed along the box edge into a simple polygon.
  // Edge k runs from polygon[k] to polygon[k + 1] (cyclically): the cubic Hermite segment
  // with end tangents tangents[k] (d/ds over s ∈ [0, 1]), straight when both are zero.
  struct Separator {
    std::vector<Vec2> polygon;
    std::vector<std::array<Vec2, 2>> tangents;
    bool sep_inside;
  };
  // The SEP's side of one separator on a line, from its crossings there.
  std::vector<std::pair<double, double>> sep_side(const Separator& separator,
                                                  std::vector<double> crossings) const;

  Box box_, trace_box_;
  double sep_, uep_;
  std::vector<ManifoldBranch> branches_;
  std::vector<Separator> separators_;
};

// Traces the domain of the pre-/post-fault system's SEP.
StabilityDomain trm(const GflModel& model, const TrmOptions& options = {});

}  // namespace lyapkit

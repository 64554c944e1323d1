// The estimated stability region of a polynomial Lyapunov function V with critical level c
// (Fig. 6: inside → no reset): the origin's star-shaped part of {V ≤ c}, i.e. the states x
// with V(s·x) ≤ c for every s ∈ (0, 1]. This is the part that solvers/critical_level.h
// verifies along rays; a plain V ≤ c test would also accept the far-away valleys where a
// truncated polynomial dips below c outside its domain. The generated evaluator's
// NAME_is_inside performs the same test (symbolic/evaluator_codegen.h).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "lib/polynomial.h"
#include "lib/polynomial_n.h"

namespace lyapkit {

// δ − δ_s, wrapped to (−π, π] when `wrap` (the generated NAME_x1 does the same operations).
double shifted_delta(double delta, double sep_delta, bool wrap = true);

struct LyapunovRegion {
  Polynomial2 V;         // shifted coordinates x1 = δ − δ_s, x2 = ω
  double c = 0;          // critical level
  double sep_delta = 0;  // δ_s, rad
  bool wrap = true;      // δ − δ_s wrapped to (−π, π]
  // Points s = k/kRaySamples, k = 1..kRaySamples, of the segment checked by contains().
  static constexpr int kRaySamples = 128;

  // V at absolute PLL coordinates (δ rad, ω rad/s).
  double value(double delta, double omega) const;
  // Whether (δ, ω) lies in the region: V ≤ c at every sample of the segment from the SEP.
  bool contains(double delta, double omega) const;
};

// x − equilibrium, each state with a period P wrapped to (−P/2, P/2] (the generated
// NAME_shift does the same operations).
Eigen::VectorXd shifted_state(const Eigen::VectorXd& x, const Eigen::VectorXd& equilibrium,
                              const std::vector<std::optional<double>>& periods);

// The same region for n states (a model file's V, shifted coordinates y = x − equilibrium).
struct LyapunovRegionN {
  PolynomialN V;
  double c = 0;
  Eigen::VectorXd equilibrium;                 // absolute states of the SEP
  std::vector<std::optional<double>> periods;  // per state; empty: no state is periodic
  static constexpr int kRaySamples = LyapunovRegion::kRaySamples;

  // V at absolute states x.
  double value(const Eigen::VectorXd& x) const;
  // V ≤ c at every sample s = k/kRaySamples of the segment from the SEP to x.
  bool contains(const Eigen::VectorXd& x) const;
};

}  // namespace lyapkit

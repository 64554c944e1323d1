// The vocabulary of the interval prover (solvers/certify/certify.h) in any dimension: its options,
// the decision words of SPEC §7, a counterexample and a proof's leaf.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "solvers/flow/ecct.h"

namespace lyapkit {

struct CertifyOptions {
  // The level c to prove; empty: (1 − kDefaultBackoff)·c_verified. The sampled level is where
  // V̇ = 0 first touches {V ≤ c} (x_star): no strict proof holds at it.
  std::optional<double> level;
  static constexpr double kDefaultBackoff = 0.01;
  bool search = true;          // also find the largest certified level (down and up)
  double tolerance = 1e-4;     // relative width of the level bracket, (0, 0.1]
  double max_raise = 0.05;     // upward search up to (1 + max_raise)·c, [0, 1]
  int max_depth = 36;          // splits of a grid cell down to the smallest box, 8..60
  long max_boxes = 4000000;    // boxes examined per proof, ≥ 1000
  int max_failing = 20;        // failing boxes reported, 1..10000
  bool estimate_cct = true;    // eCCT at c_certified
  bool record_leaves = false;  // keep every leaf of the proofs (CertifyProof::leaves)
  // Threads of the proofs (B's flood and cells), 0..64; 0: std::thread::hardware_concurrency().
  // The results (levels, counts, box lists) do not depend on it.
  int threads = 0;
  int threads_or_default() const;
  EcctOptions ecct;
  // Polled by the proofs' loops every box or cell, from any of their threads (so it must be
  // thread-safe and cheap); once it returns true certify() stops within a box's work and throws
  // Cancelled. Empty: never stops. (Python's Ctrl-C, issue 22.)
  std::function<bool()> should_stop;

  // Throws Error("WHERE: FIELD ...") for a value out of range (ecct: EcctOptions::validate).
  void validate(const char* where) const;
};

// What a proof says of a level (SPEC §7's outcome words): certified (proved), refuted (a
// counterexample exhibited and checked in ball arithmetic) or not decided (neither: the budget,
// the depth limit or the grid ran out first).
enum class CertifyDecision { kCertified, kNotDecided, kRefuted };
const char* decision_name(CertifyDecision d);  // "certified", "not decided", "refuted"

// A point of R = {x ∈ B : V ≤ c} where no proof can hold: V(point) ≤ level and V̇(point) ≥ 0,
// both enclosed in Arb balls at the exact point, V̇ for the model's own P_m (the certified
// dynamics' V̇ widened by |∂V/∂x2|·pm_defect; n states: by |∇V|₁·|F(SEP)|). Outside N.
struct CertifyCounterexample {
  double level = 0;
  std::vector<double> point;        // shifted coordinates
  double v_lo = 0, v_hi = 0;        // V at the point, v_hi ≤ level
  double vdot_lo = 0, vdot_hi = 0;  // V̇ at the point, vdot_lo ≥ 0
};

// A leaf of a proof, for an independent replay: x_d ∈ mid[d] ± rad[d] (shifted coordinates).
struct CertifyLeaf {
  enum Kind { kProved, kDiscarded, kLocal, kBoundary } kind;  // V̇ < 0, V > c, ⊂ N, V > c on ∂B
  std::vector<double> mid, rad;
};

}  // namespace lyapkit

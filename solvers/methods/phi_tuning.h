// Choice of Zubov's φ (SPEC §4: the estimate depends strongly on φ): a search over
// φ = x1² + q1 x1x2 + q2 x2² (q0 = 1) that maximises the area of the verified region
// {V^(M) < c}, with NLopt (derivative-free BOBYQA).
#pragma once

#include <array>
#include <functional>
#include <string>

#include "solvers/level/critical_level.h"
#include "symbolic/zubov.h"

namespace lyapkit {

// Work budget of tune_phi: each trial builds and checks one V^(M) (up to about a second).
inline constexpr int kMaxPhiTuningEvaluations = 1000;

struct PhiTuningOptions {
  int degree = 16;           // kMinZubovDegree..kMaxZubovDegree
  int max_evaluations = 60;  // 4..kMaxPhiTuningEvaluations
  // Cheaper level search for the many trial functions; the caller re-verifies the winner.
  CriticalLevelOptions level = [] {
    CriticalLevelOptions o;
    o.rays = 360;
    o.verify_rays = 720;
    return o;
  }();

  // Throws Error("WHERE: FIELD must be ..., got X") for degree, max_evaluations or level
  // (CriticalLevelOptions::validate) out of range.
  void validate(const char* where) const;
};

struct PhiTuningResult {
  std::array<double, 3> q;  // (1, q1, q2)
  double area = 0;          // rad²/s of the verified region, 0 if none verified
  double c = 0;
  int evaluations = 0;
  std::string message;
};

// Starts from q_start (q0 is normalised to 1). `progress` (optional) is called after each
// trial. Throws Error for a bad start (not positive definite, or not finite) or options out
// of their ranges.
PhiTuningResult tune_phi(const TaylorSystem& system, const VectorField& f,
                         const std::array<double, 3>& q_start, const PhiTuningOptions& options,
                         const std::function<void(const PhiTuningResult&)>& progress = {});

}  // namespace lyapkit

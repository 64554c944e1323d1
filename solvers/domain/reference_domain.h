// A reference for the stability domain of any System by simulation (for n > 2, where no
// trajectory reversing is offered; works for any n): a deterministic low-discrepancy sample of
// a box about the SEP, each point classified by classify (solvers/flow/classify.h) as settling
// on the SEP itself or not. An estimate's coverage is the share of the settled points it holds.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "lib/system.h"
#include "solvers/domain/coverage.h"
#include "solvers/flow/classify.h"

namespace lyapkit {

// Work budget: at most this many simulated sample points.
inline constexpr int kMaxDomainSamples = 100000;

struct DomainSampleOptions {
  // The box is sep ± half_widths (one per state, each in its state's unit); empty means
  // default_half_widths.
  std::vector<double> half_widths;
  int count = 2000;  // sample points (Halton sequence)
  ClassifyOptions classify;
  // Throws Error("WHERE: FIELD ...") unless count is in [1, kMaxDomainSamples], half_widths are
  // finite numbers > 0, and classify is valid (sample_reference_domain also refuses half_widths
  // that are not one per state).
  void validate(const char* where) const;
};

// A default box, from the linearisation: the bounding box of the Lyapunov ellipsoid eᵀPe ≤ ρ
// (AᵀP + PA = −I at sep) scaled so that its half-width along the first periodic state is one
// period (with no periodic state: 1 along the first state). Throws Error as capture_ellipsoid.
std::vector<double> default_half_widths(const System& post, const Eigen::VectorXd& sep);

struct DomainSample {
  Eigen::VectorXd center, half_widths;  // the box: center ± half_widths (absolute states)
  std::vector<Eigen::VectorXd> points;  // absolute states
  std::vector<char> settled;            // 1: settles on the SEP itself (no period shift)
  int count = 0, settled_count = 0;
  std::string method;  // how the reference was made, for reports
  // settled_count / count.
  double settled_share() const;
  // Π 2·half_widths (product of the states' units).
  double box_volume() const;
};

// Simulates `count` points of the Halton sequence (bases 2, 3, 5, ...; index 1, 2, ...) mapped
// to the box, each with classify from the point. Throws Error for invalid options, sep of the
// wrong size, or a sep whose linearisation is not Hurwitz.
DomainSample sample_reference_domain(const System& post, const Eigen::VectorXd& sep,
                                     const DomainSampleOptions& options);

// The share of the settled sample points that the estimate contains (`inside` gets absolute
// states), with a note saying how the reference was made. No value, with the reason, when no
// point settled or when the estimate contains a point that does not settle (it is then not
// inside the domain, as coverage() of solvers/domain/coverage.h). Throws Error if `inside` is
// empty.
Coverage sample_coverage(const DomainSample& sample,
                         const std::function<bool(const Eigen::VectorXd&)>& inside);

}  // namespace lyapkit

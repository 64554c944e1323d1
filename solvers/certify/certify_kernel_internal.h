// The provers behind certify() (solvers/certify/certify.h), one per ball enclosure of the
// post-fault dynamics, and what the one driver (the level search, the eCCT, the words) asks of
// them. Internal to solvers/certify/.
#pragma once

#include <memory>

#include "lib/gfl/gfl_system.h"
#include "solvers/certify/certify.h"
#include "symbolic/model/expression_system.h"

namespace lyapkit::internal {

class CertifyKernel {
 public:
  virtual ~CertifyKernel() = default;
  // The proof at level c into `proof` (with stop_at_first_failure: stops at the first failing
  // box). Later calls reuse the grid and what is known per cell. Throws Cancelled.
  virtual void prove(double c, CertifyProof& proof, bool stop_at_first_failure) = 0;
  // After a proof: the level below which the same cells and trees prove R too, at least the
  // proof's own level (that level itself when the proof failed or nothing is memoised).
  virtual double valid_below(const CertifyProof& proof) const = 0;
  // The region of the eCCT at r.c_certified.
  virtual EcctRegion ecct_region(const FaultScenario& scenario, const PolynomialN& V,
                                 const CertifyResult& r) const = 0;
  virtual const LocalCertificate& local() const = 0;
  // An upper bound of |F(SEP)| (the 2-D prover: |P_m − P_e sin α|, rad/s²).
  virtual double pm_defect() const = 0;
};

// The 2-D prover (certify_2d.cpp): the GFL's analytic ball field of eq. (3) about `sep`.
std::unique_ptr<CertifyKernel> swing_kernel(const GflSystem& post, const Eigen::VectorXd& sep,
                                            const PolynomialN& V, const CertifyOptions& options);
// The n-state prover (certify_tapes.cpp): the stage's compiled tapes in balls.
std::unique_ptr<CertifyKernel> tape_kernel(const ExpressionSystem& post, const Eigen::VectorXd& sep,
                                           const PolynomialN& V, const CertifyOptions& options);

}  // namespace lyapkit::internal

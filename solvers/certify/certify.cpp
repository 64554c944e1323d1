#include "solvers/certify/certify.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <thread>

#include "lib/enum_names.h"
#include "lib/error.h"
#include "lib/lyapunov_region.h"
#include "lib/stopwatch.h"
#include "solvers/certify/certify_kernel_internal.h"
#include "solvers/certify/certify_search_internal.h"

namespace lyapkit {

void CertifyOptions::validate(const char* where) const {
  if (level && !(std::isfinite(*level) && *level > 0))
    throw Error(fmt::format("{}: level must be a finite number > 0, got {}", where, *level));
  if (!(tolerance > 0 && tolerance <= 0.1))
    throw Error(fmt::format("{}: tolerance must be in (0, 0.1], got {}", where, tolerance));
  if (!(max_raise >= 0 && max_raise <= 1))
    throw Error(fmt::format("{}: max_raise must be in [0, 1], got {}", where, max_raise));
  if (max_depth < 8 || max_depth > 60)
    throw Error(fmt::format("{}: max_depth must be 8..60, got {}", where, max_depth));
  if (max_boxes < 1000)
    throw Error(fmt::format("{}: max_boxes must be >= 1000, got {}", where, max_boxes));
  if (max_failing < 1 || max_failing > 10000)
    throw Error(fmt::format("{}: max_failing must be 1..10000, got {}", where, max_failing));
  if (threads < 0 || threads > 64)
    throw Error(fmt::format("{}: threads must be 0..64, got {}", where, threads));
  ecct.validate(fmt::format("{}: ecct", where).c_str());
}

int CertifyOptions::threads_or_default() const {
  return threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

const char* decision_name(CertifyDecision d) {
  static constexpr EnumNames<CertifyDecision, 3> kNames{
      {{CertifyDecision::kCertified, "certified"},
       {CertifyDecision::kRefuted, "refuted"},
       {CertifyDecision::kNotDecided, "not decided"}}};
  return enum_name(kNames, d);
}

CertifyDecision CertifyProof::decision() const {
  if (certified) return CertifyDecision::kCertified;
  return counterexample ? CertifyDecision::kRefuted : CertifyDecision::kNotDecided;
}

bool CellGrid::contains(const double* x) const {
  size_t id = 0;
  for (size_t d = 0; d < n.size(); ++d) {
    const double i = std::floor((x[d] - min[d]) / h[d]);
    if (!(i >= 0 && i < n[d])) return false;
    id = id * static_cast<size_t>(n[d]) + static_cast<size_t>(i);
  }
  return in[id] != 0;
}

long CellGrid::count() const { return static_cast<long>(std::count(in.begin(), in.end(), 1)); }

std::vector<std::array<double, 2>> CellGrid::bounding_box() const {
  std::vector<std::array<double, 2>> b(n.size(), {HUGE_VAL, -HUGE_VAL});
  for (size_t id = 0; id < in.size(); ++id) {
    if (!in[id]) continue;
    size_t rest = id;
    for (size_t d = n.size(); d-- > 0;) {
      const int k = static_cast<int>(rest % static_cast<size_t>(n[d]));
      rest /= static_cast<size_t>(n[d]);
      b[d][0] = std::min(b[d][0], min[d] + k * h[d]);
      b[d][1] = std::max(b[d][1], min[d] + (k + 1) * h[d]);
    }
  }
  return b;
}

void require_certify_states(int states, const std::string& model) {
  if (states > kMaxCertifyStates)
    throw Error(fmt::format(
        "certify: model {} has {} states; the interval proof covers n <= {} states (its boxes "
        "grow as (cells per axis)^n: over the time budget)",
        model, states, kMaxCertifyStates));
}

int default_certify_degree(int states) { return states <= 2 ? 16 : 6; }

EcctRegion certified_ecct_region(const FaultScenario& scenario, const Polynomial& V,
                                 const CertifyResult& r) {
  const size_t n = static_cast<size_t>(scenario.dimension());
  if (!r.c_certified)
    throw Error("ecct: the certificate has no certified level, so no certified region");
  const CellGrid& b = r.best.cells;
  if (V.dimension() != scenario.dimension() || b.n.size() != n || b.min.size() != n ||
      b.h.size() != n)
    throw Error(fmt::format("ecct: a certificate of {} states and V of {} for a model of {}",
                            b.n.size(), V.dimension(), n));
  std::vector<std::optional<double>> periods;
  for (const StateInfo& s : scenario.stage(Stage::kPostFault).states()) periods.push_back(s.period);
  const double c = *r.c_certified;
  const Eigen::VectorXd sep = scenario.post_fault_equilibrium();
  return {[V, b, c, sep, periods](const Eigen::VectorXd& x) {
            const Eigen::VectorXd y = shifted_state(x, sep, periods);
            return b.contains(y.data()) && V.value(y) <= c;
          },
          fmt::format("the certified region {{x in B : V <= {:g}}} ({} cells)", c, b.count())};
}

namespace {

void check_inputs(const FaultScenario& scenario, const Polynomial& V, double level,
                  const char* what) {
  const System& post = scenario.stage(Stage::kPostFault);
  const int n = post.dimension();
  require_certify_states(n, post.name());
  if (V.dimension() != n)
    throw Error(fmt::format("certify: V has {} variables, model {} has {} states", V.dimension(),
                            post.name(), n));
  if (V.degree() < 2)
    throw Error(fmt::format("certify: V must have degree >= 2, got {}", V.degree()));
  if (!(std::isfinite(level) && level > 0))
    throw Error(fmt::format("certify: {} must be a finite number > 0, got {}", what, level));
  const Eigen::MatrixXd Q = quadratic_form(n, V.part(2));
  if (Eigen::LLT<Eigen::MatrixXd>(Q).info() != Eigen::Success ||
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q).eigenvalues()[0] <= 0)
    throw Error("certify: V's quadratic part is not positive definite");
}

// The prover of the post-fault stage's ball enclosure (certify.h).
std::unique_ptr<internal::CertifyKernel> kernel(const FaultScenario& scenario, const Polynomial& V,
                                                const CertifyOptions& options) {
  const System& post = scenario.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = scenario.post_fault_equilibrium();
  if (const std::optional<SwingForm> swing = post.swing_form())
    return internal::swing_kernel(*swing, sep, V, options);
  if (const TapeForm* tapes = post.tape_form())
    return internal::tape_kernel(*tapes, sep, V, options);
  throw Error(fmt::format(
      "certify: system {} offers no ball enclosure of its dynamics (the built-in GFL model's or "
      "a model file's)",
      post.name()));
}

}  // namespace

CertifyResult certify(const FaultScenario& scenario, const Polynomial& V, double c_verified,
                      const CertifyOptions& options) {
  Stopwatch clock;
  options.validate("certify");
  check_inputs(scenario, V, c_verified, "c_verified");
  const std::unique_ptr<internal::CertifyKernel> prover = kernel(scenario, V, options);
  CertifyResult r;
  r.c_verified = c_verified;
  r.level = options.level.value_or((1 - CertifyOptions::kDefaultBackoff) * c_verified);
  r.local = prover->local();
  r.pm_defect = prover->pm_defect();
  prover->prove(r.level, r.proof, false);
  r.proofs = 1;
  internal::Failures failures;
  r.certified = r.proof.certified;
  if (r.certified) {
    r.c_certified = r.level;
    r.best = r.proof;
  }
  if (options.search) {
    // `reach`: the level up to which the last certified proof also holds. It starts at
    // valid_below(proof) for both provers (the 2-D one started at 0 when the first proof failed:
    // that start is never read, the search's first certified proof sets it before its bisection).
    double reach = prover->valid_below(r.proof);
    bool exhausted = !r.certified && r.proof.boxes >= options.max_boxes;
    internal::search_level(
        r.level, r.certified, options,
        [&](double c) {
          CertifyProof p;
          prover->prove(c, p, true);
          ++r.proofs;
          if (p.certified) {
            r.c_certified = c;
            reach = prover->valid_below(p);
            r.best = std::move(p);
            return true;
          }
          exhausted = p.boxes >= options.max_boxes;
          failures.add(p);
          return false;
        },
        [&] { return reach; }, [&] { return exhausted; });
  }
  if (!r.certified) failures.add(r.proof);
  if (r.c_certified && options.estimate_cct && scenario.has_fault())
    r.ecct = ecct(scenario, prover->ecct_region(scenario, V, r), options.ecct);
  failures.finish(r);
  r.seconds = clock.seconds();
  return r;
}

}  // namespace lyapkit

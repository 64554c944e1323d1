#include "lib/system.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "lib/enum_names.h"
#include "lib/error.h"

namespace lyapkit {
namespace {

constexpr int kMaxBacktracks = 30;
constexpr double kMinJacobianRcond = 1e-14;

double residual_norm(const Eigen::VectorXd& f) {
  return f.allFinite() ? f.lpNorm<Eigen::Infinity>() : HUGE_VAL;
}

// The eigenvalues of a (finite, non-empty) with |Re λ| < threshold (all: threshold = inf).
// a's eigenvalues; with `near_axis_only`, those with |Re λ| < kHyperbolicTolerance·max(1, |λ|).
std::vector<std::complex<double>> eigenvalues_of(const Eigen::MatrixXd& a, bool near_axis_only) {
  std::vector<std::complex<double>> out;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  for (const auto& e : ev)
    if (!near_axis_only ||
        !(std::abs(e.real()) >= kHyperbolicTolerance * std::max(1.0, std::abs(e))))
      out.push_back(e);
  return out;
}

std::string text_of(const std::vector<std::complex<double>>& eigenvalues) {
  std::vector<std::string> text;
  for (const auto& e : eigenvalues)
    text.push_back(fmt::format("{:.6g}{:+.6g}i", e.real(), e.imag()));
  return fmt::format("{}", fmt::join(text, ", "));
}

}  // namespace

const char* stage_name(Stage stage) {
  static constexpr EnumNames<Stage, 3> kNames{{{Stage::kPreFault, "pre-fault"},
                                               {Stage::kFault, "fault"},
                                               {Stage::kPostFault, "post-fault"}}};
  return enum_name(kNames, stage);
}

System::System(std::string name, std::vector<StateInfo> states, std::vector<NamedValue> parameters,
               std::vector<NamedValue> derived)
    : name_(std::move(name)),
      states_(std::move(states)),
      parameters_(std::move(parameters)),
      derived_(std::move(derived)) {
  LYAPKIT_ASSERT(!states_.empty());
}

double System::value_of(const std::string& name) const {
  for (const auto* list : {&parameters_, &derived_})
    for (const auto& v : *list)
      if (v.name == name) return v.value;
  throw Error(fmt::format("{}: no parameter or derived value named '{}'", name_, name));
}

void System::require_state(const Eigen::VectorXd& x, const char* where) const {
  if (x.size() != dimension())
    throw Error(fmt::format("{}: the state has {} numbers, {} has {} states", where, x.size(),
                            name_, dimension()));
}

Eigen::VectorXd System::rhs(const Eigen::VectorXd& x) const {
  require_state(x, "rhs");
  Eigen::VectorXd dx(dimension());
  rhs(x.data(), dx.data());
  return dx;
}

std::string volume_unit(const System& system) {
  std::vector<std::string> units;
  for (const StateInfo& s : system.states())
    if (!s.unit.empty() && s.unit != "1") units.push_back(s.unit);
  return units.empty() ? "1" : fmt::format("{}", fmt::join(units, "*"));
}

std::string unit_suffix(const std::string& unit) {
  return unit.empty() || unit == "1" ? "" : " " + unit;
}

std::optional<Eigen::VectorXd> newton_equilibrium(const System& system,
                                                  const Eigen::VectorXd& guess,
                                                  const NewtonOptions& options) {
  if (guess.size() != system.dimension())
    throw Error(fmt::format("newton_equilibrium: guess has {} numbers, {} has {} states",
                            guess.size(), system.name(), system.dimension()));
  if (options.max_iterations < 1 || !(options.tolerance > 0.0) || !std::isfinite(options.tolerance))
    throw Error(fmt::format(
        "newton_equilibrium: max_iterations must be >= 1 and tolerance a finite number > 0, got "
        "{} and {}",
        options.max_iterations, options.tolerance));
  if (!guess.allFinite()) return std::nullopt;
  Eigen::VectorXd x = guess, f = system.rhs(x);
  double norm = residual_norm(f);
  for (int it = 0; it < options.max_iterations && norm > options.tolerance; ++it) {
    const Eigen::MatrixXd j = system.jacobian(x);
    if (!j.allFinite()) return std::nullopt;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(j);
    if (!(lu.rcond() > kMinJacobianRcond)) return std::nullopt;
    const Eigen::VectorXd step = lu.solve(-f);
    double t = 1.0;
    bool improved = false;
    for (int b = 0; b < kMaxBacktracks && !improved; ++b, t *= 0.5) {
      const Eigen::VectorXd trial = x + t * step;
      const Eigen::VectorXd ft = system.rhs(trial);
      const double trial_norm = residual_norm(ft);
      if (trial_norm < norm) {
        x = trial;
        f = ft;
        norm = trial_norm;
        improved = true;
      }
    }
    if (!improved) break;
  }
  if (!(norm <= options.tolerance)) return std::nullopt;
  return x;
}

Eigen::VectorXd find_equilibrium(const System& system, const Eigen::VectorXd& guess) {
  if (auto closed = system.closed_form_equilibrium()) return *closed;
  if (auto x = newton_equilibrium(system, guess)) return *x;
  throw Error(fmt::format("{}: no equilibrium found by Newton from ({})", system.name(),
                          fmt::join(guess.data(), guess.data() + guess.size(), ", ")));
}

bool is_hurwitz(const Eigen::MatrixXd& a) {
  if (a.size() == 0 || !a.allFinite()) return false;
  return (Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues().real().array() < 0.0).all();
}

bool is_hyperbolic(const Eigen::MatrixXd& a) {
  return a.size() > 0 && a.allFinite() && eigenvalues_of(a, true).empty();
}

std::string near_axis_eigenvalues_text(const Eigen::MatrixXd& a) {
  if (a.size() == 0 || !a.allFinite()) return "(not finite)";
  return text_of(eigenvalues_of(a, true));
}

std::string eigenvalues_text(const Eigen::MatrixXd& a) {
  if (a.size() == 0 || !a.allFinite()) return "(not finite)";
  return text_of(eigenvalues_of(a, false));
}

Eigen::MatrixXd lyapunov_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                const char* where) {
  const Eigen::Index n = a.rows();
  if (a.cols() != n || q.rows() != n || q.cols() != n)
    throw Error(fmt::format("{}: the Lyapunov equation needs square matrices of one size", where));
  if (!is_hurwitz(a))
    throw Error(
        fmt::format("{}: the linearisation is not Hurwitz (eigenvalues {}), so AᵀP + PA = "
                    "−Q has no positive definite solution",
                    where, eigenvalues_text(a)));
  // vec(aᵀP + Pa) = (I ⊗ aᵀ + aᵀ ⊗ I) vec(P), column-major vec.
  const Eigen::MatrixXd at = a.transpose();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    k.block(i * n, i * n, n, n) += at;
    for (Eigen::Index j = 0; j < n; ++j) k.block(i * n, j * n, n, n).diagonal().array() += at(i, j);
  }
  const Eigen::VectorXd vq = Eigen::Map<const Eigen::VectorXd>(q.data(), n * n);
  const Eigen::VectorXd vp = k.fullPivLu().solve(-vq);
  const Eigen::MatrixXd p = Eigen::Map<const Eigen::MatrixXd>(vp.data(), n, n);
  return 0.5 * (p + p.transpose());
}

FaultScenario::FaultScenario(std::shared_ptr<const System> pre_fault,
                             std::shared_ptr<const System> fault,
                             std::shared_ptr<const System> post_fault, JumpMap jump,
                             const Eigen::VectorXd& guess)
    : pre_(std::move(pre_fault)),
      fault_(std::move(fault)),
      post_(std::move(post_fault)),
      jump_(std::move(jump)) {
  LYAPKIT_ASSERT(pre_ && post_);
  if (post_->dimension() != pre_->dimension() ||
      (fault_ && fault_->dimension() != pre_->dimension()))
    throw Error(fmt::format("{}: the stages have different numbers of states", pre_->name()));
  pre_sep_ = find_equilibrium(*pre_, guess);
  post_sep_ = find_equilibrium(*post_, guess);
  const Eigen::MatrixXd a = post_->jacobian(post_sep_);
  if (!is_hurwitz(a)) {
    throw Error(fmt::format(
        "{}: the post-fault equilibrium ({}) is not asymptotically stable: the linearisation has "
        "eigenvalues {} (not Hurwitz)",
        post_->name(), fmt::join(post_sep_.data(), post_sep_.data() + post_sep_.size(), ", "),
        eigenvalues_text(a)));
  }
}

const System& FaultScenario::stage(Stage stage) const {
  switch (stage) {
    case Stage::kPreFault:
      return *pre_;
    case Stage::kFault:
      if (!fault_) throw Error(fmt::format("{}: the model has no fault stage", pre_->name()));
      return *fault_;
    case Stage::kPostFault:
      return *post_;
  }
  LYAPKIT_ASSERT(false);
  return *pre_;
}

Eigen::VectorXd FaultScenario::jump(const Eigen::VectorXd& x, Stage from, Stage to) const {
  return jump_ ? jump_(x, from, to) : x;
}

Eigen::VectorXd FaultScenario::fault_start() const {
  stage(Stage::kFault);  // throws without a fault stage
  return jump(pre_sep_, Stage::kPreFault, Stage::kFault);
}

}  // namespace lyapkit

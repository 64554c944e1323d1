#include "symbolic/model/expression_system.h"

#include <fmt/format.h>

#include "lib/error.h"
#include "symbolic/model/canonical_text_internal.h"
#include "symbolic/model/expression_system_internal.h"
#include "symbolic/model/expression_tape_internal.h"

namespace lyapkit {

ExpressionSystem::ExpressionSystem(std::string name, std::vector<StateInfo> states,
                                   std::vector<NamedValue> parameters,
                                   std::vector<NamedValue> derived,
                                   std::shared_ptr<const ExpressionSystemData> data)
    : System(std::move(name), std::move(states), std::move(parameters), std::move(derived)),
      data_(std::move(data)) {
  LYAPKIT_ASSERT(data_ && static_cast<int>(data_->f.size()) == dimension());
}

void ExpressionSystem::rhs(const double* x, double* dx) const { data_->rhs.evaluate(x, dx); }

Eigen::MatrixXd ExpressionSystem::jacobian(const Eigen::VectorXd& x) const {
  require_state(x, "jacobian");
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j(dimension(),
                                                                           dimension());
  data_->jacobian.evaluate(x.data(), j.data());
  return j;
}

Eigen::VectorXd ExpressionSystem::rhs_by_evalf(const Eigen::VectorXd& x) const {
  require_state(x, "rhs_by_evalf");
  GiNaC::lst point;
  for (int i = 0; i < dimension(); ++i) point.append(data_->states[i] == x[i]);
  Eigen::VectorXd out(dimension());
  for (int i = 0; i < dimension(); ++i) {
    const GiNaC::ex v = data_->f[i].subs(point).evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
      throw Error(fmt::format("{}: d{}/dt is not real at this state", name(), states()[i].name));
    out[i] = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  }
  return out;
}

const ExpressionTape& ExpressionSystem::rhs_tape() const { return data_->rhs; }

const ExpressionTape& ExpressionSystem::jacobian_tape() const { return data_->jacobian; }

ExpressionTape ExpressionSystem::second_derivative_tape() const {
  std::vector<GiNaC::ex> second;
  for (const auto& fi : data_->f)
    for (const auto& xj : data_->states)
      for (const auto& xk : data_->states) second.push_back(fi.diff(xj).diff(xk));
  return compile_tape(second, data_->states, name() + ": second derivatives");
}

std::vector<std::string> ExpressionSystem::equations() const {
  internal::CanonicalText canonical;
  std::vector<std::string> out;
  for (const auto& f : data_->f) out.push_back(canonical.text(f));
  return out;
}

std::shared_ptr<const ExpressionSystem> make_expression_system(
    std::string name, std::vector<StateInfo> info, std::vector<NamedValue> parameters,
    std::vector<NamedValue> derived, std::vector<GiNaC::symbol> states, std::vector<GiNaC::ex> f,
    const std::string& where) {
  LYAPKIT_ASSERT(f.size() == states.size() && info.size() == states.size());
  auto data = std::make_shared<ExpressionSystemData>();
  std::vector<GiNaC::ex> derivatives;
  for (const auto& fi : f)
    for (const auto& xj : states) derivatives.push_back(fi.diff(xj));
  data->rhs = compile_tape(f, states, where);
  data->jacobian = compile_tape(derivatives, states, where);
  data->states = std::move(states);
  data->f = std::move(f);
  return std::make_shared<const ExpressionSystem>(
      std::move(name), std::move(info), std::move(parameters), std::move(derived), std::move(data));
}

}  // namespace lyapkit

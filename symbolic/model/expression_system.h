// A System whose right-hand side is a list of expressions (one stage of a model file): double
// evaluation and the Jacobian run on compiled tapes (symbolic/model/expression_tape.h); the
// expressions themselves feed the Taylor expansion (symbolic/taylor_system.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "lib/system.h"
#include "symbolic/model/expression_tape.h"

namespace lyapkit {

struct ExpressionSystemData;  // GiNaC expressions; symbolic/model/expression_system_internal.h

class ExpressionSystem : public System, public TapeForm {
 public:
  // Built by symbolic/model/model_file.h (or make_expression_system in the internal header).
  ExpressionSystem(std::string name, std::vector<StateInfo> states,
                   std::vector<NamedValue> parameters, std::vector<NamedValue> derived,
                   std::shared_ptr<const ExpressionSystemData> data);

  void rhs(const double* x, double* dx) const override;
  using System::rhs;
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const override;
  // F(x) by GiNaC substitution and evalf: the slow reference the tape is checked against (tests
  // and benchmarks only). Throws Error where F is not real.
  Eigen::VectorXd rhs_by_evalf(const Eigen::VectorXd& x) const;
  // dx_i/dt as text, parameters substituted, terms in canonical order (canonical_text_internal.h;
  // for messages and banners).
  std::vector<std::string> equations() const;

  // The compiled F, ∂F/∂x and ∂²F (TapeForm, lib/system.h).
  const ExpressionTape& rhs_tape() const override;
  const ExpressionTape& jacobian_tape() const override;
  ExpressionTape second_derivative_tape() const override;
  const TapeForm* tape_form() const override { return this; }

  const ExpressionSystemData& data() const { return *data_; }

 private:
  std::shared_ptr<const ExpressionSystemData> data_;
};

}  // namespace lyapkit

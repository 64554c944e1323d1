#include "lib/gfl/gfl_system.h"

#include <fmt/format.h>

#include <memory>

#include "lib/units.h"

namespace lyapkit {
namespace {

std::vector<NamedValue> parameter_values(const Params& params) {
  std::vector<NamedValue> out;
  for (const auto& info : param_table()) out.push_back({info.key, params.*info.member});
  return out;
}

std::vector<NamedValue> derived_values(const StageModel& s) {
  return {{"Zeq1", s.Zeq1}, {"theta1", s.theta1}, {"Zeq2", s.Zeq2}, {"theta2", s.theta2},
          {"Pm", s.Pm},     {"Pe", s.Pe},         {"D", s.D}};
}

}  // namespace

GflSystem::GflSystem(const Params& params, const StageModel& stage, const char* stage_label)
    : System(fmt::format("gfl ({})", stage_label),
             {{"delta", "rad", 2.0 * kPi}, {"omega", "rad/s", std::nullopt}},
             parameter_values(params), derived_values(stage)),
      stage_(stage) {}

void GflSystem::rhs(const double* x, double* dx) const {
  const auto f = gfl_rhs(stage_, x[0], x[1]);
  dx[0] = f[0];
  dx[1] = f[1];
}

Eigen::MatrixXd GflSystem::jacobian(const Eigen::VectorXd& x) const {
  require_state(x, "jacobian");
  return stage_.jacobian(Eigen::Vector2d(x[0], x[1]));
}

std::optional<Eigen::VectorXd> GflSystem::closed_form_equilibrium() const {
  const auto delta = stage_.sep_delta();
  if (!delta) return std::nullopt;
  return Eigen::Vector2d(*delta, 0.0);
}

FaultScenario gfl_scenario(const GflModel& model) {
  const auto system = [&](Stage s) {
    return std::make_shared<const GflSystem>(model.params(), model.stage(s), stage_name(s));
  };
  JumpMap jump = [model](const Eigen::VectorXd& x, Stage from, Stage to) -> Eigen::VectorXd {
    return Eigen::Vector2d(x[0], model.jump(x[0], x[1], from, to));
  };
  return FaultScenario(system(Stage::kPreFault), system(Stage::kFault), system(Stage::kPostFault),
                       std::move(jump), Eigen::Vector2d(model.sep_delta(), 0.0));
}

}  // namespace lyapkit

// `lyapkit ablm --approx ray|trapezoid [--rf OHM] [--t-max S]`: the approximation-based Lyapunov
// method (SPEC §4, paper §IV.B), its closest-UEP level and estimated CCT. Both approximations are
// radical (not conservative), and every output says so.
#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "solvers/gfl/ablm_report.h"

namespace lyapkit::cli {

namespace {

struct AblmCommand : ModelCommand {  // --model: refused unless the built-in GFL converter
  std::string approx = "ray";
  std::optional<double> rf_ohm;
  std::optional<double> t_max;  // s, of the eCCT and the real CCT
};

void run(const AblmCommand& cmd) {
  require_builtin_gfl(cmd.model, "ablm", "ABLM (eq. 7, 8)");
  const Params params = load_params(cmd.common, cmd.rf_ohm, "ablm");
  const EcctOptions options = ecct_options(cmd.t_max, "ablm");
  const AblmApproximation approx = ablm_approximation(cmd.approx, "ablm", "--approx");
  print_result(ablm(GflModel(params), approx, options), cmd.common.json);
}

}  // namespace

void register_ablm(CLI::App& app) {
  auto cmd = std::make_shared<AblmCommand>();
  CLI::App* command = add_model_command(
      app, "ablm", "ABLM Lyapunov function, level and estimated CCT (not conservative)", *cmd);
  command
      ->add_option(
          "--approx", cmd->approx,
          "Damping-term approximation: ray, trapezoid, or none (the plain energy function)")
      ->capture_default_str();
  add_number_option(*command, "--rf", cmd->rf_ohm, "Fault resistance, ohm (default: Rf_ohm)");
  add_number_option(*command, "--t-max", cmd->t_max,
                    "Longest fault duration of the eCCT and real-CCT searches, s (default 2)");
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli

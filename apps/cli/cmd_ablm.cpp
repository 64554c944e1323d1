// `lyapkit ablm --approx ray|trapezoid [--rf OHM] [--t-max S]`: the approximation-based Lyapunov
// method (SPEC §4, paper §IV.B), its closest-UEP level and estimated CCT. Both approximations are
// radical (not conservative), and every output says so.
#include <fmt/format.h>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "lib/error.h"
#include "lib/gfl_system.h"
#include "lib/paper_reference.h"
#include "solvers/ecct.h"
#include "solvers/lyapunov_check.h"
#include "symbolic/ablm.h"

namespace lyapkit::cli {

namespace {

constexpr const char* kAblmWarning =
    "ABLM is radical (not conservative) per the paper: its estimate may exceed the real CCT";
constexpr const char* kEnergyWarning =
    "the energy function without its damping term is not a Lyapunov function here: "
    "V' = -D cos(delta - theta1) omega^2 > 0 where the damping is negative";

struct AblmCommand {
  CommonOptions common;
  std::optional<std::string> model;  // refused unless the built-in GFL converter
  std::string approx = "ray";
  std::optional<double> rf_ohm;
  std::optional<double> t_max;  // s, of the eCCT and the real CCT
};

void run(const AblmCommand& cmd) {
  require_builtin_gfl(cmd.model, "ablm", "ABLM (eq. 7, 8)");
  Stopwatch clock;
  Params params = load_params(cmd.common, cmd.rf_ohm, "ablm");
  const EcctOptions eo = ecct_options(cmd.t_max, "ablm");
  AblmApproximation approximation;
  if (cmd.approx == "ray")
    approximation = AblmApproximation::kRay;
  else if (cmd.approx == "trapezoid")
    approximation = AblmApproximation::kTrapezoid;
  else if (cmd.approx == "none")
    approximation = AblmApproximation::kNone;
  else
    throw Error(fmt::format("ablm: --approx must be ray, trapezoid or none, got '{}'", cmd.approx));
  const GflModel model(params);
  const AblmFunction V(model.stage(Stage::kPostFault), model.sep_delta(), approximation);
  const double c = V.critical_level();
  const ScalarField value = [&V](const Vec2& x) { return V.value(x); };
  const EcctResult e = ecct(gfl_scenario(model), EcctRegion::level_crossing(value, c), eo);
  // Where the function fails to decrease inside its own region (negative damping, §IV.A).
  const auto violation = worst_lyapunov_violation(value, c, post_fault_field(model));
  const char* warning = approximation == AblmApproximation::kNone ? kEnergyWarning : kAblmWarning;
  const double seconds = clock.seconds();
  const int k = paper::fault_index(params.Rf_ohm);
  const bool paper_row = k >= 0 && paper::is_table_vi(params);
  std::optional<double> paper_ecct;
  if (paper_row && approximation != AblmApproximation::kNone)
    paper_ecct =
        (approximation == AblmApproximation::kRay ? paper::kRayCct
                                                  : paper::kTrapezoidCct)[static_cast<size_t>(k)];

  if (cmd.common.json) {
    nlohmann::json j = {
        {"approx", ablm_approximation_name(approximation)},
        {"rf_ohm", params.Rf_ohm},
        {"c", c},
        {"closest_uep", V.closest_uep()},
        {"ecct", optional_json(e.ecct)},
        {"cct", optional_json(e.cct)},
        {"error", optional_json(e.error)},
        {"ecct_message", e.message},
        {"conservative", false},
        {"estimate_below_real", e.ecct && e.cct && *e.ecct <= *e.cct},
        {"warning", warning},
        {"lyapunov_violation", violation ? nlohmann::json{{"x", {violation->x[0], violation->x[1]}},
                                                          {"vdot", violation->vdot},
                                                          {"value", violation->value}}
                                         : nlohmann::json(nullptr)},
        {"seconds", seconds}};
    if (paper_ecct) j["paper_ecct"] = *paper_ecct;
    print_json(j);
    return;
  }
  fmt::print("ABLM ({} approximation), R_f = {:g} ohm\n", ablm_approximation_name(approximation),
             params.Rf_ohm);
  fmt::print("c (closest UEP, delta_u = {:.6f} rad)  {:.6f} rad^2/s^2\n", V.closest_uep(), c);
  fmt::print("eCCT          {}\n", e.ecct ? fmt::format("{:.5f} s", *e.ecct) : "none");
  fmt::print("real CCT      {}\n", e.cct ? fmt::format("{:.5f} s", *e.cct) : "none");
  fmt::print("error         {}\n", e.error ? fmt::format("{:+.3f} %", 100 * *e.error) : "-");
  fmt::print("              {}\n", e.message);
  if (paper_ecct) fmt::print("paper eCCT    {:.4f} s (Table II)\n", *paper_ecct);
  if (violation)
    fmt::print(
        "V' > 0 inside {{V < c}}: {:.4g} rad^2/s^3 at (delta - delta_s, omega) = ({:.4f} rad, "
        "{:.4f} "
        "rad/s)\n",
        violation->vdot, violation->x[0], violation->x[1]);
  fmt::print("conservative  NO\nwarning: {}\n", warning);
  fmt::print("seconds       {:.2f}\n", seconds);
}

}  // namespace

void register_ablm(CLI::App& app) {
  auto* command = app.add_subcommand(
      "ablm", "ABLM Lyapunov function, level and estimated CCT (not conservative)");
  auto cmd = std::make_shared<AblmCommand>();
  add_model_option(*command, cmd->model);
  add_common_options(*command, cmd->common);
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

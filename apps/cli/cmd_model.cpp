// `lyapkit model`: the three stages, equilibria, switching jump and SCR (SPEC §1).
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <complex>

#include "apps/cli/common.h"
#include "lib/paper_reference.h"
#include "lib/units.h"

namespace lyapkit::cli {

namespace {

nlohmann::json stage_json(const StageModel& s) {
  nlohmann::json j = {{"Zl_eff", {s.Zl_eff.real(), s.Zl_eff.imag()}},
                      {"Zeq1", s.Zeq1},
                      {"theta1", s.theta1},
                      {"Zeq2", s.Zeq2},
                      {"theta2", s.theta2},
                      {"Pm", s.Pm},
                      {"Pe", s.Pe},
                      {"D", s.D}};
  if (s.has_equilibrium()) {
    j["sep"] = {*s.sep_delta(), 0.0};
    j["uep"] = {*s.uep_delta(), 0.0};
  } else {
    j["sep"] = nullptr;
    j["uep"] = nullptr;
  }
  return j;
}

std::string equilibrium_text(const std::optional<double>& delta) {
  return delta ? fmt::format("{:9.5f}", *delta) : std::string("     none");
}

void run(const CommonOptions& common) {
  const GflModel model(load_params(common));
  const Params& p = model.params();
  const StageModel& normal = model.stage(Stage::kPreFault);
  const Eigen::Vector2cd eig = normal.jacobian({model.sep_delta(), 0.0}).eigenvalues();
  const double inception = model.fault_start()[1];
  const auto label = paper::scr_label(p);

  if (common.json) {
    nlohmann::json j = stage_json(normal);
    j["stages"] = {{"pre-fault", stage_json(normal)},
                   {"fault", stage_json(model.stage(Stage::kFault))},
                   {"post-fault", stage_json(model.stage(Stage::kPostFault))}};
    j["scr"] = scr(model);
    j["scr_definition"] = kScrDefinition;
    j["scr_paper_label"] = label ? nlohmann::json(*label) : nlohmann::json(nullptr);
    j["inception_jump"] = inception;
    j["sep_eigenvalues"] = {{eig[0].real(), eig[0].imag()}, {eig[1].real(), eig[1].imag()}};
    nlohmann::json params;
    for (const auto& info : param_table()) params[info.key] = p.*info.member;
    j["params"] = params;
    print_json(j);
    return;
  }
  fmt::print("GFL converter model (SPEC §1); per unit on {} MVA, {} kV, Z_base = {} ohm\n",
             kBasePowerMVA, kBaseVoltageKV, kBaseImpedanceOhm);
  fmt::print("Parameters:");
  for (const auto& info : param_table())
    fmt::print(" {}={:g} {}", info.key, p.*info.member, info.unit);
  fmt::print("\n  (R_f = {:g} ohm = {:.6g} p.u.)\n\n", p.Rf_ohm, ohm_to_pu(p.Rf_ohm));
  fmt::print("{:<11} {:>8} {:>9} {:>8} {:>9} {:>12} {:>12} {:>8} {:>9} {:>9}\n", "stage", "Zeq1",
             "theta1", "Zeq2", "theta2", "Pm", "Pe", "D", "SEP", "UEP");
  fmt::print("{:<11} {:>8} {:>9} {:>8} {:>9} {:>12} {:>12} {:>8} {:>9} {:>9}\n", "", "p.u.", "rad",
             "p.u.", "rad", "rad/s^2", "rad/s^2", "1/s", "rad", "rad");
  for (Stage st : {Stage::kPreFault, Stage::kFault, Stage::kPostFault}) {
    const StageModel& s = model.stage(st);
    fmt::print("{:<11} {:8.5f} {:9.5f} {:8.5f} {:9.5f} {:12.5f} {:12.5f} {:8.5f} {} {}\n",
               stage_name(st), s.Zeq1, s.theta1, s.Zeq2, s.theta2, s.Pm, s.Pe, s.D,
               equilibrium_text(s.sep_delta()), equilibrium_text(s.uep_delta()));
  }
  fmt::print(
      "\nOperating point: SEP (delta, omega) = ({:.6f} rad, 0 rad/s); nearest UEPs at "
      "{:.6f} rad and {:.6f} rad\n",
      model.sep_delta(), model.uep_delta(), model.uep_delta() - 2 * kPi);
  fmt::print("Linearisation at the SEP: eigenvalues {:.4f} {:+.4f}i 1/s and {:.4f} {:+.4f}i 1/s\n",
             eig[0].real(), eig[0].imag(), eig[1].real(), eig[1].imag());
  fmt::print("Switching jump at fault inception: omega 0 -> {:.4f} rad/s (K_p dU_cq; SPEC §1)\n",
             inception);
  fmt::print("SCR = {:.4f} with SCR := {}", scr(model), kScrDefinition);
  if (label) fmt::print("; the paper labels this system {:.4f}", *label);
  fmt::print("\n");
}

}  // namespace

void register_model(CLI::App& app) {
  auto* command = app.add_subcommand("model", "Stages, equilibria, switching jump and SCR");
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*command, *common);
  command->callback([common] { run(*common); });
}

}  // namespace lyapkit::cli

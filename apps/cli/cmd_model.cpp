// `lyapkit model`: the three stages, equilibria, switching jump and SCR (SPEC §1); with
// `--model NAME|FILE.toml`, a model file's stages, equilibria and eigenvalues (SPEC §8).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <complex>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "lib/error.h"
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

struct ModelCommand {
  CommonOptions common;
  std::optional<std::string> model;
};

// "1.5 rad" (a state's value with its unit, if it has one).
std::string with_unit(double value, const StateInfo& state) {
  return state.unit.empty() ? fmt::format("{:.6g}", value)
                            : fmt::format("{:.6g} {}", value, state.unit);
}

// One stage of a model file: its numbers, equations, equilibrium (the scenario's for the pre-
// and post-fault stages; Newton from the pre-fault one for the fault stage, which may have none)
// and the eigenvalues of its linearisation there.
struct StageReport {
  Stage stage;
  const ExpressionSystem* system;
  std::optional<Eigen::VectorXd> equilibrium;
  Eigen::VectorXcd eigenvalues;
};

std::vector<StageReport> stage_reports(const ModelFile& file) {
  const FaultScenario& scenario = file.scenario();
  std::vector<StageReport> out;
  for (Stage st : {Stage::kPreFault, Stage::kFault, Stage::kPostFault}) {
    if (st == Stage::kFault && !scenario.has_fault()) continue;
    StageReport r{st, &file.stage(st), std::nullopt, {}};
    if (st == Stage::kPreFault) r.equilibrium = scenario.pre_fault_equilibrium();
    if (st == Stage::kPostFault) r.equilibrium = scenario.post_fault_equilibrium();
    if (st == Stage::kFault)
      r.equilibrium = newton_equilibrium(*r.system, scenario.pre_fault_equilibrium());
    if (r.equilibrium) r.eigenvalues = r.system->jacobian(*r.equilibrium).eigenvalues();
    out.push_back(r);
  }
  return out;
}

void run_model_file(const ModelCommand& cmd) {
  refuse_config_with_model(cmd.common.config);
  const ModelFile file = load_model_file(*cmd.model, cmd.common.sets);
  const FaultScenario& scenario = file.scenario();
  const std::vector<StateInfo>& states = file.stage(Stage::kPreFault).states();
  const std::vector<StageReport> reports = stage_reports(file);
  if (cmd.common.json) {
    nlohmann::json state_list = nlohmann::json::array(), stages;
    for (const StateInfo& s : states)
      state_list.push_back({{"name", s.name},
                            {"unit", s.unit},
                            {"period", s.period ? nlohmann::json(*s.period) : nullptr}});
    for (const StageReport& r : reports) {
      nlohmann::json params, derived, eig = nlohmann::json::array();
      for (const NamedValue& v : r.system->parameters()) params[v.name] = v.value;
      for (const NamedValue& v : r.system->derived()) derived[v.name] = v.value;
      for (const auto& e : r.eigenvalues) eig.push_back({e.real(), e.imag()});
      nlohmann::json eq = nullptr;
      if (r.equilibrium)
        eq = std::vector<double>(r.equilibrium->data(),
                                 r.equilibrium->data() + r.equilibrium->size());
      stages[stage_name(r.stage)] = {
          {"parameters", params},
          {"derived", derived},
          {"equations", r.system->equations()},
          {"equilibrium", eq},
          {"eigenvalues", r.equilibrium ? eig : nlohmann::json(nullptr)},
          {"hyperbolic", r.equilibrium && is_hyperbolic(r.system->jacobian(*r.equilibrium))},
          // Stable by its linearisation: Hurwitz and far enough from the imaginary axis.
          {"hurwitz", r.equilibrium && is_hyperbolic(r.system->jacobian(*r.equilibrium)) &&
                          is_hurwitz(r.system->jacobian(*r.equilibrium))}};
    }
    const Eigen::VectorXd& sep = scenario.post_fault_equilibrium();
    nlohmann::json j = {{"model", file.name()},
                        {"description", file.description()},
                        {"source", file.source()},
                        {"states", state_list},
                        {"stages", stages},
                        {"sep", std::vector<double>(sep.data(), sep.data() + sep.size())},
                        {"has_fault", scenario.has_fault()},
                        {"has_jump", scenario.has_jump()}};
    if (scenario.has_fault()) {
      const Eigen::VectorXd x = scenario.fault_start();
      j["fault_start"] = std::vector<double>(x.data(), x.data() + x.size());
    }
    print_json(j);
    return;
  }
  fmt::print("Model {}: {} ({}), {} states\n", file.name(), file.description(), file.source(),
             file.dimension());
  for (const StateInfo& s : states)
    fmt::print("  {} [{}]{}\n", s.name, s.unit.empty() ? "-" : s.unit,
               s.period ? fmt::format(", periodic with period {:.6g} {}", *s.period, s.unit)
                        : std::string());
  for (const StageReport& r : reports) {
    fmt::print("\n{} stage:\n  parameters:", stage_name(r.stage));
    for (const NamedValue& v : r.system->parameters()) fmt::print(" {}={:g}", v.name, v.value);
    if (!r.system->derived().empty()) {
      fmt::print("\n  derived:");
      for (const NamedValue& v : r.system->derived()) fmt::print(" {}={:.6g}", v.name, v.value);
    }
    fmt::print("\n");
    const std::vector<std::string> eqs = r.system->equations();
    for (size_t i = 0; i < eqs.size(); ++i) fmt::print("  d{}/dt = {}\n", states[i].name, eqs[i]);
    if (!r.equilibrium) {
      fmt::print("  equilibrium: none found by Newton from the pre-fault one\n");
      continue;
    }
    std::vector<std::string> at;
    for (int i = 0; i < file.dimension(); ++i)
      at.push_back(fmt::format("{} = {}", states[static_cast<size_t>(i)].name,
                               with_unit((*r.equilibrium)[i], states[static_cast<size_t>(i)])));
    std::vector<std::string> eig;
    for (const auto& e : r.eigenvalues)
      eig.push_back(fmt::format("{:.6g}{:+.6g}i", e.real(), e.imag()));
    const Eigen::MatrixXd a = r.system->jacobian(*r.equilibrium);
    fmt::print("  equilibrium: {}\n  eigenvalues of the linearisation there: {} 1/s{}\n",
               fmt::join(at, ", "), fmt::join(eig, ", "),
               !is_hyperbolic(a) ? " (not hyperbolic: the linearisation does not decide stability)"
               : is_hurwitz(a)   ? " (Hurwitz: stable)"
                                 : " (not Hurwitz)");
  }
  if (scenario.has_fault()) {
    const Eigen::VectorXd x = scenario.fault_start();
    std::vector<std::string> at;
    for (int i = 0; i < file.dimension(); ++i)
      at.push_back(with_unit(x[i], states[static_cast<size_t>(i)]));
    fmt::print("\nState at fault inception ({}): ({})\n",
               scenario.has_jump() ? "after the jump map" : "no jump map: states continuous",
               fmt::join(at, ", "));
  } else {
    fmt::print("\nNo [fault] stage: the model has no clearing time\n");
  }
}

void run(const ModelCommand& cmd) {
  if (!is_builtin_gfl(cmd.model)) return run_model_file(cmd);
  const CommonOptions& common = cmd.common;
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
  auto cmd = std::make_shared<ModelCommand>();
  add_common_options(*command, cmd->common);
  add_model_option(*command, cmd->model);
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli

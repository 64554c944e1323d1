#include "solvers/model_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <complex>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "lib/gfl/paper_reference.h"
#include "lib/units.h"
#include "solvers/report_json_internal.h"

namespace lyapkit {

using internal::vector_json;
using nlohmann::json;

namespace {

// --- the built-in GFL converter ---

json stage_json(const StageModel& s) {
  json j = {{"Zl_eff", {s.Zl_eff.real(), s.Zl_eff.imag()}},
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

Eigen::Vector2cd sep_eigenvalues(const GflModel& model) {
  return model.stage(Stage::kPreFault).jacobian({model.sep_delta(), 0.0}).eigenvalues();
}

// The parameters and the table of the three stages.
void add_stage_table(std::string& out, const GflModel& model) {
  auto to = std::back_inserter(out);
  const Params& p = model.params();
  fmt::format_to(to, "GFL converter model (SPEC §1); per unit on {} MVA, {} kV, Z_base = {} ohm\n",
                 kBasePowerMVA, kBaseVoltageKV, kBaseImpedanceOhm);
  fmt::format_to(to, "Parameters:");
  for (const auto& info : param_table())
    fmt::format_to(to, " {}={:g} {}", info.key, p.*info.member, info.unit);
  fmt::format_to(to, "\n  (R_f = {:g} ohm = {:.6g} p.u.)\n\n", p.Rf_ohm, ohm_to_pu(p.Rf_ohm));
  fmt::format_to(to, "{:<11} {:>8} {:>9} {:>8} {:>9} {:>12} {:>12} {:>8} {:>9} {:>9}\n", "stage",
                 "Zeq1", "theta1", "Zeq2", "theta2", "Pm", "Pe", "D", "SEP", "UEP");
  fmt::format_to(to, "{:<11} {:>8} {:>9} {:>8} {:>9} {:>12} {:>12} {:>8} {:>9} {:>9}\n", "", "p.u.",
                 "rad", "p.u.", "rad", "rad/s^2", "rad/s^2", "1/s", "rad", "rad");
  for (Stage st : {Stage::kPreFault, Stage::kFault, Stage::kPostFault}) {
    const StageModel& s = model.stage(st);
    fmt::format_to(to, "{:<11} {:8.5f} {:9.5f} {:8.5f} {:9.5f} {:12.5f} {:12.5f} {:8.5f} {} {}\n",
                   stage_name(st), s.Zeq1, s.theta1, s.Zeq2, s.theta2, s.Pm, s.Pe, s.D,
                   equilibrium_text(s.sep_delta()), equilibrium_text(s.uep_delta()));
  }
}

// --- a model file ---

// One stage of a model file: its equilibrium (the scenario's for the pre- and post-fault
// stages; Newton from the pre-fault one for the fault stage, which may have none) and the
// eigenvalues of its linearisation there.
struct StageReport {
  Stage stage;
  const ExpressionSystem* system;
  std::optional<Eigen::VectorXd> equilibrium;
  Eigen::VectorXcd eigenvalues;
  bool hyperbolic = false, hurwitz = false;  // of the linearisation at the equilibrium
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
    if (r.equilibrium) {
      const Eigen::MatrixXd a = r.system->jacobian(*r.equilibrium);
      r.eigenvalues = a.eigenvalues();
      r.hyperbolic = is_hyperbolic(a);
      r.hurwitz = r.hyperbolic && is_hurwitz(a);
    }
    out.push_back(r);
  }
  return out;
}

json stage_json(const StageReport& r) {
  json params, derived, eig = json::array();
  for (const NamedValue& v : r.system->parameters()) params[v.name] = v.value;
  for (const NamedValue& v : r.system->derived()) derived[v.name] = v.value;
  for (const auto& e : r.eigenvalues) eig.push_back({e.real(), e.imag()});
  return {{"parameters", params},
          {"derived", derived},
          {"equations", r.system->equations()},
          {"equilibrium", r.equilibrium ? vector_json(*r.equilibrium) : json(nullptr)},
          {"eigenvalues", r.equilibrium ? eig : json(nullptr)},
          {"hyperbolic", r.hyperbolic},
          // Stable by its linearisation: Hurwitz and far enough from the imaginary axis.
          {"hurwitz", r.hurwitz}};
}

// "1.5 rad" (a state's value with its unit, if it has one).
std::string with_unit(double value, const StateInfo& state) {
  return state.unit.empty() ? fmt::format("{:.6g}", value)
                            : fmt::format("{:.6g} {}", value, state.unit);
}

// The values of `x`, one per state, each with its unit ("NAME = " before each with `named`).
std::vector<std::string> state_texts(const Eigen::VectorXd& x, const std::vector<StateInfo>& states,
                                     bool named) {
  std::vector<std::string> out;
  for (int i = 0; i < x.size(); ++i) {
    const StateInfo& s = states[static_cast<size_t>(i)];
    out.push_back(named ? fmt::format("{} = {}", s.name, with_unit(x[i], s)) : with_unit(x[i], s));
  }
  return out;
}

void add_stage(std::string& out, const StageReport& r, const std::vector<StateInfo>& states) {
  auto to = std::back_inserter(out);
  fmt::format_to(to, "\n{} stage:\n  parameters:", stage_name(r.stage));
  for (const NamedValue& v : r.system->parameters())
    fmt::format_to(to, " {}={:g}", v.name, v.value);
  if (!r.system->derived().empty()) {
    fmt::format_to(to, "\n  derived:");
    for (const NamedValue& v : r.system->derived())
      fmt::format_to(to, " {}={:.6g}", v.name, v.value);
  }
  fmt::format_to(to, "\n");
  const std::vector<std::string> eqs = r.system->equations();
  for (size_t i = 0; i < eqs.size(); ++i)
    fmt::format_to(to, "  d{}/dt = {}\n", states[i].name, eqs[i]);
  if (!r.equilibrium) {
    fmt::format_to(to, "  equilibrium: none found by Newton from the pre-fault one\n");
    return;
  }
  std::vector<std::string> eig;
  for (const auto& e : r.eigenvalues)
    eig.push_back(fmt::format("{:.6g}{:+.6g}i", e.real(), e.imag()));
  fmt::format_to(to, "  equilibrium: {}\n  eigenvalues of the linearisation there: {} 1/s{}\n",
                 fmt::join(state_texts(*r.equilibrium, states, true), ", "), fmt::join(eig, ", "),
                 !r.hyperbolic ? " (not hyperbolic: the linearisation does not decide stability)"
                 : r.hurwitz   ? " (Hurwitz: stable)"
                               : " (not Hurwitz)");
}

}  // namespace

std::string to_json(const GflModel& model) {
  const Params& p = model.params();
  const Eigen::Vector2cd eig = sep_eigenvalues(model);
  const auto label = paper::scr_label(p);
  json j = stage_json(model.stage(Stage::kPreFault));
  j["stages"] = {{"pre-fault", stage_json(model.stage(Stage::kPreFault))},
                 {"fault", stage_json(model.stage(Stage::kFault))},
                 {"post-fault", stage_json(model.stage(Stage::kPostFault))}};
  j["scr"] = scr(model);
  j["scr_definition"] = kScrDefinition;
  j["scr_paper_label"] = label ? json(*label) : json(nullptr);
  j["inception_jump"] = model.fault_start()[1];
  j["sep_eigenvalues"] = {{eig[0].real(), eig[0].imag()}, {eig[1].real(), eig[1].imag()}};
  json params;
  for (const auto& info : param_table()) params[info.key] = p.*info.member;
  j["params"] = params;
  return internal::json_text(j);
}

std::string report(const GflModel& model) {
  std::string out;
  add_stage_table(out, model);
  auto to = std::back_inserter(out);
  const Eigen::Vector2cd eig = sep_eigenvalues(model);
  fmt::format_to(to,
                 "\nOperating point: SEP (delta, omega) = ({:.6f} rad, 0 rad/s); nearest UEPs at "
                 "{:.6f} rad and {:.6f} rad\n",
                 model.sep_delta(), model.uep_delta(), model.uep_delta() - 2 * kPi);
  fmt::format_to(
      to, "Linearisation at the SEP: eigenvalues {:.4f} {:+.4f}i 1/s and {:.4f} {:+.4f}i 1/s\n",
      eig[0].real(), eig[0].imag(), eig[1].real(), eig[1].imag());
  fmt::format_to(
      to, "Switching jump at fault inception: omega 0 -> {:.4f} rad/s (K_p dU_cq; SPEC §1)\n",
      model.fault_start()[1]);
  fmt::format_to(to, "SCR = {:.4f} with SCR := {}", scr(model), kScrDefinition);
  if (const auto label = paper::scr_label(model.params()))
    fmt::format_to(to, "; the paper labels this system {:.4f}", *label);
  fmt::format_to(to, "\n");
  return out;
}

std::string to_json(const ModelFile& file) {
  const FaultScenario& scenario = file.scenario();
  json states = json::array(), stages;
  for (const StateInfo& s : file.stage(Stage::kPreFault).states())
    states.push_back(
        {{"name", s.name}, {"unit", s.unit}, {"period", s.period ? json(*s.period) : nullptr}});
  for (const StageReport& r : stage_reports(file)) stages[stage_name(r.stage)] = stage_json(r);
  json j = {{"model", file.name()},
            {"description", file.description()},
            {"source", file.source()},
            {"states", states},
            {"stages", stages},
            {"sep", vector_json(scenario.post_fault_equilibrium())},
            {"has_fault", scenario.has_fault()},
            {"has_jump", scenario.has_jump()}};
  if (scenario.has_fault()) j["fault_start"] = vector_json(scenario.fault_start());
  return internal::json_text(j);
}

std::string report(const ModelFile& file) {
  const FaultScenario& scenario = file.scenario();
  const std::vector<StateInfo>& states = file.stage(Stage::kPreFault).states();
  std::string out = fmt::format("Model {}: {} ({}), {} states\n", file.name(), file.description(),
                                file.source(), file.dimension());
  auto to = std::back_inserter(out);
  for (const StateInfo& s : states)
    fmt::format_to(to, "  {} [{}]{}\n", s.name, s.unit.empty() ? "-" : s.unit,
                   s.period ? fmt::format(", periodic with period {:.6g} {}", *s.period, s.unit)
                            : std::string());
  for (const StageReport& r : stage_reports(file)) add_stage(out, r, states);
  if (!scenario.has_fault()) {
    fmt::format_to(to, "\nNo [fault] stage: the model has no clearing time\n");
    return out;
  }
  fmt::format_to(to, "\nState at fault inception ({}): ({})\n",
                 scenario.has_jump() ? "after the jump map" : "no jump map: states continuous",
                 fmt::join(state_texts(scenario.fault_start(), states, false), ", "));
  return out;
}

}  // namespace lyapkit

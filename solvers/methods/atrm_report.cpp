#include "solvers/methods/atrm_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iterator>
#include <nlohmann/json.hpp>

#include "lib/gfl/gfl_system.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/methods/atrm_2d_internal.h"
#include "solvers/report_json_internal.h"
#include "solvers/state_fields.h"

namespace lyapkit {

namespace {

bool is_builtin(const FaultScenario& scenario) {
  return dynamic_cast<const GflSystem*>(&scenario.stage(Stage::kPostFault)) != nullptr;
}

double rf_ohm(const FaultScenario& scenario) {
  return scenario.stage(Stage::kPostFault).value_of("Rf_ohm");
}

nlohmann::json number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// fmt `spec` applied to v, or "none".
std::string optional_text(const std::optional<double>& v, const char* spec) {
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string("none");
}

nlohmann::json vector_json(const Eigen::VectorXd& x) {
  return std::vector<double>(x.data(), x.data() + x.size());
}

// The fields of one expansion that the built-in and a model file share.
nlohmann::json expansion_row(const AtrmExpansion& x) {
  return {{"degree", x.degree},
          {"t_s", x.t_s},
          {"t_used", x.t_used},
          {"t_s_found", x.t_s_found},
          {"fell_back", x.fell_back},
          {"check_c", number(x.check.c)},
          {"check_sampled", x.check.verified},
          {"sampled", x.sampled},
          {"reason", x.reason.empty() ? nlohmann::json() : nlohmann::json(x.reason)},
          {"t_s_reason", x.t_s_reason},
          {"closed_form_residual", x.closed_form_residual},
          {"ecct", number(x.ecct)},
          {"level_evaluations", x.level_evaluations},
          {"seconds", x.seconds}};
}

// The fields of the whole run that the built-in and a model file share: the start, the degrees,
// each expansion's t_s and which expansion is reported.
nlohmann::json run_fields(const AtrmResult& r) {
  nlohmann::json ts = nlohmann::json::array(), degrees = nlohmann::json::array();
  for (const auto& x : r.expansions) {
    ts.push_back(x.t_s);
    degrees.push_back(x.degree);
  }
  return {{"k0", r.k0},
          {"start_level", number(r.start_level)},
          {"sound_start", r.sound_start},
          {"degrees", degrees},
          {"t_s", ts},
          {"degree", r.reported().degree},
          {"reported", r.best ? "best sampled expansion" : "last expansion (none sampled)"}};
}

// The prover's word on the reported region: "certified", "refuted" or "not decided" (also when
// it did not run).
const char* decision_text(const std::optional<CertifyResult>& c) {
  return c ? decision_name(c->decision) : "not decided";
}

// The lines of the prover's decision on the reported region {V <= k0}: the word, why, and the
// boxes it could not decide (or its counterexample); `not_run` says why there is none (c null).
void decision_lines(std::string& out, const CertifyResult* c, const std::string& not_run) {
  const auto o = std::back_inserter(out);
  fmt::format_to(o, "certified     {}\n", c && c->certified ? "yes" : "no");
  if (!c) {
    fmt::format_to(o, "decision      not decided  ({})\n", not_run);
    return;
  }
  fmt::format_to(o, "decision      {}  (interval proof of {{V <= k0}}: {})\n",
                 decision_name(c->decision), c->proof.message);
  for (const CertifyBox& b : c->proof.failing)
    fmt::format_to(o, "  failing {:>8}: centre ({:.6g}), width ({:.3g}): {}\n", b.kind,
                   fmt::join(b.centre, ", "), fmt::join(b.width, ", "), b.why);
}

// "t_s" of the table: the time found, or ">t" when the search ran to its end.
std::string t_s_text(const AtrmExpansion& x) {
  return x.t_s_found ? fmt::format("{:.5f}", x.t_s) : fmt::format(">{:.3g}", x.t_s);
}

// The line naming the reported expansion.
std::string result_line(const AtrmResult& r) {
  return fmt::format(
      "result        N = {} (* above; {})\n", r.reported().degree,
      r.best ? "the best sampled expansion" : "the last expansion: none passes the sampled check");
}

// "sampled", "sampled, no growth" (t_used = 0: V is the previous expansion's) or "level check
// failed": the expansion's sampled level check (only the reported one is proved).
const char* status(const AtrmResult& r, const AtrmExpansion& x) {
  if (!x.sampled) return "level check failed";
  return &x != &r.expansions.front() && x.t_used == 0 ? "sampled, no growth" : "sampled";
}

nlohmann::json builtin_row(const AtrmResult& r, const AtrmExpansion& x) {
  nlohmann::json row = expansion_row(x);
  row.update({{"level", x.level},
              {"status", status(r, x)},
              {"area", number(x.area)},
              {"error", number(x.error)},
              {"adaptive",
               {{"t", x.adaptive_t},
                {"level", x.adaptive_level},
                {"sampled", x.adaptive_sampled},
                {"area", number(x.adaptive_area)},
                {"ecct", number(x.adaptive_ecct)}}}});
  return row;
}

// Where the start is not a Lyapunov function: V̇0 ≥ 0 arcs of {V0 = k0}.
std::vector<internal::PositiveArc> start_arcs(const AtrmResult& r, const FaultScenario& scenario) {
  return internal::positive_vdot_arcs(dense2(r.V0, "atrm"), r.k0, post_fault_field(scenario));
}

nlohmann::json arcs_json(const std::vector<internal::PositiveArc>& arcs) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& a : arcs)
    j.push_back({{"theta", {a.theta_begin, a.theta_end}},
                 {"from", {a.begin[0], a.begin[1]}},
                 {"to", {a.end[0], a.end[1]}},
                 {"worst", {a.worst[0], a.worst[1]}},
                 {"max_vdot", a.max_vdot}});
  return j;
}

std::string builtin_json(const AtrmResult& r, const FaultScenario& scenario, double seconds) {
  const AtrmExpansion& shown = r.reported();
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& x : r.expansions) rows.push_back(builtin_row(r, x));
  nlohmann::json coefficients = nlohmann::json::array();
  for (const auto& t : dense2(shown.V, "atrm").terms()) coefficients.push_back({t.i, t.j, t.value});
  nlohmann::json j = {{"rf_ohm", rf_ohm(scenario)},
                      {"v0", {r.V0.at({2, 0}), r.V0.at({1, 1}), r.V0.at({0, 2})}},
                      {"level", shown.level},
                      {"area", number(shown.area)},
                      {"ecct", number(shown.ecct)},
                      {"cct", number(r.cct)},
                      {"error", number(shown.error)},
                      {"ecct_message", r.ecct_message},
                      {"sampled", r.sampled},
                      {"certified", r.certified},
                      {"decision", decision_text(r.certificate)},
                      {"conservative", r.conservative},
                      {"expansions", rows},
                      {"message", r.message},
                      {"start_vdot_positive_arcs", arcs_json(start_arcs(r, scenario))},
                      {"coefficients", coefficients},
                      {"seconds", seconds}};
  j.update(run_fields(r));
  j["certify"] = nlohmann::json::parse(to_json(*r.certificate));
  return internal::json_text(j);
}

// The built-in's table of expansions, the adaptive runs and each expansion's reason.
void builtin_expansion_lines(std::string& out, const AtrmResult& r) {
  const auto o = std::back_inserter(out);
  fmt::format_to(o, "  {:>4} {:>9} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9} {:>7} {:>7}\n", "N",
                 "t_s s", "level", "check c", "area", "eCCT s", "CCT s", "error %", "sampled",
                 "time s");
  for (const auto& x : r.expansions)
    fmt::format_to(o, "{} {:>4} {:>9} {:>10.5f} {:>10} {:>9} {:>9} {:>9} {:>9} {:>7} {:>7.2f}\n",
                   &x == &r.reported() ? '*' : ' ', x.degree, t_s_text(x), x.level,
                   optional_text(x.check.c, "{:.5f}"), optional_text(x.area, "{:.3f}"),
                   optional_text(x.ecct, "{:.5f}"), optional_text(r.cct, "{:.5f}"),
                   x.error ? fmt::format("{:+.3f}", 100 * *x.error) : "-", x.sampled ? "yes" : "no",
                   x.seconds);
  for (const auto& x : r.expansions)
    if (x.adaptive_sampled)
      fmt::format_to(o, "adaptive N = {}: t = {:.5f}, level {:.5f}, area {}, eCCT {} s\n", x.degree,
                     x.adaptive_t, x.adaptive_level, optional_text(x.adaptive_area, "{:.3f}"),
                     optional_text(x.adaptive_ecct, "{:.5f}"));
  for (const auto& x : r.expansions) {
    fmt::format_to(o, "N = {:>2} {}: t_s {}\n", x.degree, status(r, x), x.t_s_reason);
    if (!x.sampled) fmt::format_to(o, "        {}\n", x.reason);
  }
}

std::string builtin_report(const AtrmResult& r, const FaultScenario& scenario, double seconds) {
  std::string out = fmt::format(
      "ATRM, V0 = {:.6g} x1^2 {:+.6g} x1 x2 {:+.6g} x2^2, k0 = {:.6g}{}, R_f = {:g} ohm\n",
      r.V0.at({2, 0}), r.V0.at({1, 1}), r.V0.at({0, 2}), r.k0,
      r.sound_start ? fmt::format(" (sound start, its sampled level {:.6g})", *r.start_level)
                    : std::string(" (not a Lyapunov start)"),
      rf_ohm(scenario));
  const auto o = std::back_inserter(out);
  builtin_expansion_lines(out, r);
  for (const auto& a : start_arcs(r, scenario))
    fmt::format_to(o,
                   "V0dot >= 0 on {{V0 = k0}} from ({:.4f} rad, {:.4f} rad/s) to ({:.4f} rad, "
                   "{:.4f} rad/s), max {:.4g} at ({:.4f} rad, {:.4f} rad/s)\n",
                   a.begin[0], a.begin[1], a.end[0], a.end[1], a.max_vdot, a.worst[0], a.worst[1]);
  out += result_line(r);
  decision_lines(out, &*r.certificate, "");
  fmt::format_to(o, "eCCT          {}\n", r.ecct_message);
  fmt::format_to(o, "conservative  {}\n", r.conservative ? "yes" : "no");
  fmt::format_to(o, "              {}\n", r.message);
  fmt::format_to(o, "seconds       {:.2f}\n", seconds);
  return out;
}

std::string model_json(const AtrmResult& r, const FaultScenario& scenario, const std::string& model,
                       double seconds) {
  const bool fault = scenario.has_fault();
  const std::optional<EcctResult>& e = r.ecct;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& x : r.expansions) rows.push_back(expansion_row(x));
  nlohmann::json terms = nlohmann::json::array();
  for (const auto& t : r.reported().V.terms()) terms.push_back({t.alpha, t.value});
  nlohmann::json j = {
      {"model", model},
      {"sep", vector_json(scenario.post_fault_equilibrium())},
      {"v0", r.V0.part(2)},
      {"level", r.k0},
      {"check_c", number(r.reported().check.c)},
      {"level_sampled", r.reported().check.verified},
      {"ecct", e ? number(e->ecct) : nullptr},
      {"cct", e ? number(e->cct) : nullptr},
      {"error", e ? number(e->error) : nullptr},
      {"ecct_message", e       ? e->message
                       : fault ? "no sampled expansion"
                               : "the model has no [fault] stage"},
      {"sampled", r.sampled},
      {"certified", r.certified},
      {"decision", decision_text(r.certificate)},
      {"certify", r.certificate ? nlohmann::json::parse(to_json(*r.certificate)) : nullptr},
      {"conservative", fault ? nlohmann::json(r.conservative) : nullptr},
      {"coverage", number(r.coverage.value)},
      {"coverage_note", r.coverage.note},
      {"reference",
       {{"method", r.reference.method},
        {"points", r.reference.count},
        {"settled", r.reference.settled_count}}},
      {"expansions", rows},
      {"message", r.message},
      {"coefficients", terms},
      {"seconds", seconds}};
  j.update(run_fields(r));
  add_state_fields(j, scenario.stage(Stage::kPostFault).states());
  return internal::json_text(j);
}

// A model file's first line: its states and the start.
std::string model_title(const AtrmResult& r, const FaultScenario& scenario,
                        const std::string& model) {
  const auto& states = scenario.stage(Stage::kPostFault).states();
  const std::string state_text = state_list_text(states);
  return fmt::format(
      "ATRM of model {} ({} states: {}), k0 = {:.6g}{}\n", model, states.size(), state_text, r.k0,
      r.sound_start ? fmt::format(" (below the start's sampled level {:.6g})", *r.start_level)
                    : std::string(" (not a sampled Lyapunov start)"));
}

void model_expansion_lines(std::string& out, const AtrmResult& r) {
  const auto o = std::back_inserter(out);
  fmt::format_to(o, "  {:>4} {:>9} {:>10} {:>9} {:>7} {:>7}\n", "N", "t_s s", "check c", "eCCT s",
                 "sampled", "time s");
  for (const auto& x : r.expansions)
    fmt::format_to(o, "{} {:>4} {:>9} {:>10} {:>9} {:>7} {:>7.2f}\n",
                   &x == &r.reported() ? '*' : ' ', x.degree, t_s_text(x),
                   optional_text(x.check.c, "{:.5f}"), optional_text(x.ecct, "{:.5f}"),
                   x.sampled ? "yes" : "no", x.seconds);
  for (const auto& x : r.expansions) {
    fmt::format_to(o, "N = {:>2} {}: t_s {}\n", x.degree,
                   x.sampled ? "sampled" : "level check failed", x.t_s_reason);
    if (!x.sampled) fmt::format_to(o, "        {}\n", x.reason);
  }
}

std::string model_report(const AtrmResult& r, const FaultScenario& scenario,
                         const std::string& model, double seconds) {
  std::string out = model_title(r, scenario, model);
  const auto o = std::back_inserter(out);
  model_expansion_lines(out, r);
  out += result_line(r);
  decision_lines(
      out, r.certificate ? &*r.certificate : nullptr,
      fmt::format("more than {} states: the interval prover does not run", kMaxCertifyStates));
  fmt::format_to(o, "coverage      {}\n",
                 r.coverage.value
                     ? fmt::format("{:.1f}% of the settled reference points ({}; {} of {} settled)",
                                   100 * *r.coverage.value, r.reference.method,
                                   r.reference.settled_count, r.reference.count)
                     : r.coverage.note);
  if (const std::optional<EcctResult>& e = r.ecct) {
    fmt::format_to(o, "eCCT          {}\n", optional_text(e->ecct, "{:.5f} s"));
    fmt::format_to(o, "real CCT      {}\n", optional_text(e->cct, "{:.5f} s"));
    fmt::format_to(o, "error         {} %\n",
                   e->error ? fmt::format("{:+.3f}", 100 * *e->error) : "-");
    fmt::format_to(o, "              {}\n", e->message);
  }
  const bool fault = scenario.has_fault();
  fmt::format_to(o, "conservative  {}\n",
                 !fault           ? "- (the model has no [fault] stage: no CCT)"
                 : r.conservative ? "yes"
                                  : "no");
  fmt::format_to(o, "              {}\n", r.message);
  fmt::format_to(o, "seconds       {:.2f}\n", seconds);
  return out;
}

}  // namespace

std::string to_json(const AtrmResult& r, const FaultScenario& scenario, const std::string& model,
                    double seconds) {
  return is_builtin(scenario) ? builtin_json(r, scenario, seconds)
                              : model_json(r, scenario, model, seconds);
}

std::string report(const AtrmResult& r, const FaultScenario& scenario, const std::string& model,
                   double seconds) {
  return is_builtin(scenario) ? builtin_report(r, scenario, seconds)
                              : model_report(r, scenario, model, seconds);
}

}  // namespace lyapkit

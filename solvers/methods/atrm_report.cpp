#include "solvers/methods/atrm_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iterator>
#include <nlohmann/json.hpp>

#include "lib/poly/two_variable_internal.h"
#include "solvers/methods/atrm_2d_internal.h"
#include "solvers/report_json_internal.h"
#include "solvers/state_fields.h"

namespace lyapkit {

namespace {

// The run had the swing form's kernel (System::swing_form: the built-in GFL's stages).
bool has_swing_form(const FaultScenario& scenario) {
  return scenario.stage(Stage::kPostFault).swing_form().has_value();
}

using internal::optional_json;
using internal::optional_text;
using internal::vector_json;

// "sampled", "sampled, no growth" (t_used = 0: V is the previous expansion's) or "level check
// failed": the expansion's sampled level check (only the reported one is proved).
const char* status(const AtrmResult& r, const AtrmExpansion& x) {
  if (!x.sampled) return "level check failed";
  return &x != &r.expansions.front() && x.t_used == 0 ? "sampled, no growth" : "sampled";
}

// One expansion; the swing form's kernel adds its level, status, area, error and adaptive run.
nlohmann::json expansion_row(const AtrmResult& r, const AtrmExpansion& x, bool swing) {
  nlohmann::json row = {{"degree", x.degree},
                        {"t_s", x.t_s},
                        {"t_used", x.t_used},
                        {"t_s_found", x.t_s_found},
                        {"fell_back", x.fell_back},
                        {"check_c", optional_json(x.check.c)},
                        {"check_sampled", x.check.verified},
                        {"sampled", x.sampled},
                        {"reason", x.reason.empty() ? nlohmann::json() : nlohmann::json(x.reason)},
                        {"t_s_reason", x.t_s_reason},
                        {"closed_form_residual", x.closed_form_residual},
                        {"ecct", optional_json(x.ecct)},
                        {"level_evaluations", x.level_evaluations},
                        {"seconds", x.seconds}};
  if (swing)
    row.update({{"level", x.level},
                {"status", status(r, x)},
                {"area", optional_json(x.area)},
                {"error", optional_json(x.error)},
                {"adaptive",
                 {{"t", x.adaptive_t},
                  {"level", x.adaptive_level},
                  {"sampled", x.adaptive_sampled},
                  {"area", optional_json(x.adaptive_area)},
                  {"ecct", optional_json(x.adaptive_ecct)}}}});
  return row;
}

// The prover's word on the reported region: "certified", "refuted" or "not decided" (also when
// it did not run).
const char* decision_text(const std::optional<CertifyResult>& c) {
  return c ? decision_name(c->decision) : "not decided";
}

// The lines of the prover's decision on the reported region {V <= k0}: the word, why, and the
// boxes it could not decide (or its counterexample), or why it did not run.
void decision_lines(std::string& out, const std::optional<CertifyResult>& c) {
  const auto o = std::back_inserter(out);
  fmt::format_to(o, "certified     {}\n", c && c->certified ? "yes" : "no");
  if (!c) {
    fmt::format_to(o,
                   "decision      not decided  (more than {} states: the interval prover does not "
                   "run)\n",
                   kMaxCertifyStates);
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

// The fields of the swing form's kernel (the built-in): its R_f, area, start arcs and
// coefficients [i, j, value].
nlohmann::json swing_fields(const AtrmResult& r, const FaultScenario& scenario) {
  nlohmann::json coefficients = nlohmann::json::array();
  for (const auto& t : dense2(r.reported().V, "atrm").terms())
    coefficients.push_back({t.i, t.j, t.value});
  return {{"rf_ohm", scenario.stage(Stage::kPostFault).value_of("Rf_ohm")},
          {"area", optional_json(r.reported().area)},
          {"start_vdot_positive_arcs", arcs_json(start_arcs(r, scenario))},
          {"coefficients", coefficients}};
}

// A model file's fields: its name, SEP, the reported check, the coverage of the reference domain
// and coefficients [alpha, value].
nlohmann::json model_fields(const AtrmResult& r, const FaultScenario& scenario,
                            const std::string& model) {
  nlohmann::json terms = nlohmann::json::array();
  for (const auto& t : r.reported().V.terms()) terms.push_back({t.alpha, t.value});
  nlohmann::json j = {{"model", model},
                      {"sep", vector_json(scenario.post_fault_equilibrium())},
                      {"check_c", optional_json(r.reported().check.c)},
                      {"level_sampled", r.reported().check.verified},
                      {"coverage", optional_json(r.coverage.value)},
                      {"coverage_note", r.coverage.note},
                      {"reference",
                       {{"method", r.reference.method},
                        {"points", r.reference.count},
                        {"settled", r.reference.settled_count}}},
                      {"coefficients", terms}};
  add_state_fields(j, scenario.stage(Stage::kPostFault).states());
  return j;
}

// The first line: the start (the built-in: V0 and R_f; a model file: its states).
std::string title(const AtrmResult& r, const FaultScenario& scenario, const std::string& model,
                  bool swing) {
  if (swing)
    return fmt::format(
        "ATRM, V0 = {:.6g} x1^2 {:+.6g} x1 x2 {:+.6g} x2^2, k0 = {:.6g}{}, R_f = {:g} ohm\n",
        r.V0.at({2, 0}), r.V0.at({1, 1}), r.V0.at({0, 2}), r.k0,
        r.sound_start ? fmt::format(" (sound start, its sampled level {:.6g})", *r.start_level)
                      : std::string(" (not a Lyapunov start)"),
        scenario.stage(Stage::kPostFault).value_of("Rf_ohm"));
  const auto& states = scenario.stage(Stage::kPostFault).states();
  return fmt::format("ATRM of model {} ({} states: {}), k0 = {:.6g}{}\n", model, states.size(),
                     state_list_text(states), r.k0,
                     r.sound_start
                         ? fmt::format(" (below the start's sampled level {:.6g})", *r.start_level)
                         : std::string(" (not a sampled Lyapunov start)"));
}

// The table of expansions (the swing form's kernel adds level, area, CCT and error columns), the
// adaptive runs and each expansion's reason.
void expansion_lines(std::string& out, const AtrmResult& r, bool swing) {
  struct Column {
    const char* name;
    int width;
    std::function<std::string(const AtrmExpansion&)> cell;
    bool swing_only;
  };
  const std::vector<Column> columns = {
      {"N", 4, [](const auto& x) { return std::to_string(x.degree); }, false},
      {"t_s s", 9, t_s_text, false},
      {"level", 10, [](const auto& x) { return fmt::format("{:.5f}", x.level); }, true},
      {"check c", 10, [](const auto& x) { return optional_text(x.check.c, "{:.5f}"); }, false},
      {"area", 9, [](const auto& x) { return optional_text(x.area, "{:.3f}"); }, true},
      {"eCCT s", 9, [](const auto& x) { return optional_text(x.ecct, "{:.5f}"); }, false},
      {"CCT s", 9,
       [&r](const auto&) { return optional_text(r.ecct ? r.ecct->cct : std::nullopt, "{:.5f}"); },
       true},
      {"error %", 9,
       [](const auto& x) { return x.error ? fmt::format("{:+.3f}", 100 * *x.error) : "-"; }, true},
      {"sampled", 7, [](const auto& x) { return x.sampled ? "yes" : "no"; }, false},
      {"time s", 7, [](const auto& x) { return fmt::format("{:.2f}", x.seconds); }, false}};
  const auto o = std::back_inserter(out);
  const auto row = [&](char mark, const auto& text) {
    out += mark;
    for (const Column& c : columns)
      if (swing || !c.swing_only) fmt::format_to(o, " {:>{}}", text(c), c.width);
    out += '\n';
  };
  row(' ', [](const Column& c) { return std::string(c.name); });
  for (const auto& x : r.expansions)
    row(&x == &r.reported() ? '*' : ' ', [&x](const Column& c) { return c.cell(x); });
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

}  // namespace

std::string AtrmReport::to_json() const {
  const AtrmResult& r = result;
  const std::optional<EcctResult>& e = r.ecct;
  const bool fault = scenario.has_fault();
  const bool swing = has_swing_form(scenario);
  nlohmann::json rows = nlohmann::json::array(), ts = nlohmann::json::array(),
                 degrees = nlohmann::json::array();
  for (const auto& x : r.expansions) {
    rows.push_back(expansion_row(r, x, swing));
    ts.push_back(x.t_s);
    degrees.push_back(x.degree);
  }
  nlohmann::json j = {
      {"k0", r.k0},
      {"start_level", optional_json(r.start_level)},
      {"sound_start", r.sound_start},
      {"degrees", degrees},
      {"t_s", ts},
      {"degree", r.reported().degree},
      {"reported", r.best ? "best sampled expansion" : "last expansion (none sampled)"},
      {"v0", r.V0.part(2)},
      {"level", r.k0},
      {"ecct", e ? optional_json(e->ecct) : nullptr},
      {"cct", e ? optional_json(e->cct) : nullptr},
      {"error", e ? optional_json(e->error) : nullptr},
      {"ecct_message", e       ? e->message
                       : fault ? "no sampled expansion"
                               : "the model has no [fault] stage"},
      {"sampled", r.sampled},
      {"certified", r.certified},
      {"decision", decision_text(r.certificate)},
      {"certify",
       r.certificate ? nlohmann::json::parse(lyapkit::to_json(*r.certificate)) : nullptr},
      {"conservative", fault ? nlohmann::json(r.conservative) : nullptr},
      {"expansions", rows},
      {"message", r.message},
      {"seconds", seconds}};
  j.update(swing ? swing_fields(r, scenario) : model_fields(r, scenario, model));
  return internal::json_text(j);
}

std::string AtrmReport::report() const {
  const AtrmResult& r = result;
  const bool swing = has_swing_form(scenario);
  std::string out = title(r, scenario, model, swing);
  const auto o = std::back_inserter(out);
  expansion_lines(out, r, swing);
  if (swing)
    for (const auto& a : start_arcs(r, scenario))
      fmt::format_to(o,
                     "V0dot >= 0 on {{V0 = k0}} from ({:.4f} rad, {:.4f} rad/s) to ({:.4f} rad, "
                     "{:.4f} rad/s), max {:.4g} at ({:.4f} rad, {:.4f} rad/s)\n",
                     a.begin[0], a.begin[1], a.end[0], a.end[1], a.max_vdot, a.worst[0],
                     a.worst[1]);
  fmt::format_to(
      o, "result        N = {} (* above; {})\n", r.reported().degree,
      r.best ? "the best sampled expansion" : "the last expansion: none passes the sampled check");
  decision_lines(out, r.certificate);
  const std::optional<EcctResult>& e = r.ecct;
  if (swing) {
    fmt::format_to(o, "eCCT          {}\n", e ? e->message : "");
  } else {
    fmt::format_to(
        o, "coverage      {}\n",
        r.coverage.value
            ? fmt::format("{:.1f}% of the settled reference points ({}; {} of {} settled)",
                          100 * *r.coverage.value, r.reference.method, r.reference.settled_count,
                          r.reference.count)
            : r.coverage.note);
    if (e) {
      fmt::format_to(o, "eCCT          {}\n", optional_text(e->ecct, "{:.5f} s"));
      fmt::format_to(o, "real CCT      {}\n", optional_text(e->cct, "{:.5f} s"));
      fmt::format_to(o, "error         {} %\n",
                     e->error ? fmt::format("{:+.3f}", 100 * *e->error) : "-");
      fmt::format_to(o, "              {}\n", e->message);
    }
  }
  fmt::format_to(o, "conservative  {}\n",
                 !scenario.has_fault() ? "- (the model has no [fault] stage: no CCT)"
                 : r.conservative      ? "yes"
                                       : "no");
  fmt::format_to(o, "              {}\n", r.message);
  fmt::format_to(o, "seconds       {:.2f}\n", seconds);
  return out;
}

}  // namespace lyapkit

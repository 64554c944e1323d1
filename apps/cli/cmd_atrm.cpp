// `lyapkit atrm [--v0 a,b,c --k0 K] [--degrees N1,N2,..] [--rf OHM] [--t-max S]`: ATRM (SPEC §4) —
// the trajectory-reversing expansions, t_s of each with what stopped it, each region's level check
// on rays (sampled), the best sampled expansion's estimated CCT against the real one, and the
// interval prover's decision on its region {V ≤ k0} (`certified`, solvers/certify.h). With
// `--model NAME|FILE.toml` (SPEC §8) the same for a model file's post-fault SEP, n states
// (solvers/atrm_n.h), with the coverage of the simulated reference domain.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>

#include "apps/cli/certify_output.h"
#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "lib/error.h"
#include "solvers/atrm.h"
#include "solvers/atrm_n.h"
#include "solvers/certify.h"

namespace lyapkit::cli {

namespace {

struct AtrmCommand {
  CommonOptions common;
  std::optional<std::string> model;
  std::vector<double> v0;
  std::optional<double> k0;
  std::vector<int> degrees;
  std::optional<double> rf_ohm;
  std::optional<double> margin;
  std::vector<std::string> given;  // the options given on the command line
  std::optional<double> t_max;     // s, of the eCCT and the real CCT
};

// The options that only the built-in GFL converter takes.
const std::vector<std::string> kGflOnlyOptions = {"--rf", "--config"};

// The --json fields of one expansion that the 2-state (AtrmExpansion) and the n-state
// (AtrmExpansionN) ATRM share.
template <class Expansion>
nlohmann::json expansion_row(const Expansion& x) {
  return {{"degree", x.degree},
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
}

// The --json fields of the whole run that both ATRMs share: the start, the degrees, each
// expansion's t_s and which expansion is reported.
template <class Result, class Options>
nlohmann::json run_fields(const Result& r, const Options& o) {
  nlohmann::json ts = nlohmann::json::array();
  for (const auto& x : r.expansions) ts.push_back(x.t_s);
  return {{"k0", r.k0},
          {"start_level", optional_json(r.start_level)},
          {"sound_start", r.sound_start},
          {"degrees", o.degrees},
          {"t_s", ts},
          {"degree", r.reported().degree},
          {"reported", r.best ? "best sampled expansion" : "last expansion (none sampled)"}};
}

// The prover's word on the reported region: "certified", "refuted" or "not decided" (also when
// it did not run).
template <class Certificate>
const char* decision_text(const std::optional<Certificate>& c) {
  return c ? decision_name(c->decision) : "not decided";
}

// The lines of the prover's decision on the reported region {V <= k0}: the word, why, and the
// boxes it could not decide (or its counterexample); `not_run` says why there is none (c null).
void print_decision(const CertifyResultN* c, const std::string& not_run) {
  fmt::print("certified     {}\n", c && c->certified ? "yes" : "no");
  if (!c) {
    fmt::print("decision      not decided  ({})\n", not_run);
    return;
  }
  fmt::print("decision      {}  (interval proof of {{V <= k0}}: {})\n", decision_name(c->decision),
             c->proof.message);
  for (const CertifyBoxN& b : c->proof.failing)
    fmt::print("  failing {:>8}: centre ({:.6g}), width ({:.3g}): {}\n", b.kind,
               fmt::join(b.centre, ", "), fmt::join(b.width, ", "), b.why);
}

nlohmann::json vector_json(const Eigen::VectorXd& x) {
  return std::vector<double>(x.data(), x.data() + x.size());
}

// `--model`: ATRM expansions for a model file's post-fault SEP, the reported expansion's level
// check, eCCT against the real CCT (with a [fault] stage) and coverage of the reference domain.
void run_model(const AtrmCommand& cmd) {
  Stopwatch clock;
  for (const auto& name : cmd.given)
    if (std::find(kGflOnlyOptions.begin(), kGflOnlyOptions.end(), name) != kGflOnlyOptions.end())
      throw Error(fmt::format(
          "atrm: {} is an option of the built-in GFL model, not of --model {} (set parameters "
          "with --set KEY=VALUE)",
          name, *cmd.model));
  const ModelFile model = load_model_file(*cmd.model, cmd.common.sets);
  AtrmNOptions o;
  o.v0 = cmd.v0;
  o.k0 = cmd.k0;
  o.margin = cmd.margin;
  if (!cmd.degrees.empty()) o.degrees = cmd.degrees;
  o.ecct = ecct_options(cmd.t_max, "atrm");
  ZubovAssessmentNOptions ao;
  ao.ecct = o.ecct;
  const AtrmNResult r = atrm_n(model, o);
  const AtrmAssessmentN a = assess_atrm(model, r, ao);
  const AtrmExpansionN& shown = r.reported();
  const double seconds = clock.seconds();
  const bool fault = model.scenario().has_fault();
  const std::optional<EcctResult>& e = a.ecct;
  const auto& states = model.scenario().stage(Stage::kPostFault).states();

  if (cmd.common.json) {
    nlohmann::json names = nlohmann::json::array(), units = nlohmann::json::array();
    for (const auto& st : states) {
      names.push_back(st.name);
      units.push_back(st.unit);
    }
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& x : r.expansions) rows.push_back(expansion_row(x));
    nlohmann::json terms = nlohmann::json::array();
    for (const auto& t : shown.V.terms()) terms.push_back({t.alpha, t.value});
    nlohmann::json j = {{"model", model.name()},
                        {"states", names},
                        {"units", units},
                        {"sep", vector_json(model.scenario().post_fault_equilibrium())},
                        {"v0", r.V0.part(2)},
                        {"level", r.k0},
                        {"check_c", optional_json(shown.check.c)},
                        {"level_sampled", shown.check.verified},
                        {"ecct", e ? optional_json(e->ecct) : nullptr},
                        {"cct", e ? optional_json(e->cct) : nullptr},
                        {"error", e ? optional_json(e->error) : nullptr},
                        {"ecct_message", e       ? e->message
                                         : fault ? "no sampled expansion"
                                                 : "the model has no [fault] stage"},
                        {"sampled", a.sampled},
                        {"certified", a.certified},
                        {"decision", decision_text(a.certificate)},
                        {"certify", a.certificate ? certify_json(*a.certificate) : nullptr},
                        {"conservative", fault ? nlohmann::json(a.conservative) : nullptr},
                        {"coverage", optional_json(a.coverage.value)},
                        {"coverage_note", a.coverage.note},
                        {"reference",
                         {{"method", a.reference.method},
                          {"points", a.reference.count},
                          {"settled", a.reference.settled_count}}},
                        {"expansions", rows},
                        {"message", r.message},
                        {"coefficients", terms},
                        {"seconds", seconds}};
    j.update(run_fields(r, o));
    print_json(j);
    return;
  }
  std::string state_text;
  for (const auto& st : states)
    state_text += fmt::format("{}{}{}", state_text.empty() ? "" : ", ", st.name,
                              st.unit.empty() ? "" : " (" + st.unit + ")");
  fmt::print("ATRM of model {} ({} states: {}), k0 = {:.6g}{}\n", model.name(), states.size(),
             state_text, r.k0,
             r.sound_start
                 ? fmt::format(" (below the start's sampled level {:.6g})", *r.start_level)
                 : std::string(" (not a sampled Lyapunov start)"));
  fmt::print("  {:>4} {:>9} {:>10} {:>9} {:>7} {:>7}\n", "N", "t_s s", "check c", "eCCT s",
             "sampled", "time s");
  for (const auto& x : r.expansions)
    fmt::print("{} {:>4} {:>9} {:>10} {:>9} {:>7} {:>7.2f}\n", &x == &shown ? '*' : ' ', x.degree,
               x.t_s_found ? fmt::format("{:.5f}", x.t_s) : fmt::format(">{:.3g}", x.t_s),
               optional_text(x.check.c, "{:.5f}"), optional_text(x.ecct, "{:.5f}"),
               x.sampled ? "yes" : "no", x.seconds);
  for (const auto& x : r.expansions) {
    fmt::print("N = {:>2} {}: t_s {}\n", x.degree, x.sampled ? "sampled" : "level check failed",
               x.t_s_reason);
    if (!x.sampled) fmt::print("        {}\n", x.reason);
  }
  fmt::print(
      "result        N = {} (* above; {})\n", shown.degree,
      r.best ? "the best sampled expansion" : "the last expansion: none passes the sampled check");
  print_decision(
      a.certificate ? &*a.certificate : nullptr,
      fmt::format("more than {} states: the interval prover does not run", kMaxCertifyStates));
  fmt::print("coverage      {}\n",
             a.coverage.value
                 ? fmt::format("{:.1f}% of the settled reference points ({}; {} of {} settled)",
                               100 * *a.coverage.value, a.reference.method,
                               a.reference.settled_count, a.reference.count)
                 : a.coverage.note);
  if (e) {
    fmt::print("eCCT          {}\n", optional_text(e->ecct, "{:.5f} s"));
    fmt::print("real CCT      {}\n", optional_text(e->cct, "{:.5f} s"));
    fmt::print("error         {} %\n", e->error ? fmt::format("{:+.3f}", 100 * *e->error) : "-");
    fmt::print("              {}\n", e->message);
  }
  fmt::print("conservative  {}\n", !fault           ? "- (the model has no [fault] stage: no CCT)"
                                   : a.conservative ? "yes"
                                                    : "no");
  fmt::print("              {}\n", r.message);
  fmt::print("seconds       {:.2f}\n", seconds);
}

// "sampled", "sampled, no growth" (t_used = 0: V is the previous expansion's) or "level check
// failed": the expansion's sampled level check (only the reported one is proved).
const char* status(const AtrmResult& r, const AtrmExpansion& x) {
  if (!x.sampled) return "level check failed";
  return &x != &r.expansions.front() && x.t_used == 0 ? "sampled, no growth" : "sampled";
}

void run(const AtrmCommand& cmd) {
  if (!is_builtin_gfl(cmd.model)) return run_model(cmd);
  Stopwatch clock;
  Params params = load_params(cmd.common, cmd.rf_ohm, "atrm");
  AtrmOptions o;
  if (!cmd.v0.empty() && cmd.v0.size() != 3) throw Error("atrm: --v0 takes three numbers a,b,c");
  if (!cmd.v0.empty()) o.v0 = std::array<double, 3>{cmd.v0[0], cmd.v0[1], cmd.v0[2]};
  o.k0 = cmd.k0;
  o.margin = cmd.margin;
  if (!cmd.degrees.empty()) o.degrees = cmd.degrees;
  o.ecct = ecct_options(cmd.t_max, "atrm");
  o.validate("atrm");
  const GflModel model(params);
  const AtrmResult r = atrm(model, o);
  const AtrmExpansion& shown = r.reported();
  const double seconds = clock.seconds();
  // Where the start is not a Lyapunov function: V̇0 ≥ 0 arcs of {V0 = k0}.
  const auto arcs = positive_vdot_arcs(r.V0, r.k0, post_fault_field(model));
  nlohmann::json arcs_json = nlohmann::json::array();
  for (const auto& a : arcs)
    arcs_json.push_back({{"theta", {a.theta_begin, a.theta_end}},
                         {"from", {a.begin[0], a.begin[1]}},
                         {"to", {a.end[0], a.end[1]}},
                         {"worst", {a.worst[0], a.worst[1]}},
                         {"max_vdot", a.max_vdot}});

  if (cmd.common.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& x : r.expansions) {
      nlohmann::json row = expansion_row(x);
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
      rows.push_back(std::move(row));
    }
    nlohmann::json coefficients = nlohmann::json::array();
    for (const auto& t : shown.V.terms()) coefficients.push_back({t.i, t.j, t.value});
    nlohmann::json j = {{"rf_ohm", params.Rf_ohm},
                        {"v0", {r.V0.at(2, 0), r.V0.at(1, 1), r.V0.at(0, 2)}},
                        {"level", shown.level},
                        {"area", optional_json(shown.area)},
                        {"ecct", optional_json(shown.ecct)},
                        {"cct", optional_json(r.cct)},
                        {"error", optional_json(shown.error)},
                        {"ecct_message", r.ecct_message},
                        {"sampled", r.sampled},
                        {"certified", r.certified},
                        {"decision", decision_text(r.certificate)},
                        {"conservative", r.conservative},
                        {"expansions", rows},
                        {"message", r.message},
                        {"start_vdot_positive_arcs", arcs_json},
                        {"coefficients", coefficients},
                        {"seconds", seconds}};
    j.update(run_fields(r, o));
    j["certify"] = certify_json(*r.certificate);
    print_json(j);
    return;
  }
  fmt::print("ATRM, V0 = {:.6g} x1^2 {:+.6g} x1 x2 {:+.6g} x2^2, k0 = {:.6g}{}, R_f = {:g} ohm\n",
             r.V0.at(2, 0), r.V0.at(1, 1), r.V0.at(0, 2), r.k0,
             r.sound_start ? fmt::format(" (sound start, its sampled level {:.6g})", *r.start_level)
                           : std::string(" (not a Lyapunov start)"),
             params.Rf_ohm);
  fmt::print("  {:>4} {:>9} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9} {:>7} {:>7}\n", "N", "t_s s",
             "level", "check c", "area", "eCCT s", "CCT s", "error %", "sampled", "time s");
  for (const auto& x : r.expansions)
    fmt::print("{} {:>4} {:>9} {:>10.5f} {:>10} {:>9} {:>9} {:>9} {:>9} {:>7} {:>7.2f}\n",
               &x == &shown ? '*' : ' ', x.degree,
               x.t_s_found ? fmt::format("{:.5f}", x.t_s) : fmt::format(">{:.3g}", x.t_s), x.level,
               optional_text(x.check.c, "{:.5f}"), optional_text(x.area, "{:.3f}"),
               optional_text(x.ecct, "{:.5f}"), optional_text(r.cct, "{:.5f}"),
               x.error ? fmt::format("{:+.3f}", 100 * *x.error) : "-", x.sampled ? "yes" : "no",
               x.seconds);
  for (const auto& x : r.expansions)
    if (x.adaptive_sampled)
      fmt::print("adaptive N = {}: t = {:.5f}, level {:.5f}, area {}, eCCT {} s\n", x.degree,
                 x.adaptive_t, x.adaptive_level, optional_text(x.adaptive_area, "{:.3f}"),
                 optional_text(x.adaptive_ecct, "{:.5f}"));
  for (const auto& x : r.expansions) {
    fmt::print("N = {:>2} {}: t_s {}\n", x.degree, status(r, x), x.t_s_reason);
    if (!x.sampled) fmt::print("        {}\n", x.reason);
  }
  for (const auto& a : arcs)
    fmt::print(
        "V0dot >= 0 on {{V0 = k0}} from ({:.4f} rad, {:.4f} rad/s) to ({:.4f} rad, {:.4f} rad/s), "
        "max {:.4g} at ({:.4f} rad, {:.4f} rad/s)\n",
        a.begin[0], a.begin[1], a.end[0], a.end[1], a.max_vdot, a.worst[0], a.worst[1]);
  fmt::print(
      "result        N = {} (* above; {})\n", shown.degree,
      r.best ? "the best sampled expansion" : "the last expansion: none passes the sampled check");
  const CertifyResultN proof = as_n(*r.certificate);
  print_decision(&proof, "");
  fmt::print("eCCT          {}\n", r.ecct_message);
  fmt::print("conservative  {}\n", r.conservative ? "yes" : "no");
  fmt::print("              {}\n", r.message);
  fmt::print("seconds       {:.2f}\n", seconds);
}

}  // namespace

void register_atrm(CLI::App& app) {
  auto* command = app.add_subcommand(
      "atrm", "ATRM trajectory-reversing Lyapunov function, t_s and estimated CCT");
  auto cmd = std::make_shared<AtrmCommand>();
  add_model_option(*command, cmd->model);
  add_common_options(*command, cmd->common);
  add_number_list_option(*command, "--v0", cmd->v0,
                         "Start V0 = a x1^2 + b x1 x2 + c x2^2, as a,b,c (n states: the x_i x_j, "
                         "i <= j, in graded order)");
  add_number_option(*command, "--k0", cmd->k0, "Level of the start region {V0 <= k0}");
  add_integer_list_option(*command, "--degrees", cmd->degrees,
                          "Expansion degrees N1,N2,.. (default 6,10,14,18,22)");
  add_number_option(*command, "--rf", cmd->rf_ohm, "Fault resistance, ohm (default: Rf_ohm)");
  add_number_option(*command, "--margin", cmd->margin,
                    "Sound start: k0 = margin x critical level of V0 (default 0.9)");
  add_number_option(*command, "--t-max", cmd->t_max,
                    "Longest fault duration of the eCCT and real-CCT searches, s (default 2)");
  command->callback([cmd, command] {
    for (const auto* option : command->get_options())
      if (option->count() > 0) cmd->given.push_back(option->get_name());
    run(*cmd);
  });
}

}  // namespace lyapkit::cli

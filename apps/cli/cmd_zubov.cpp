// `lyapkit zubov --degree M --phi q0,q1,q2 [--rf OHM] [--form v|w] [--exact|--double]`:
// Zubov's V^(M) (SPEC §4), its critical level and the estimated CCT against the real one.
// With `--model NAME|FILE.toml` (SPEC §8) the same for a model file's post-fault SEP, n states
// (solvers/zubov_lyapunov_n.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "apps/cli/certify_output.h"
#include "apps/cli/common.h"
#include "apps/cli/figures.h"
#include "apps/cli/model_option.h"
#include "lib/error.h"
#include "lib/number_text.h"
#include "lib/paper_reference.h"
#include "solvers/certify.h"
#include "solvers/certify_n.h"
#include "solvers/coverage.h"
#include "solvers/critical_level.h"
#include "solvers/ecct.h"
#include "solvers/phi_tuning.h"
#include "solvers/zubov_lyapunov.h"
#include "solvers/zubov_lyapunov_n.h"
#include "symbolic/dynamics.h"
#include "symbolic/zubov.h"

namespace lyapkit::cli {

namespace {

struct ZubovCommand {
  CommonOptions common;
  int degree = 16;
  std::vector<double> phi = {1.0, 0.0, 0.05};
  std::optional<double> rf_ohm;
  std::string form = "v";
  bool exact = false, use_double = false;
  std::string degrees;
  int rays = 720;
  bool progress = false;
  bool tune_phi = false;
  std::string phi_terms;
  std::optional<std::string> model;
  std::vector<std::string> given;  // the options given on the command line
  bool certify = false;
};

// The options that only the built-in GFL converter takes.
const std::vector<std::string> kGflOnlyOptions = {"--rf",       "--degrees",   "--rays", "--config",
                                                  "--tune-phi", "--phi-terms", "--svg"};

struct Row {
  int degree;
  std::array<double, 3> phi;
  ZubovResult zu;
  CriticalLevelResult level;
  EcctResult e;
  std::optional<double> area;  // rad²/s, star-shaped part of {V < c}
  double seconds;
  Coverage coverage;  // area / area of the exact (TRM) domain in its box, or why none
  ZubovVerdict verdict() const { return zubov_verdict(level.c, level.verified, e.conservative); }
};

// Prints a progress line to stderr once the run has taken more than a second (tables; with
// --json only when --progress is given, so that stderr stays empty for scripts).
void progress(const ZubovCommand& cmd, const Stopwatch& clock, const std::string& what) {
  if ((!cmd.common.json || cmd.progress) && clock.seconds() > 1.0)
    std::cerr << fmt::format("zubov: [{:.1f} s] {}\n", clock.seconds(), what);
}

ZubovLyapunovOptions lyapunov_options(const ZubovCommand& cmd, const std::array<double, 3>& phi,
                                      int degree) {
  ZubovLyapunovOptions bo;
  bo.degree = degree;
  bo.phi = phi;
  bo.phi_higher = parse_phi_terms(cmd.phi_terms);
  bo.arithmetic = cmd.use_double ? Arithmetic::kDouble : Arithmetic::kExact;
  bo.form = cmd.form == "w" ? ZubovForm::kW : ZubovForm::kV;
  bo.rays = cmd.rays;
  return bo;
}

Row run_one(const GflModel& model, const ZubovCommand& cmd, const std::array<double, 3>& phi,
            int degree, const ExactArea& exact, const Stopwatch& total) {
  Stopwatch clock;
  const ZubovLyapunovOptions bo = lyapunov_options(cmd, phi, degree);
  ZubovLyapunov build = build_zubov_lyapunov(
      model, bo, "zubov", [&](const std::string& what) { progress(cmd, total, what); });
  Row row{degree, phi, std::move(build.zu), std::move(build.level), {}, {}, 0, {}};
  progress(cmd, total, fmt::format("M = {}: c found, estimating the CCT", degree));
  if (row.level.c) {
    CriticalLevelOptions lo;
    lo.rays = cmd.rays;
    row.e = ecct(model, row.zu.V, *row.level.c);
    row.area = sublevel_area(row.zu.V, *row.level.c, lo);
    row.coverage = coverage(*row.area, exact);
  }
  row.seconds = clock.seconds();
  return row;
}

nlohmann::json row_json(const Row& r, bool coefficients, const ZubovCommand& cmd) {
  nlohmann::json j = {{"degree", r.degree},
                      {"phi", r.phi},
                      {"phi_terms", cmd.phi_terms},
                      {"form", cmd.form},
                      {"arithmetic", cmd.use_double ? "double" : "exact"},
                      {"c", optional_json(r.level.c)},
                      {"x_star", {r.level.x_star[0], r.level.x_star[1]}},
                      {"level_verified", r.level.verified},
                      {"level_status", critical_level_status_name(r.level.status)},
                      {"level_message", r.level.message},
                      {"ecct", optional_json(r.e.ecct)},
                      {"cct", optional_json(r.e.cct)},
                      {"error", optional_json(r.e.error)},
                      {"area", optional_json(r.area)},
                      {"coverage", optional_json(r.coverage.value)},
                      {"coverage_note", r.coverage.note},
                      {"conservative", r.verdict().conservative},
                      {"zubov_status", r.zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned"},
                      {"seconds", r.seconds}};
  if (cmd.form == "w" && r.level.c) j["c_v"] = 1.0 - std::exp(-*r.level.c);
  if (coefficients) {
    nlohmann::json terms = nlohmann::json::array();
    for (const auto& t : r.zu.V.terms()) terms.push_back({t.i, t.j, t.value});
    j["coefficients"] = terms;
  }
  return j;
}

// The reference a model's coverage is of: for 2 states the exact domain (TRM) and its area, for
// more the simulated sample.
nlohmann::json reference_json(const ZubovAssessmentN& a) {
  if (!a.reference.count)
    return {{"method", a.reference_method},
            {"area", optional_json(a.exact.area)},
            {"region_area", optional_json(a.area)}};
  return {{"method", a.reference.method},
          {"points", a.reference.count},
          {"settled", a.reference.settled_count}};
}

// `--model`: V^(M) for a model file's post-fault SEP, its verified level, eCCT against the real
// CCT (with a [fault] stage) and the coverage of the simulated reference domain; with
// `--certify` (n ≤ 3 states) its certificate with the model's true dynamics (certify_n.h).
void run_model(const ZubovCommand& cmd) {
  Stopwatch total;
  for (const auto& name : cmd.given)
    if (std::find(kGflOnlyOptions.begin(), kGflOnlyOptions.end(), name) != kGflOnlyOptions.end())
      throw Error(fmt::format(
          "zubov: {} is an option of the built-in GFL model, not of --model {} (set parameters "
          "with --set KEY=VALUE)",
          name, *cmd.model));
  if (cmd.form != "v" && cmd.form != "w")
    throw Error(fmt::format("zubov: --form must be v or w, got '{}'", cmd.form));
  if (cmd.exact && cmd.use_double) throw Error("zubov: --exact and --double exclude each other");
  const ModelFile model = load_model_file(*cmd.model, cmd.common.sets);
  if (cmd.certify) require_certify_states(model);  // before V is built
  ZubovLyapunovNOptions options;
  options.degree = cmd.degree;
  if (std::find(cmd.given.begin(), cmd.given.end(), "--phi") != cmd.given.end())
    options.phi = cmd.phi;
  options.arithmetic = cmd.use_double ? Arithmetic::kDouble : Arithmetic::kExact;
  options.form = cmd.form == "w" ? ZubovForm::kW : ZubovForm::kV;
  const ZubovLyapunovN build = build_zubov_lyapunov(
      model, options, "zubov", [&](const std::string& what) { progress(cmd, total, what); });
  progress(cmd, total,
           fmt::format("M = {}: c found, estimating the CCT and the coverage", cmd.degree));
  const ZubovAssessmentN assessment = assess_zubov(model, build);
  const ZubovVerdict& verdict = assessment.verdict;
  const std::optional<EcctResult>& e = assessment.ecct;
  const CriticalLevelNResult& level = build.level;
  const DomainSample& reference = assessment.reference;
  std::optional<CertifyResultN> certified;
  if (cmd.certify && level.c) {
    progress(cmd, total, "proving the region with interval arithmetic");
    certified = certify(model, build.zu.V, *level.c);
  }
  const double seconds = total.seconds();
  const bool fault = model.scenario().has_fault();

  const auto& states = model.scenario().stage(Stage::kPostFault).states();
  if (cmd.common.json) {
    nlohmann::json names = nlohmann::json::array(), units = nlohmann::json::array();
    for (const auto& s : states) {
      names.push_back(s.name);
      units.push_back(s.unit);
    }
    nlohmann::json terms = nlohmann::json::array();
    for (const auto& t : build.zu.V.terms()) terms.push_back({t.alpha, t.value});
    const Eigen::VectorXd& sep = model.scenario().post_fault_equilibrium();
    nlohmann::json j = {
        {"model", model.name()},
        {"states", names},
        {"units", units},
        {"sep", std::vector<double>(sep.data(), sep.data() + sep.size())},
        {"degree", cmd.degree},
        {"phi", build.phi},
        {"form", cmd.form},
        {"arithmetic", cmd.use_double ? "double" : "exact"},
        {"c", optional_json(level.c)},
        {"x_star",
         std::vector<double>(level.x_star.data(), level.x_star.data() + level.x_star.size())},
        {"verified", verdict.verified},
        {"level_status", critical_level_status_name(level.status)},
        {"level_message", level.message},
        {"ecct", e ? optional_json(e->ecct) : nullptr},
        {"cct", e ? optional_json(e->cct) : nullptr},
        {"error", e ? optional_json(e->error) : nullptr},
        {"ecct_message", e       ? e->message
                         : fault ? "no verified level"
                                 : "the model has no [fault] stage"},
        {"conservative", fault ? nlohmann::json(verdict.conservative) : nullptr},
        {"coverage", optional_json(assessment.coverage.value)},
        {"coverage_note", assessment.coverage.note},
        {"reference", reference_json(assessment)},
        {"zubov_status", build.zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned"},
        {"coefficients", terms},
        {"seconds", seconds}};
    if (cmd.certify) j["certify"] = certified ? certify_json(*certified) : nlohmann::json();
    print_json(j);
    return;
  }
  std::string state_text;
  for (const auto& s : states)
    state_text += fmt::format("{}{}{}", state_text.empty() ? "" : ", ", s.name,
                              s.unit.empty() ? "" : " (" + s.unit + ")");
  std::string phi_text;
  for (double q : build.phi) phi_text += fmt::format("{}{:g}", phi_text.empty() ? "" : ", ", q);
  fmt::print("Zubov V^(M) of model {} ({} states: {}), phi = ({}), form {}, {} arithmetic\n",
             model.name(), states.size(), state_text, phi_text, cmd.form,
             cmd.use_double ? "double" : "exact");
  fmt::print("degree        {}\n", cmd.degree);
  fmt::print("c             {}  ({})\n", optional_text(level.c, "{:.6f}"),
             critical_level_status_name(level.status));
  fmt::print("              {}\n", level.message);
  fmt::print("verified      {}\n", verdict.verified ? "yes" : "no");
  fmt::print(
      "coverage      {}\n",
      !assessment.coverage.value ? assessment.coverage.note
      : model.dimension() == 2
          ? fmt::format("{:.1f}% of the exact domain's area ({}; the "
                        "region's {:.6g}{})",
                        100 * *assessment.coverage.value, assessment.reference_method,
                        *assessment.area, unit_suffix(volume_unit(model.stage(Stage::kPostFault))))
          : fmt::format("{:.1f}% of the settled reference points ({}; "
                        "{} of {} settled)",
                        100 * *assessment.coverage.value, reference.method, reference.settled_count,
                        reference.count));
  if (e) {
    fmt::print("eCCT          {}\n", optional_text(e->ecct, "{:.5f} s"));
    fmt::print("real CCT      {}\n", optional_text(e->cct, "{:.5f} s"));
    fmt::print("error         {} %\n", e->error ? fmt::format("{:+.3f}", 100 * *e->error) : "-");
  }
  fmt::print("conservative  {}\n", !fault ? "- (the model has no [fault] stage: no CCT)"
                                   : verdict.conservative ? "yes"
                                                          : "no");
  fmt::print("seconds       {:.2f}\n", seconds);
  if (build.zu.status != ZubovStatus::kOk) fmt::print("warning: {}\n", build.zu.message);
  if (certified) {
    fmt::print("certificate (Arb interval proof, lyapkit certify --model):\n");
    print_certify(*certified, model);
  }
}

void run(const ZubovCommand& cmd) {
  if (!is_builtin_gfl(cmd.model)) return run_model(cmd);
  Stopwatch total;
  Params params = load_params(cmd.common, cmd.rf_ohm, "zubov");
  if (cmd.phi.size() != 3) throw Error("zubov: --phi takes three numbers q0,q1,q2");
  if (cmd.form != "v" && cmd.form != "w")
    throw Error(fmt::format("zubov: --form must be v or w, got '{}'", cmd.form));
  if (cmd.exact && cmd.use_double) throw Error("zubov: --exact and --double exclude each other");
  const GflModel model(params);

  std::vector<int> degrees = {cmd.degree};
  if (!cmd.degrees.empty()) {  // A:B (step 1) or A:B:S
    const auto parts = split_items(cmd.degrees, "--degrees", ':');
    if (parts.size() != 2 && parts.size() != 3)
      throw Error(fmt::format("--degrees: expected A:B or A:B:S, got '{}'", cmd.degrees));
    degrees = zubov_degree_sweep(
        parse_integer(parts[0], "--degrees A"), parse_integer(parts[1], "--degrees B"),
        parts.size() == 3 ? parse_integer(parts[2], "--degrees S") : 1, "zubov");
  }

  std::array<double, 3> phi = {cmd.phi[0], cmd.phi[1], cmd.phi[2]};
  for (int m : degrees) lyapunov_options(cmd, phi, m).validate("zubov");  // before any work

  if (cmd.tune_phi && !cmd.phi_terms.empty())
    throw Error("zubov: --tune-phi tunes the quadratic phi only; drop --phi-terms");
  std::optional<PhiTuningResult> tuned;
  if (cmd.tune_phi) {
    const StageModel& post = model.stage(Stage::kPostFault);
    PhiTuningOptions to;
    to.degree = degrees.front();
    tuned = tune_phi(taylor_gfl(post, model.sep_delta(), {to.degree - 1}), post_fault_field(model),
                     phi, to, [&](const PhiTuningResult& best) {
                       if (best.evaluations % 10 == 0)
                         progress(cmd, total,
                                  fmt::format("tune-phi: trial {}, best phi = (1, {:.4g}, {:.4g}), "
                                              "area {:.4g} rad^2/s",
                                              best.evaluations, best.q[1], best.q[2], best.area));
                     });
    if (tuned->area <= 0) throw Error("zubov: --tune-phi: " + tuned->message);
    phi = tuned->q;
  }
  if (cmd.certify && degrees.size() != 1) throw Error("zubov: --certify takes one --degree");
  // The exact domain, for coverage figures (once per parameter point in `lyapkit serve`).
  const ExactArea exact = recorded_exact_domain_area(model);

  std::vector<Row> rows;
  for (int m : degrees) rows.push_back(run_one(model, cmd, phi, m, exact, total));
  std::optional<CertifyResult> certified;
  if (cmd.certify && rows[0].level.c) certified = certify(model, rows[0].zu.V, *rows[0].level.c);
  const double seconds = total.seconds();
  const nlohmann::json tuning = tuned ? nlohmann::json{{"phi", tuned->q},
                                                       {"trials", tuned->evaluations},
                                                       {"message", tuned->message}}
                                      : nlohmann::json(nullptr);

  if (cmd.common.json) {
    if (rows.size() == 1) {
      nlohmann::json j = row_json(rows[0], true, cmd);
      j["rf_ohm"] = params.Rf_ohm;
      j["trm_area"] = optional_json(exact.area);
      j["tuned_phi"] = tuning;
      if (cmd.certify) j["certify"] = certified ? certify_json(*certified) : nlohmann::json();
      j["seconds"] = seconds;
      print_json(j);
    } else {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& r : rows) list.push_back(row_json(r, false, cmd));
      print_json({{"rf_ohm", params.Rf_ohm},
                  {"rows", list},
                  {"trm_area", optional_json(exact.area)},
                  {"tuned_phi", tuning},
                  {"seconds", seconds}});
    }
    return;
  }
  fmt::print("Zubov V^(M), phi = ({:g}, {:g}, {:g}){}, form {}, {} arithmetic, R_f = {:g} ohm\n",
             phi[0], phi[1], phi[2], tuned ? " (tuned: " + tuned->message + ")" : "", cmd.form,
             cmd.use_double ? "double" : "exact", params.Rf_ohm);
  if (rows.size() == 1) {
    const Row& r = rows[0];
    fmt::print("degree        {}\n", r.degree);
    fmt::print("c             {}  ({})\n", optional_text(r.level.c, "{:.6f}"),
               critical_level_status_name(r.level.status));
    fmt::print("              {}\n", r.level.message);
    fmt::print(
        "area          {} rad^2/s (star-shaped part of {{V < c}}; {} of the exact domain's "
        "{} rad^2/s)\n",
        optional_text(r.area, "{:.4f}"),
        r.coverage.value ? fmt::format("{:.1f}%", 100 * *r.coverage.value) : r.coverage.note,
        optional_text(exact.area, "{:.4f}"));
    fmt::print("eCCT          {}\n", optional_text(r.e.ecct, "{:.5f} s"));
    fmt::print("real CCT      {}\n", optional_text(r.e.cct, "{:.5f} s"));
    fmt::print("error         {} %\n", r.e.error ? fmt::format("{:+.3f}", 100 * *r.e.error) : "-");
    fmt::print("conservative  {}\n", r.verdict().conservative ? "yes" : "no");
    const int k = paper::fault_index(params.Rf_ohm);
    if (k >= 0 && paper::is_table_vi(params) && r.degree == 16)
      fmt::print("paper eCCT    {:.4f} s (Table III)\n", paper::kZubovCct[static_cast<size_t>(k)]);
    fmt::print("seconds       {:.2f}\n", seconds);
    if (r.zu.status != ZubovStatus::kOk) fmt::print("warning: {}\n", r.zu.message);
    if (certified) {
      fmt::print("certificate (Arb interval proof, lyapkit certify):\n");
      print_certify(*certified);
    }
    return;
  }
  fmt::print("{:>6} {:>10} {:>10} {:>8} {:>10} {:>10} {:>9} {:>6} {:>8}\n", "M", "c", "area",
             "cover", "eCCT", "CCT", "error", "cons", "time");
  fmt::print("{:>6} {:>10} {:>10} {:>8} {:>10} {:>10} {:>9} {:>6} {:>8}\n", "", "", "rad^2/s", "%",
             "s", "s", "%", "", "s");
  for (const auto& r : rows)
    fmt::print("{:>6} {:>10} {:>10} {:>8} {:>10} {:>10} {:>9} {:>6} {:>8.2f}\n", r.degree,
               optional_text(r.level.c, "{:.5f}"), optional_text(r.area, "{:.3f}"),
               r.coverage.value ? fmt::format("{:.1f}", 100 * *r.coverage.value) : "-",
               optional_text(r.e.ecct, "{:.5f}"), optional_text(r.e.cct, "{:.5f}"),
               r.e.error ? fmt::format("{:+.3f}", 100 * *r.e.error) : "-",
               r.verdict().conservative ? "yes" : "no", r.seconds);
}

}  // namespace

void register_zubov(CLI::App& app) {
  auto* command =
      app.add_subcommand("zubov", "Zubov Lyapunov function, critical level and estimated CCT");
  auto cmd = std::make_shared<ZubovCommand>();
  add_common_options(*command, cmd->common);
  add_integer_option(*command, "--degree", cmd->degree, "Truncation degree M (2..40)");
  command->add_option("--degrees", cmd->degrees,
                      "Sweep A:B (step 1) or A:B:S of degrees, one row each");
  add_number_list_option(*command, "--phi", cmd->phi,
                         "phi = q0 x1^2 + q1 x1 x2 + q2 x2^2, as q0,q1,q2");
  add_number_option(*command, "--rf", cmd->rf_ohm, "Fault resistance, ohm (default: Rf_ohm)");
  command->add_option("--form", cmd->form, "v: eq. (9); w: V = 1 - exp(-W), grad W.F = -phi")
      ->capture_default_str();
  command->add_flag("--exact", cmd->exact, "Exact rational construction (default)");
  command->add_flag("--double", cmd->use_double, "Double-precision construction");
  add_integer_option(
      *command, "--rays", cmd->rays,
      fmt::format("Rays of the critical-level search ({}..{})", kMinLevelRays, kMaxLevelRays));
  command->add_flag("--progress", cmd->progress, "Progress lines on stderr also with --json");
  command->add_option("--phi-terms", cmd->phi_terms,
                      "Further phi terms c x1^i x2^j (i + j >= 3), as i,j,c;i,j,c;...");
  command->add_flag("--tune-phi", cmd->tune_phi,
                    "Search q1, q2 (q0 = 1, from --phi) for the largest verified region; print it");
  command->add_flag("--certify", cmd->certify,
                    "Also prove the region with interval arithmetic (as `lyapkit certify`)");
  add_model_option(*command, cmd->model);
  const auto svg = add_svg_option(
      *command, "Write the region of --degree, --phi over the exact domain as SVG here");
  command->callback([cmd, command, svg] {
    for (const auto* option : command->get_options())
      if (option->count() > 0) cmd->given.push_back(option->get_name());
    run(*cmd);
    write_zubov_figure(
        *svg, cmd->common, cmd->rf_ohm,
        lyapunov_options(*cmd, {cmd->phi[0], cmd->phi[1], cmd->phi[2]}, cmd->degree));
  });
}

}  // namespace lyapkit::cli

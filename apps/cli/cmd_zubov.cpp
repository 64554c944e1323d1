// `lyapkit zubov --degree M --phi q0,q1,q2 [--rf OHM] [--form v|w] [--exact|--double]`:
// Zubov's V^(M) (SPEC §4), its certified level (the interval proof, solvers/certify.h) with the
// region's area, coverage and estimated CCT against the real one, and beside them, labelled, the
// sampled critical level's (solvers/zubov_assessment.h). `--uncertified` skips the proof.
// With `--model NAME|FILE.toml` (SPEC §8) the same for a model file's post-fault SEP, n states
// (solvers/zubov_lyapunov_n.h; the proof for n <= 3).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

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
#include "solvers/zubov_assessment.h"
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
  bool uncertified = false;
  std::optional<double> t_max;  // s, of the eCCT and the real CCT
};

// The options that only the built-in GFL converter takes.
const std::vector<std::string> kGflOnlyOptions = {"--rf",       "--degrees",   "--rays", "--config",
                                                  "--tune-phi", "--phi-terms", "--svg"};

struct Row {
  int degree;
  std::array<double, 3> phi;
  ZubovResult zu;
  CriticalLevelResult level;  // the sampled level (rays)
  ZubovAssessment a;          // the certified figures, and the sampled ones beside
  double seconds;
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
  progress(cmd, total,
           fmt::format("M = {}: c found, {}estimating the CCT", degree,
                       cmd.uncertified ? "" : "proving the region with interval arithmetic, "));
  ZubovAssessmentOptions ao;
  ao.prove = !cmd.uncertified;
  ao.ecct = ecct_options(cmd.t_max, "zubov");
  ao.area.rays = cmd.rays;
  ZubovAssessment a = assess_zubov(model, build, exact, ao);
  return {degree, phi, std::move(build.zu), std::move(build.level), std::move(a), clock.seconds()};
}

nlohmann::json row_json(const Row& r, bool coefficients, const ZubovCommand& cmd) {
  const ZubovLevelFigures& cert = r.a.certified;
  nlohmann::json j = nlohmann::json::parse(to_json(r.a, r.level));
  j.update({{"degree", r.degree},
            {"phi", r.phi},
            {"phi_terms", cmd.phi_terms},
            {"form", cmd.form},
            {"arithmetic", cmd.use_double ? "double" : "exact"},
            {"zubov_status", r.zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned"},
            {"seconds", r.seconds}});
  if (cmd.form == "w" && cert.c) j["c_v"] = 1.0 - std::exp(-*cert.c);
  if (coefficients) {
    nlohmann::json terms = nlohmann::json::array();
    for (const auto& t : r.zu.V.terms()) terms.push_back({t.i, t.j, t.value});
    j["coefficients"] = terms;
  }
  return j;
}

// The coverage line of a model file's figures.
std::string coverage_text(const ModelFile& model, const ZubovAssessmentN& a) {
  if (!a.coverage.value) return a.coverage.note;
  if (model.dimension() == 2)
    return fmt::format("{:.1f}% of the exact domain's area ({}; the region's {:.6g}{})",
                       100 * *a.coverage.value, a.reference_method, *a.area,
                       unit_suffix(volume_unit(model.stage(Stage::kPostFault))));
  return fmt::format("{:.1f}% of the settled reference points ({}; {} of {} settled)",
                     100 * *a.coverage.value, a.reference.method, a.reference.settled_count,
                     a.reference.count);
}

// `--model`: V^(M) for a model file's post-fault SEP; for n <= 3 states its certificate with the
// model's true dynamics (certify_n.h) and, at the certified level, eCCT against the real CCT
// (with a [fault] stage) and the coverage of the reference domain; the sampled level's beside.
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
  ZubovAssessmentNOptions ao;
  ao.ecct = ecct_options(cmd.t_max, "zubov");
  const ModelFile model = load_model_file(*cmd.model, cmd.common.sets);
  const bool prove = !cmd.uncertified;
  const bool provable = prove && model.dimension() <= kMaxCertifyStates;
  const auto given = [&](const char* name) {
    return std::find(cmd.given.begin(), cmd.given.end(), name) != cmd.given.end();
  };
  ZubovLyapunovNOptions options;
  options.degree = provable && !given("--degree") ? default_certify_degree(model) : cmd.degree;
  if (given("--phi")) options.phi = cmd.phi;
  options.arithmetic = cmd.use_double ? Arithmetic::kDouble : Arithmetic::kExact;
  options.form = cmd.form == "w" ? ZubovForm::kW : ZubovForm::kV;
  const ZubovLyapunovN build = build_zubov_lyapunov(
      model, options, "zubov", [&](const std::string& what) { progress(cmd, total, what); });
  progress(cmd, total,
           fmt::format("M = {}: c found, estimating the CCT and the coverage", options.degree));
  if (prove) progress(cmd, total, "proving the region with interval arithmetic");
  const ZubovAssessmentFile a = assess_zubov(model, build, prove, ao);
  const ZubovAssessmentN& sampled = a.sampled;
  const std::optional<ZubovAssessmentN>& certified = a.certified;
  const std::optional<CertifyResultN>& cert = a.certificate;
  const CriticalLevelNResult& level = build.level;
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
    nlohmann::json j = nlohmann::json::parse(to_json(a, model, level));
    j.update({{"model", model.name()},
              {"states", names},
              {"units", units},
              {"sep", std::vector<double>(sep.data(), sep.data() + sep.size())},
              {"degree", options.degree},
              {"phi", build.phi},
              {"form", cmd.form},
              {"arithmetic", cmd.use_double ? "double" : "exact"},
              {"zubov_status", build.zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned"},
              {"coefficients", terms},
              {"seconds", seconds}});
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
  fmt::print("degree        {}\n", options.degree);
  fmt::print("c             {}  (certified: {})\n",
             cert ? optional_text(cert->c_certified, "{:.6f}") : "-", a.certificate_message);
  fmt::print("coverage      {}\n", certified ? coverage_text(model, *certified) : "-");
  // eCCT of the figures at one level ("-" without them).
  const auto ecct_text = [](const std::optional<ZubovAssessmentN>& a) {
    return a && a->ecct ? optional_text(a->ecct->ecct, "{:.5f} s") : std::string("-");
  };
  if (fault) {
    fmt::print("eCCT          {}\n", ecct_text(certified));
    fmt::print("real CCT      {}\n",
               sampled.ecct ? optional_text(sampled.ecct->cct, "{:.5f} s") : "-");
    const std::optional<EcctResult>& ce = certified ? certified->ecct : std::nullopt;
    fmt::print("error         {} %\n",
               ce && ce->error ? fmt::format("{:+.3f}", 100 * *ce->error) : "-");
  }
  fmt::print("conservative  {}\n",
             !fault ? "- (the model has no [fault] stage: no CCT)"
             : a.conservative()
                 ? "yes"
                 : "no" + (certified && certified->ecct ? " (" + certified->ecct->message + ")"
                                                        : std::string(" (no certified level)")));
  fmt::print("sampled c     {}  ({}; checked on rays, not proved)\n",
             optional_text(level.c, "{:.6f}"), critical_level_status_name(level.status));
  fmt::print("              {}\n", level.message);
  fmt::print("sampled cover {}\n", coverage_text(model, sampled));
  if (fault) fmt::print("sampled eCCT  {}\n", ecct_text(sampled));
  fmt::print("seconds       {:.2f}\n", seconds);
  if (build.zu.status != ZubovStatus::kOk) fmt::print("warning: {}\n", build.zu.message);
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
  ecct_options(cmd.t_max, "zubov");  // --t-max, before any work
  // The exact domain, for coverage figures (once per parameter point in `lyapkit serve`).
  const ExactArea exact = recorded_exact_domain_area(model);

  std::vector<Row> rows;
  for (int m : degrees) rows.push_back(run_one(model, cmd, phi, m, exact, total));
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
    const ZubovLevelFigures& cert = r.a.certified;
    const ZubovLevelFigures& sampled = r.a.sampled;
    const auto area_text = [&](const ZubovLevelFigures& f) {
      return fmt::format(
          "{} rad^2/s ({} of the exact domain's {} rad^2/s)", optional_text(f.area, "{:.4f}"),
          f.coverage.value ? fmt::format("{:.1f}%", 100 * *f.coverage.value) : f.coverage.note,
          optional_text(exact.area, "{:.4f}"));
    };
    fmt::print("degree        {}\n", r.degree);
    fmt::print("c             {}  (certified: {})\n", optional_text(cert.c, "{:.6f}"),
               r.a.certificate_message);
    fmt::print("area          {}\n", cert.c ? area_text(cert) : "-");
    fmt::print("eCCT          {}\n", optional_text(cert.e.ecct, "{:.5f} s"));
    fmt::print("real CCT      {}\n", optional_text(sampled.e.cct, "{:.5f} s"));
    fmt::print("error         {} %\n",
               cert.e.error ? fmt::format("{:+.3f}", 100 * *cert.e.error) : "-");
    fmt::print("conservative  {}\n", r.a.conservative() ? "yes"
                                     : cert.c           ? "no (" + cert.e.message + ")"
                                                        : "no (no certified level)");
    fmt::print("sampled c     {}  ({}; checked on rays, not proved)\n",
               optional_text(r.level.c, "{:.6f}"), critical_level_status_name(r.level.status));
    fmt::print("              {}\n", r.level.message);
    fmt::print("sampled area  {}\n", r.level.c ? area_text(sampled) : "-");
    fmt::print("sampled eCCT  {}\n", optional_text(sampled.e.ecct, "{:.5f} s"));
    const int k = paper::fault_index(params.Rf_ohm);
    if (k >= 0 && paper::is_table_vi(params) && r.degree == 16)
      fmt::print("paper eCCT    {:.4f} s (Table III)\n", paper::kZubovCct[static_cast<size_t>(k)]);
    fmt::print("seconds       {:.2f}\n", seconds);
    if (r.zu.status != ZubovStatus::kOk) fmt::print("warning: {}\n", r.zu.message);
    return;
  }
  fmt::print("{:>6} {:>10} {:>10} {:>10} {:>8} {:>10} {:>10} {:>9} {:>6} {:>8}\n", "M", "c certif.",
             "c sampled", "area", "cover", "eCCT", "CCT", "error", "cons", "time");
  fmt::print("{:>6} {:>10} {:>10} {:>10} {:>8} {:>10} {:>10} {:>9} {:>6} {:>8}\n", "", "", "",
             "rad^2/s", "%", "s", "s", "%", "", "s");
  for (const auto& r : rows) {
    const ZubovLevelFigures& cert = r.a.certified;
    fmt::print("{:>6} {:>10} {:>10} {:>10} {:>8} {:>10} {:>10} {:>9} {:>6} {:>8.2f}\n", r.degree,
               optional_text(cert.c, "{:.5f}"), optional_text(r.level.c, "{:.5f}"),
               optional_text(cert.area, "{:.3f}"),
               cert.coverage.value ? fmt::format("{:.1f}", 100 * *cert.coverage.value) : "-",
               optional_text(cert.e.ecct, "{:.5f}"), optional_text(r.a.sampled.e.cct, "{:.5f}"),
               cert.e.error ? fmt::format("{:+.3f}", 100 * *cert.e.error) : "-",
               r.a.conservative() ? "yes" : "no", r.seconds);
  }
  fmt::print(
      "(c certif., area, cover, eCCT, error, cons: at the certified level; c sampled: "
      "checked on rays, not proved)\n");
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
                    "Search q1, q2 (q0 = 1, from --phi) for the largest sampled region; print it");
  command->add_flag("--uncertified", cmd->uncertified,
                    "Skip the interval proof: only the sampled figures (not proved)");
  add_number_option(*command, "--t-max", cmd->t_max,
                    "Longest fault duration of the eCCT and real-CCT searches, s (default 2)");
  add_model_option(*command, cmd->model);
  const auto svg = add_svg_option(
      *command, "Write the region of --degree, --phi over the exact domain as SVG here");
  command->callback([cmd, command, svg] {
    for (const auto* option : command->get_options())
      if (option->count() > 0) cmd->given.push_back(option->get_name());
    run(*cmd);
    write_zubov_figure(
        *svg, cmd->common, cmd->rf_ohm,
        lyapunov_options(*cmd, {cmd->phi[0], cmd->phi[1], cmd->phi[2]}, cmd->degree),
        !cmd->uncertified);
  });
}

}  // namespace lyapkit::cli

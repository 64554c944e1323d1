// `lyapkit zubov --degree M --phi q0,q1,q2 [--rf OHM] [--form v|w] [--exact|--double]`:
// Zubov's V^(M) (SPEC §4), its certified level (the interval proof, solvers/certify/certify.h) with
// the region's area, coverage and estimated CCT against the real one, and beside them, labelled,
// the sampled critical level's (solvers/methods/zubov_assessment.h). `--uncertified` skips the
// proof. With `--model NAME|FILE.toml` (SPEC §8) the same for a model file's post-fault SEP, n
// states (solvers/methods/zubov_lyapunov.h; the proof for n <= 3).
#include <fmt/format.h>

#include <algorithm>
#include <iostream>

#include "apps/cli/common.h"
#include "apps/cli/figures.h"
#include "apps/cli/model_option.h"
#include "apps/cli/shared_options.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/number_text.h"
#include "solvers/certify/certify.h"
#include "solvers/domain/coverage.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/phi_tuning.h"
#include "solvers/methods/zubov_assessment.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "solvers/methods/zubov_report.h"
#include "solvers/option_words.h"
#include "symbolic/dynamics.h"
#include "symbolic/zubov.h"

namespace lyapkit::cli {

namespace {

struct ZubovCommand : ModelCommand {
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
  std::vector<std::string> given;  // the options given on the command line
  bool uncertified = false;
  std::optional<double> t_max;  // s, of the eCCT and the real CCT
  std::string svg;              // --svg FILE, empty unless given
};

// The options that only the built-in GFL converter takes.
const std::vector<std::string> kGflOnlyOptions = {"--rf",       "--degrees",   "--rays", "--config",
                                                  "--tune-phi", "--phi-terms", "--svg"};

// Prints a progress line to stderr once the run has taken more than a second (tables; with
// --json only when --progress is given, so that stderr stays empty for scripts).
void progress(const ZubovCommand& cmd, const Stopwatch& clock, const std::string& what) {
  if ((!cmd.common.json || cmd.progress) && clock.seconds() > 1.0)
    std::cerr << fmt::format("zubov: [{:.1f} s] {}\n", clock.seconds(), what);
}

// The assessment's options: the proof unless --uncertified, --t-max, the area's rays.
ZubovAssessmentOptions assessment_options(const ZubovCommand& cmd,
                                          const std::optional<CriticalLevelOptions>& area,
                                          const std::optional<ExactArea>& exact) {
  ZubovAssessmentOptions ao;
  ao.prove = !cmd.uncertified;
  ao.ecct = ecct_options(cmd.t_max, "zubov");
  ao.area = area;
  ao.exact = exact;
  return ao;
}

// V^(M)'s options: `phi` (empty: the model's default_phi), --phi-terms, --double, --form and,
// when given, --rays.
ZubovLyapunovOptions lyapunov_options(const ZubovCommand& cmd, std::vector<double> phi,
                                      int degree) {
  ZubovLyapunovOptions bo;
  bo.degree = degree;
  bo.phi = std::move(phi);
  bo.phi_higher = parse_phi_terms(cmd.phi_terms);
  bo.arithmetic = cmd.use_double ? Arithmetic::kDouble : Arithmetic::kExact;
  bo.form = cmd.form == "w" ? ZubovForm::kW : ZubovForm::kV;
  if (was_given(cmd.given, "--rays")) bo.level = CriticalLevelOptions::box_rays(cmd.rays);
  return bo;
}

ZubovRow run_one(const GflModel& model, const ZubovCommand& cmd, const std::array<double, 3>& phi,
                 int degree, const ExactArea& exact, const Stopwatch& total) {
  Stopwatch clock;
  const ZubovLyapunovOptions bo = lyapunov_options(cmd, {phi.begin(), phi.end()}, degree);
  const FaultScenario scenario = gfl_scenario(model);
  ZubovLyapunov build = build_zubov_lyapunov(
      scenario, bo, "zubov", [&](const std::string& what) { progress(cmd, total, what); });
  progress(cmd, total,
           fmt::format("M = {}: c found, {}estimating the CCT", degree,
                       cmd.uncertified ? "" : "proving the region with interval arithmetic, "));
  ZubovAssessment a = assess_zubov(scenario, build, assessment_options(cmd, bo.level, exact));
  return {degree, phi, std::move(build.zu), std::move(a), clock.seconds()};
}

// --form and --exact/--double, as both models take them.
void check_form(const ZubovCommand& cmd) {
  zubov_form(cmd.form, "zubov", "--form");
  if (cmd.exact && cmd.use_double) throw Error("zubov: --exact and --double exclude each other");
}

// `--model`: V^(M) for a model file's post-fault SEP; for n <= 3 states its certificate with the
// model's true dynamics (certify.h) and, at the certified level, eCCT against the real CCT
// (with a [fault] stage) and the coverage of the reference domain; the sampled level's beside.
void run_model(const ZubovCommand& cmd) {
  Stopwatch total;
  refuse_gfl_only_options("zubov", cmd.given, kGflOnlyOptions, *cmd.model);
  check_form(cmd);
  const ZubovAssessmentOptions ao = assessment_options(cmd, std::nullopt, std::nullopt);
  const ModelFile model = load_model_file(*cmd.model, cmd.common.sets);
  // The certify default degree unless --degree (when the proof runs), φ when --phi.
  const int n = model.dimension();
  const int degree = ao.prove && n <= kMaxCertifyStates && !was_given(cmd.given, "--degree")
                         ? default_certify_degree(n)
                         : cmd.degree;
  const ZubovLyapunovOptions options = lyapunov_options(
      cmd, was_given(cmd.given, "--phi") ? cmd.phi : std::vector<double>{}, degree);
  print_report(zubov_model_run(model, options, ao,
                               [&](const std::string& what) { progress(cmd, total, what); }),
               cmd.common.json);
}

// --degrees A:B (step 1) or A:B:S, else --degree alone.
std::vector<int> degree_list(const ZubovCommand& cmd) {
  if (cmd.degrees.empty()) return {cmd.degree};
  const auto parts = split_items(cmd.degrees, "--degrees", ':');
  if (parts.size() != 2 && parts.size() != 3)
    throw Error(fmt::format("--degrees: expected A:B or A:B:S, got '{}'", cmd.degrees));
  return zubov_degree_sweep(
      parse_integer(parts[0], "--degrees A"), parse_integer(parts[1], "--degrees B"),
      parts.size() == 3 ? parse_integer(parts[2], "--degrees S") : 1, "zubov");
}

// --tune-phi: q1, q2 of the largest sampled region of V^(first degree), from `phi`.
std::optional<PhiTuningResult> tuned_phi(const GflModel& model, const ZubovCommand& cmd,
                                         const std::array<double, 3>& phi, int degree,
                                         const Stopwatch& total) {
  if (cmd.tune_phi && !cmd.phi_terms.empty())
    throw Error("zubov: --tune-phi tunes the quadratic phi only; drop --phi-terms");
  if (!cmd.tune_phi) return std::nullopt;
  const StageModel& post = model.stage(Stage::kPostFault);
  PhiTuningOptions to;
  to.degree = degree;
  PhiTuningResult tuned =
      tune_phi(taylor_gfl(post, model.sep_delta(), {to.degree - 1}),
               post_fault_field(gfl_scenario(model)), phi, to, [&](const PhiTuningResult& best) {
                 if (best.evaluations % 10 == 0)
                   progress(cmd, total,
                            fmt::format("tune-phi: trial {}, best phi = (1, {:.4g}, {:.4g}), "
                                        "area {:.4g} rad^2/s",
                                        best.evaluations, best.q[1], best.q[2], best.area));
               });
  if (tuned.area <= 0) throw Error("zubov: --tune-phi: " + tuned.message);
  return tuned;
}

void run(const ZubovCommand& cmd) {
  if (!is_builtin_gfl(cmd.model)) return run_model(cmd);
  Stopwatch total;
  Params params = load_params(cmd.common, cmd.rf_ohm, "zubov");
  const std::vector<double> given_phi = gfl_phi(cmd.phi, "zubov");
  std::array<double, 3> phi = {given_phi[0], given_phi[1], given_phi[2]};
  check_form(cmd);
  const GflModel model(params);
  const std::vector<int> degrees = degree_list(cmd);
  for (int m : degrees)  // before any work
    lyapunov_options(cmd, {phi.begin(), phi.end()}, m).validate("zubov");
  const std::optional<PhiTuningResult> tuned = tuned_phi(model, cmd, phi, degrees.front(), total);
  if (tuned) phi = tuned->q;
  ecct_options(cmd.t_max, "zubov");  // --t-max, before any work
  // The exact domain, for coverage figures (once per parameter point in `lyapkit serve`).
  const ExactArea exact = recorded_exact_domain_area(params);
  ZubovRows run{params,
                {},
                cmd.phi_terms,
                zubov_form(cmd.form, "zubov", "--form"),
                cmd.use_double ? Arithmetic::kDouble : Arithmetic::kExact,
                tuned,
                exact};
  for (int m : degrees) run.rows.push_back(run_one(model, cmd, phi, m, exact, total));
  run.seconds = total.seconds();
  print_result(run, cmd.common.json);
}

}  // namespace

void register_zubov(CLI::App& app) {
  auto cmd = std::make_shared<ZubovCommand>();
  CLI::App* command = add_model_command(
      app, "zubov", "Zubov Lyapunov function, critical level and estimated CCT", *cmd);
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
  add_t_max_option(*command, cmd->t_max);
  command->add_option("--svg", cmd->svg,
                      "Write the region of --degree, --phi over the exact domain as SVG here");
  command->callback([cmd, command] {
    cmd->given = given_options(*command);
    run(*cmd);
    if (cmd->svg.empty()) return;  // --svg is the built-in's, whose --phi run() checked
    write_zubov_figure(cmd->svg, cmd->common, cmd->rf_ohm,
                       lyapunov_options(*cmd, cmd->phi, cmd->degree), !cmd->uncertified);
  });
}

}  // namespace lyapkit::cli

// `lyapkit simulate --reset none|omega|omega-delta --fault-duration S [--lvrt on|off]
// [--limiter on|off] ...`: time-domain run of Fig. 1 with the PLL as built, LVRT, frequency
// limiter and the Zubov-triggered PLL reset (SPEC §5), with an optional CSV trace.
// `simulate --from DELTA,OMEGA`: the post-fault dynamics of SPEC §1 from that state instead (the
// explorer's click on the plane): the trajectory, where it settles, and the trigger's decision.
// The trigger decides with the certified region (solvers/gfl/reset_trigger.h), the generated
// header's NAME_is_inside; `--uncertified` decides with the sampled segment test instead, labelled
// so.
#include <fmt/format.h>

#include "apps/cli/common.h"
#include "apps/cli/figures.h"
#include "apps/cli/model_option.h"
#include "apps/cli/shared_options.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/gfl/simulation.h"
#include "solvers/gfl/simulation_report.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "solvers/option_words.h"

namespace lyapkit::cli {

namespace {

struct SimulateCommand : ModelCommand {  // --model: refused unless the built-in GFL converter
  std::string reset = "none";
  std::string lvrt = "on";
  std::optional<std::string> limiter;  // default: the LVRT mode
  std::optional<double> fault_duration;
  std::string trace, svg;
  SimulationOptions options;
  ZubovLyapunovOptions trigger;
  std::vector<double> phi = {1.0, 0.0, 0.05};
  int rays = CriticalLevelOptions{}.rays;
  std::vector<double> from;              // --from DELTA,OMEGA
  std::vector<std::string> fault_given;  // the fault-scenario options given with it
  bool uncertified = false;              // decide with the sampled region (not proved)
};

TriggerRegion trigger_region(const SimulateCommand& cmd) {
  return cmd.uncertified ? TriggerRegion::kSampled : TriggerRegion::kCertified;
}

// The options of the fault scenario, which --from replaces.
const std::vector<std::string> kScenarioOptions = {
    "--fault-duration", "--fault-start", "--t-end",  "--lvrt",      "--limiter",
    "--omega-reset",    "--trace",       "--lvrt-k", "--lvrt-imax", "--lvrt-ramp",
    "--lvrt-threshold", "--f-max",       "--f-min",  "--dt",        "--svg"};

// The command's options as the library's, checked before the Zubov construction (which takes a
// while).
SimulationOptions simulation_options(const SimulateCommand& cmd) {
  if (!cmd.fault_duration) throw Error("simulate: --fault-duration S is required");
  SimulationOptions options = cmd.options;
  options.fault_duration = *cmd.fault_duration;
  options.lvrt.enabled = on_off(cmd.lvrt, "simulate", "--lvrt");
  // Without LVRT the default is SPEC §1 exactly: no limiter unless asked for.
  options.limiter.enabled =
      cmd.limiter ? on_off(*cmd.limiter, "simulate", "--limiter") : options.lvrt.enabled;
  options.reset.mode = parse_reset_mode(cmd.reset);
  options.validate("simulate");
  if (cmd.common.json && !cmd.trace.empty() && names_stdout(cmd.trace))
    throw Error("simulate: --trace must not be stdout with --json (stdout holds the JSON alone)");
  return options;
}

ZubovLyapunovOptions trigger_options(const SimulateCommand& cmd) {
  ZubovLyapunovOptions zb = cmd.trigger;
  zb.phi = gfl_phi(cmd.phi, "simulate");
  zb.level = CriticalLevelOptions::box_rays(cmd.rays);
  return zb;
}

// `--from`: the post-fault run from the state (solvers/gfl/simulation_report.h), with the trigger's
// V and decision there (the generated header's NAME_is_inside) and the sampled segment test.
void run_from(const SimulateCommand& cmd) {
  Stopwatch clock;
  if (cmd.from.size() != 2) throw Error("simulate: --from takes two numbers delta,omega");
  if (!cmd.fault_given.empty())
    throw Error(
        fmt::format("simulate: {} does not apply with --from (a run of the post-fault "
                    "dynamics from that state)",
                    cmd.fault_given.front()));
  if (cmd.reset != "none") throw Error("simulate: --reset does not apply with --from");
  const FaultScenario scenario = gfl_scenario(GflModel(load_params(cmd.common)));
  const ZubovLyapunovOptions zb = trigger_options(cmd);
  const ResetTrigger trigger = make_reset_trigger(
      scenario, build_zubov_lyapunov(scenario, zb, "simulate"), trigger_region(cmd));
  PostFaultRunReport report = post_fault_run(scenario, zb, trigger, Vec2(cmd.from[0], cmd.from[1]));
  report.seconds = clock.seconds();
  print_report(report, cmd.common.json);
}

void run(const SimulateCommand& cmd) {
  if (!cmd.from.empty()) return run_from(cmd);
  require_builtin_gfl(cmd.model, "simulate", "the LVRT and PLL-reset simulation (Fig. 5/6)");
  Stopwatch clock;
  const Params params = load_params(cmd.common);
  SimulationReport report;
  report.options = simulation_options(cmd);
  report.zubov = trigger_options(cmd);
  const GflModel model(params);
  const FaultScenario scenario = gfl_scenario(model);
  // Once per run, through the same pipeline as `lyapkit zubov` and `codegen --method zubov`.
  report.trigger = make_reset_trigger(
      scenario, build_zubov_lyapunov(scenario, report.zubov, "simulate"), trigger_region(cmd));
  report.result = simulate(model, report.trigger, report.options);
  if (!cmd.trace.empty())
    write_file_atomically(cmd.trace, trace_csv(report.result.trace), "simulate --trace");
  report.sep_delta = model.sep_delta();
  report.trace_path = cmd.trace;
  report.seconds = clock.seconds();
  print_report(report, cmd.common.json);
  write_simulate_figure(cmd.svg, report);
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto cmd = std::make_shared<SimulateCommand>();
  CLI::App* command = add_model_command(
      app, "simulate",
      "Time-domain run with LVRT, PLL frequency limiter and Lyapunov-triggered reset", *cmd);
  SimulationOptions& o = cmd->options;
  command->add_option("--reset", cmd->reset, "PLL reset: none, omega or omega-delta")
      ->capture_default_str();
  add_number_option(*command, "--fault-duration", cmd->fault_duration,
                    "Fault duration, s (required)");
  add_number_option(*command, "--fault-start", o.fault_start, "Fault inception, s, in [0, 600]");
  add_number_option(*command, "--t-end", o.t_end,
                    "End of the run, s, <= 600 and >= clearing + 0.5");
  command
      ->add_option("--lvrt", cmd->lvrt,
                   "on: grid-code LVRT current rule; off: constant I_c, phi_I (SPEC §1)")
      ->capture_default_str();
  command->add_option("--limiter", cmd->limiter,
                      "PLL frequency limiter --f-min..--f-max, on or off (default: on with LVRT "
                      "on, off with LVRT off, i.e. SPEC §1)");
  add_number_option(*command, "--omega-reset", o.reset.omega_cr,
                    "omega reset target (reset.omega_cr), rad/s, within the limiter");
  command->add_option("--trace", cmd->trace, "Write the trace CSV here");
  const struct {
    const char* flag;
    double* value;
    const char* help;
  } tuning[] = {
      {"--lvrt-k", &o.lvrt.k_q, "LVRT reactive current gain K (lvrt.k_q), >= 0"},
      {"--lvrt-imax", &o.lvrt.i_max, "LVRT current limit (lvrt.i_max), (0, 10] p.u."},
      {"--lvrt-ramp", &o.lvrt.id_ramp, "d-axis current recovery ramp (lvrt.id_ramp), > 0 p.u./s"},
      {"--lvrt-threshold", &o.lvrt.u_threshold,
       "LVRT entry/exit voltage (lvrt.u_threshold), (0, 2] p.u."},
      {"--f-max", &o.limiter.f_max_hz, "PLL frequency upper limit (limiter.f_max_hz), > 50 Hz"},
      {"--f-min", &o.limiter.f_min_hz, "PLL frequency lower limit (limiter.f_min_hz), [0, 50) Hz"},
      {"--dt", &o.dt, "Fixed RK4 step, s, in [1e-6, 1e-3] with t_end/dt <= 2e7 steps"},
  };
  for (const auto& option : tuning)
    add_number_option(*command, option.flag, *option.value, option.help);
  add_integer_option(*command, "--degree", cmd->trigger.degree, "Zubov degree M of the trigger");
  add_number_list_option(*command, "--phi", cmd->phi, "Zubov phi as q0,q1,q2");
  add_integer_option(*command, "--rays", cmd->rays, "Rays of the critical-level search");
  add_number_list_option(*command, "--from", cmd->from,
                         "Instead of the fault scenario: the post-fault dynamics from this state "
                         "delta,omega (rad, rad/s), its fate and the trigger's V there");
  command->add_flag("--uncertified", cmd->uncertified,
                    "Decide with the sampled region (not proved) instead of the certified one");
  command->add_option("--svg", cmd->svg, "Write the delta, omega, U_c traces as SVG here");
  command->callback([cmd, command] {
    for (const auto& name : kScenarioOptions)
      if (command->count(name) > 0) cmd->fault_given.push_back(name);
    run(*cmd);
  });
}

}  // namespace lyapkit::cli

// `lyapkit simulate --reset none|omega|omega-delta --fault-duration S [--lvrt on|off]
// [--limiter on|off] ...`: time-domain run of Fig. 1 with the PLL as built, LVRT, frequency
// limiter and the Zubov-triggered PLL reset (SPEC §5), with an optional CSV trace.
// `simulate --from DELTA,OMEGA`: the post-fault dynamics of SPEC §1 from that state instead (the
// explorer's click on the plane): the trajectory, where it settles, and the trigger's decision.
// The trigger decides with the certified region (solvers/reset_trigger.h), the generated header's
// NAME_is_inside; `--uncertified` decides with the sampled segment test instead, labelled so.
#include <fmt/format.h>

#include "apps/cli/common.h"
#include "apps/cli/figures.h"
#include "apps/cli/model_option.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "solvers/classify.h"
#include "solvers/simulation.h"
#include "solvers/zubov_lyapunov.h"

namespace lyapkit::cli {

namespace {

struct SimulateCommand {
  CommonOptions common;
  std::optional<std::string> model;  // refused unless the built-in GFL converter
  std::string reset = "none";
  std::string lvrt = "on";
  std::optional<std::string> limiter;  // default: the LVRT mode
  std::optional<double> fault_duration;
  std::string trace;
  SimulationOptions options;
  ZubovLyapunovOptions trigger;
  std::vector<double> phi = {1.0, 0.0, 0.05};
  std::vector<double> from;              // --from DELTA,OMEGA
  std::vector<std::string> fault_given;  // the fault-scenario options given with it
  bool uncertified = false;              // decide with the sampled region (not proved)
};

TriggerRegion trigger_region(const SimulateCommand& cmd) {
  return cmd.uncertified ? TriggerRegion::kSampled : TriggerRegion::kCertified;
}

// "certified" or "sampled, not proved": the kind of region a decision was made with.
const char* region_word(const ResetTrigger& trigger) {
  return trigger.region == TriggerRegion::kSampled ? "sampled, not proved" : "certified";
}

// The options of the fault scenario, which --from replaces.
const std::vector<std::string> kScenarioOptions = {
    "--fault-duration", "--fault-start", "--t-end",  "--lvrt",      "--limiter",
    "--omega-reset",    "--trace",       "--lvrt-k", "--lvrt-imax", "--lvrt-ramp",
    "--lvrt-threshold", "--f-max",       "--f-min",  "--dt",        "--svg"};

bool parse_on_off(const std::string& text, const char* option) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw Error(fmt::format("simulate: {} must be on or off, got '{}'", option, text));
}

// The command's options as the library's, checked before the Zubov construction (which takes a
// while).
SimulationOptions simulation_options(const SimulateCommand& cmd) {
  if (!cmd.fault_duration) throw Error("simulate: --fault-duration S is required");
  SimulationOptions options = cmd.options;
  options.fault_duration = *cmd.fault_duration;
  options.lvrt.enabled = parse_on_off(cmd.lvrt, "--lvrt");
  // Without LVRT the default is SPEC §1 exactly: no limiter unless asked for.
  options.limiter.enabled =
      cmd.limiter ? parse_on_off(*cmd.limiter, "--limiter") : options.lvrt.enabled;
  options.reset.mode = parse_reset_mode(cmd.reset);
  options.validate("simulate");
  if (cmd.common.json && !cmd.trace.empty() && names_stdout(cmd.trace))
    throw Error("simulate: --trace must not be stdout with --json (stdout holds the JSON alone)");
  return options;
}

ZubovLyapunovOptions trigger_options(const SimulateCommand& cmd) {
  if (cmd.phi.size() != 3) throw Error("simulate: --phi takes three numbers q0,q1,q2");
  ZubovLyapunovOptions zb = cmd.trigger;
  zb.phi = {cmd.phi[0], cmd.phi[1], cmd.phi[2]};
  if (zb.rays < 8) throw Error(fmt::format("simulate: --rays must be >= 8, got {}", zb.rays));
  return zb;
}

// One run's printed result: its options, the trigger and the outcome.
struct Report {
  const SimulateCommand& cmd;
  const SimulationOptions& options;
  const ZubovLyapunovOptions& zb;
  const ResetTrigger& trigger;
  const SimulationResult& r;
  double sep;
  double seconds;
};

nlohmann::json report_json(const Report& report) {
  const auto& [cmd, options, zb, trigger, r, sep, seconds] = report;
  nlohmann::json j = {
      {"synchronized", r.synchronized},
      {"outcome", r.outcome},
      {"slips", r.slips},
      {"slips_from", r.slips_from_reset ? "reset" : "clearing"},
      {"settled_sep_k", r.settled_sep_k ? nlohmann::json(*r.settled_sep_k) : nlohmann::json()},
      {"state_at_exit", r.decided ? nlohmann::json{r.state_at_exit[0], r.state_at_exit[1]}
                                  : nlohmann::json(nullptr)},
      {"state_at_exit_shifted", r.decided
                                    ? nlohmann::json{r.state_at_exit[0] - sep, r.state_at_exit[1]}
                                    : nlohmann::json(nullptr)},
      {"t_exit", r.t_exit},
      {"v_at_exit", r.decided ? nlohmann::json(r.v_at_exit) : nlohmann::json(nullptr)},
      {"decided", r.decided},
      {"level", optional_json(r.level)},
      {"decision", trigger.region == TriggerRegion::kSampled ? "sampled" : "certified"},
      {"certified", trigger.certified()},
      {"certificate", trigger.certificate_message},
      {"level_sampled", trigger.spec.level},
      {"level_sampled_check", trigger.level_verified},
      {"reset", reset_mode_name(options.reset.mode)},
      {"judged_unstable", r.judged_unstable},
      {"reset_fired", r.reset_fired},
      {"reset_time", optional_json(r.reset_time)},
      {"state_after_reset", r.reset_fired
                                ? nlohmann::json({r.state_after_reset[0], r.state_after_reset[1]})
                                : nlohmann::json(nullptr)},
      {"limiter_reached", r.limiter_reached},
      {"final_state", {r.final_state[0], r.final_state[1]}},
      {"final_offset", r.final_offset},
      {"lvrt_at_end", r.lvrt_at_end},
      {"pre_fault_uc", r.pre_fault_uc},
      {"sep_delta", sep},
      {"trace_csv", cmd.trace.empty() ? nlohmann::json(nullptr) : nlohmann::json(cmd.trace)},
      {"lvrt", options.lvrt.enabled ? "on" : "off"},
      {"limiter", options.limiter.enabled ? "on" : "off"},
      {"fault_start", options.fault_start},
      {"fault_duration", options.fault_duration},
      {"t_end", options.t_end},
      {"f_max_hz", options.limiter.f_max_hz},
      {"f_min_hz", options.limiter.f_min_hz},
      {"omega_reset", options.reset.omega_cr},
      {"zubov_degree", zb.degree},
      {"phi", cmd.phi},
      {"seconds", seconds}};
  if (options.lvrt.enabled)
    j["lvrt_rule"] = {{"u_threshold", options.lvrt.u_threshold},
                      {"k_q", options.lvrt.k_q},
                      {"i_max", options.lvrt.i_max},
                      {"id_ramp", options.lvrt.id_ramp},
                      {"t_measure", options.lvrt.t_measure}};
  return j;
}

void print_table(const Report& report) {
  const auto& [cmd, options, zb, trigger, r, sep, seconds] = report;
  fmt::print(
      "PLL-reset simulation (SPEC §5): reset {}, LVRT {}, limiter {}, fault at {:g} s for {:g} "
      "s\n",
      reset_mode_name(options.reset.mode), options.lvrt.enabled ? "on" : "off",
      options.limiter.enabled ? "on" : "off", options.fault_start, options.fault_duration);
  if (options.lvrt.enabled)
    fmt::print(
        "LVRT rule     I_q = {:g}*({:g} - U) below {:g} p.u., I_max = {:g} p.u., "
        "I_d ramp {:g} p.u./s\n",
        options.lvrt.k_q, options.lvrt.u_threshold, options.lvrt.u_threshold, options.lvrt.i_max,
        options.lvrt.id_ramp);
  if (options.limiter.enabled)
    fmt::print("limiter       {:g} .. {:g} Hz\n", options.limiter.f_min_hz,
               options.limiter.f_max_hz);
  else
    fmt::print("limiter       off (SPEC §1: the PLL frequency is not bounded)\n");
  if (options.lvrt.enabled && r.pre_fault_uc < options.lvrt.u_threshold)
    fmt::print(
        "note          pre-fault |U_c| = {:.4f} p.u. is below the LVRT threshold: LVRT is "
        "active in steady state\n",
        r.pre_fault_uc);
  if (!r.decided) {
    fmt::print("decision      none: LVRT never exited after clearing\n");
  } else {
    fmt::print("decision at   t = {:.4f} s ({:.4f} s after clearing)\n", r.t_exit,
               r.t_exit - options.fault_start - options.fault_duration);
    fmt::print("state         delta = {:.4f} rad (shifted {:.4f}), omega = {:.4f} rad/s\n",
               r.state_at_exit[0], r.state_at_exit[0] - sep, r.state_at_exit[1]);
    fmt::print("V             {:.6g}  ({} level c = {}, Zubov M = {}) -> {}\n", r.v_at_exit,
               region_word(trigger), optional_text(r.level, "{:.6f}"), zb.degree,
               r.judged_unstable ? "outside: judged unstable"
                                 : fmt::format("inside the {} region", region_word(trigger)));
    fmt::print("region        {}\n", trigger.certificate_message);
    if (r.reset_fired)
      fmt::print("reset         fired at t = {:.4f} s -> delta = {:.4f}, omega = {:.4f}\n",
                 *r.reset_time, r.state_after_reset[0], r.state_after_reset[1]);
    else
      fmt::print("reset         not fired ({})\n",
                 r.judged_unstable ? "judged unstable, reset none"
                                   : fmt::format("inside the {} region", region_word(trigger)));
  }
  fmt::print("outcome       {}\n", r.outcome);
  fmt::print("synchronised  {}\n", r.synchronized ? "yes" : "no");
  fmt::print("settled on    {}\n", r.settled_sep_k ? fmt::format("delta_s {:+d}*2pi (k = {})",
                                                                 *r.settled_sep_k, *r.settled_sep_k)
                                                   : std::string("no SEP"));
  fmt::print("slips         {} after {}\n", r.slips, r.slips_from_reset ? "the reset" : "clearing");
  if (!cmd.trace.empty()) fmt::print("trace         {}\n", cmd.trace);
  fmt::print("seconds       {:.2f}\n", seconds);
}

// `--from`: classify (solvers/classify.h) the post-fault trajectory from the state, and the
// trigger's V and decision there (the generated header's NAME_is_inside), with the sampled
// segment test beside it.
void run_from(const SimulateCommand& cmd) {
  Stopwatch clock;
  if (cmd.from.size() != 2) throw Error("simulate: --from takes two numbers delta,omega");
  if (!cmd.fault_given.empty())
    throw Error(
        fmt::format("simulate: {} does not apply with --from (a run of the post-fault "
                    "dynamics from that state)",
                    cmd.fault_given.front()));
  if (cmd.reset != "none") throw Error("simulate: --reset does not apply with --from");
  const GflModel model(load_params(cmd.common));
  const ZubovLyapunovOptions zb = trigger_options(cmd);
  const ResetTrigger trigger =
      make_reset_trigger(model, build_zubov_lyapunov(model, zb, "simulate"), trigger_region(cmd));
  ClassifyOptions co;
  co.record_path = true;
  const Outcome fate =
      classify(model.stage(Stage::kPostFault), model.sep_delta(), {cmd.from[0], cmd.from[1]}, co);
  const double v = trigger.value(cmd.from[0], cmd.from[1]);
  const bool inside = trigger.inside(cmd.from[0], cmd.from[1]);
  const bool inside_sampled = trigger.inside_sampled(cmd.from[0], cmd.from[1]);
  if (cmd.common.json) {
    nlohmann::json path = nlohmann::json::array();
    for (const Vec2& x : fate.path) path.push_back({x[0], x[1]});
    print_json({{"from", cmd.from},
                {"v", v},
                {"level", optional_json(trigger.level())},
                {"decision", trigger.region == TriggerRegion::kSampled ? "sampled" : "certified"},
                {"certified", trigger.certified()},
                {"certificate", trigger.certificate_message},
                {"inside", inside},
                {"level_sampled", trigger.spec.level},
                {"level_sampled_check", trigger.level_verified},
                {"inside_sampled", inside_sampled},
                {"settled", fate.settled},
                {"settled_sep_k", fate.settled ? nlohmann::json(fate.sep_index) : nullptr},
                {"synchronized", fate.settled && fate.sep_index == 0},
                {"outcome", fate.reason},
                {"t_decided", fate.t},
                {"trajectory", path},
                {"sep_delta", model.sep_delta()},
                {"zubov_degree", zb.degree},
                {"phi", cmd.phi},
                {"seconds", clock.seconds()}});
    return;
  }
  fmt::print("post-fault run from delta = {:g} rad, omega = {:g} rad/s (SPEC §1)\n", cmd.from[0],
             cmd.from[1]);
  fmt::print("V             {:.6g}  ({} level c = {}, Zubov M = {}) -> {}\n", v,
             region_word(trigger), optional_text(trigger.level(), "{:.6f}"), zb.degree,
             inside ? fmt::format("inside the {} region", region_word(trigger))
                    : "outside: a reset would fire");
  fmt::print("region        {}\n", trigger.certificate_message);
  fmt::print("sampled       V <= {:.6f} on the segment from the SEP: {} (not proved)\n",
             trigger.spec.level, inside_sampled ? "yes" : "no");
  fmt::print("outcome       {} (at t = {:.3f} s)\n", fate.reason, fate.t);
  fmt::print("seconds       {:.2f}\n", clock.seconds());
}

void run(const SimulateCommand& cmd) {
  if (!cmd.from.empty()) return run_from(cmd);
  require_builtin_gfl(cmd.model, "simulate", "the LVRT and PLL-reset simulation (Fig. 5/6)");
  Stopwatch clock;
  const Params params = load_params(cmd.common);
  const SimulationOptions options = simulation_options(cmd);
  const ZubovLyapunovOptions zb = trigger_options(cmd);
  const GflModel model(params);
  // Once per run, through the same pipeline as `lyapkit zubov` and `codegen --method zubov`.
  const ResetTrigger trigger =
      make_reset_trigger(model, build_zubov_lyapunov(model, zb, "simulate"), trigger_region(cmd));
  const SimulationResult r = simulate(model, trigger, options);
  if (!cmd.trace.empty()) write_file_atomically(cmd.trace, trace_csv(r.trace), "simulate --trace");
  const Report report{cmd, options, zb, trigger, r, model.sep_delta(), clock.seconds()};
  if (cmd.common.json)
    print_json(report_json(report));
  else
    print_table(report);
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto* command = app.add_subcommand(
      "simulate", "Time-domain run with LVRT, PLL frequency limiter and Lyapunov-triggered reset");
  auto cmd = std::make_shared<SimulateCommand>();
  add_model_option(*command, cmd->model);
  add_common_options(*command, cmd->common);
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
  add_integer_option(*command, "--rays", cmd->trigger.rays, "Rays of the critical-level search");
  add_number_list_option(*command, "--from", cmd->from,
                         "Instead of the fault scenario: the post-fault dynamics from this state "
                         "delta,omega (rad, rad/s), its fate and the trigger's V there");
  command->add_flag("--uncertified", cmd->uncertified,
                    "Decide with the sampled region (not proved) instead of the certified one");
  const auto svg = add_svg_option(*command, "Write the delta, omega, U_c traces as SVG here");
  command->callback([cmd, command, svg] {
    for (const auto& name : kScenarioOptions)
      if (command->count(name) > 0) cmd->fault_given.push_back(name);
    run(*cmd);
    if (!cmd->from.empty()) return;
    write_simulate_figure(*svg, cmd->common, simulation_options(*cmd), trigger_options(*cmd),
                          trigger_region(*cmd));
  });
}

}  // namespace lyapkit::cli

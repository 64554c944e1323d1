// `lyapkit network [--case FILE.m] --reset none|omega|omega-delta ...`: the multi-machine case of
// the paper (§V.C, SPEC §6) on a MATPOWER case: load flow, phasor simulation with the GFL
// converter's PLL, LVRT and reset, an optional CSV trace and SVG figure.
#include <fmt/format.h>

#include <filesystem>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "apps/cli/shared_options.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "solvers/network/case_file.h"
#include "solvers/network/network_figure.h"
#include "solvers/network/network_report.h"
#include "solvers/network/thevenin_trigger.h"
#include "solvers/option_words.h"

#ifndef LYAPKIT_NETWORKS_DIR
#error "LYAPKIT_NETWORKS_DIR (the source tree's networks/) must be defined by the build"
#endif

namespace lyapkit::cli {

namespace {

struct NetworkCommand {
  std::string case_file;
  std::optional<std::string> model;  // refused unless the built-in GFL converter
  std::string reset = "none";
  std::string trigger = "delay";
  std::string extra = extra_impedance_name(StudyOptions{}.extra);
  std::string lvrt = "on";
  std::string trace, svg;
  bool json = false;
  StudyOptions study;
  MultiMachineOptions sim;
  ZubovLyapunovOptions zubov;
  std::vector<double> phi = {1.0, 0.0, 0.05};
};

// The shipped WSCC 9-bus case: the installed copy next to the executable
// (BIN/../share/lyapkit/networks/wscc9.m), else the source tree's; throws naming both.
std::string default_case() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path installed =
      ec ? fs::path("BIN/../share/lyapkit/networks/wscc9.m")
         : (exe.parent_path() / ".." / "share" / "lyapkit" / "networks" / "wscc9.m")
               .lexically_normal();
  if (!ec && fs::is_regular_file(installed, ec)) return installed.string();
  const fs::path source = fs::path(LYAPKIT_NETWORKS_DIR) / "wscc9.m";
  if (fs::is_regular_file(source, ec)) return source.string();
  throw Error(fmt::format(
      "network: the default case wscc9.m is neither installed at {} nor in the source tree at {}; "
      "pass --case FILE.m",
      installed.string(), source.string()));
}

// The study's options from the flags; throws Error for an unknown --extra-impedance or --lvrt.
StudyOptions study_options(const NetworkCommand& cmd) {
  StudyOptions o = cmd.study;
  o.extra = parse_extra_impedance(cmd.extra);
  o.converter.lvrt.enabled = on_off(cmd.lvrt, "network", "--lvrt");
  return o;
}

// The run's options from the flags; throws Error for an unknown --reset or --trigger.
MultiMachineOptions run_options(const NetworkCommand& cmd) {
  MultiMachineOptions o = cmd.sim;
  o.reset.mode = parse_reset_mode(cmd.reset, "network: reset");
  o.reset.trigger = parse_network_trigger(cmd.trigger);
  return o;
}

// The Zubov options of the lyapunov trigger; throws Error unless --phi has three numbers.
ZubovLyapunovOptions trigger_zubov(const NetworkCommand& cmd) {
  ZubovLyapunovOptions zubov = cmd.zubov;
  zubov.phi = gfl_phi(cmd.phi, "network");
  return zubov;
}

// The Fig. 13 analogue: the run and the same fault with the two other resets, as SVG.
void write_figure(const NetworkRun& run, const TriggerRule& rule) {
  std::vector<FigureRun> runs;
  for (ResetMode mode : {ResetMode::kNone, ResetMode::kOmega, ResetMode::kOmegaDelta}) {
    MultiMachineOptions each = run.sim;
    each.reset.mode = mode;
    runs.push_back(
        {reset_mode_name(mode), mode == run.sim.reset.mode
                                    ? run.result.trace
                                    : simulate_multi_machine(run.study, each, rule).trace});
  }
  const NetworkFaultOptions& fault = run.sim.fault;
  write_file_atomically(
      run.svg,
      network_figure_svg(runs, fmt::format("{}: fault at bus {} for {:g} s, extra impedance {}",
                                           run.case_path, fault.bus, fault.duration,
                                           extra_impedance_name(run.study.options.extra))),
      "--svg");
}

void run(const NetworkCommand& cmd) {
  require_builtin_gfl(cmd.model, "network", "the multi-machine case (§V.C)");
  Stopwatch clock;
  const StudyOptions study = study_options(cmd);
  const MultiMachineOptions sim = run_options(cmd);
  const ZubovLyapunovOptions zubov = trigger_zubov(cmd);
  const std::string path = cmd.case_file.empty() ? default_case() : cmd.case_file;
  NetworkRun run{path, prepare_study(read_matpower_case(path), study), sim, {}, cmd.trace, cmd.svg,
                 0};
  const TriggerRule rule = sim.reset.trigger == NetworkTrigger::kLyapunov
                               ? make_thevenin_zubov_rule(run.study, zubov)
                               : TriggerRule{};
  run.result = simulate_multi_machine(run.study, sim, rule);
  if (!cmd.trace.empty())
    write_file_atomically(cmd.trace, network_trace_csv(run.result.trace), "--trace");
  if (!cmd.svg.empty()) write_figure(run, rule);
  run.seconds = clock.seconds();
  print_result(run, cmd.json);
}

}  // namespace

void register_network(CLI::App& app) {
  auto cmd = std::make_shared<NetworkCommand>();
  CLI::App* command = add_model_command(
      app, "network",
      "Multi-machine case: MATPOWER network, GFL converter with PLL reset (SPEC §6)", cmd->model);
  StudyOptions& st = cmd->study;
  MultiMachineOptions& o = cmd->sim;
  command->add_option("--case", cmd->case_file,
                      "MATPOWER case file (default: the shipped networks/wscc9.m)");
  add_integer_option(*command, "--converter-bus", st.converter.bus,
                     "Bus whose generator the converter replaces");
  add_number_option(*command, "--converter-q", st.converter.q_mvar,
                    "Converter reactive power, Mvar");
  command
      ->add_option("--extra-impedance", cmd->extra,
                   "series, series-converter-base, parallel or none")
      ->capture_default_str();
  add_integer_option(*command, "--fault-bus", o.fault.bus, "Bus of the three-phase fault");
  add_number_option(*command, "--fault-start", o.fault.start, "Fault inception, s");
  add_number_option(*command, "--fault-duration", o.fault.duration, "Fault duration, s");
  add_number_option(*command, "--rf", o.fault.rf_ohm, "Fault resistance, ohm");
  command->add_option("--reset", cmd->reset, "PLL reset: none, omega or omega-delta")
      ->capture_default_str();
  add_number_option(*command, "--reset-delay", o.reset.delay, "Reset instant after clearing, s");
  add_number_option(*command, "--omega-reset", o.reset.omega_target,
                    "omega_c after a reset, rad/s");
  command->add_option("--trigger", cmd->trigger, "delay, or lyapunov (Thevenin + Zubov region)")
      ->capture_default_str();
  add_number_option(*command, "--t-end", o.t_end, "End of the run, s");
  add_number_option(*command, "--dt", o.dt, "Fixed RK4 step, s");
  command->add_option("--lvrt", cmd->lvrt, "on: grid-code LVRT rule; off: constant current")
      ->capture_default_str();
  add_number_option(*command, "--lvrt-k", st.converter.lvrt.k_q,
                    "LVRT reactive current gain, p.u./p.u.");
  add_number_option(*command, "--lvrt-imax", st.converter.lvrt.i_max,
                    "LVRT current limit, p.u. on the converter rating");
  add_number_option(*command, "--lvrt-ramp", st.converter.lvrt.id_ramp,
                    "d-axis current recovery ramp, p.u./s");
  add_number_option(*command, "--governor-lag", st.machines.governor_lag_s,
                    "Governor and turbine lag, s");
  add_integer_option(*command, "--degree", cmd->zubov.degree,
                     "Zubov degree M of the lyapunov trigger");
  add_number_list_option(*command, "--phi", cmd->phi, "Zubov phi as q0,q1,q2");
  command->add_option("--trace", cmd->trace, "Write the trace CSV here");
  command->add_option("--svg", cmd->svg, "Write the Fig. 13 analogue (three resets) as SVG here");
  command->add_flag("--json", cmd->json, "One JSON object on stdout");
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli

// `lyapkit network [--case FILE.m] --reset none|omega|omega-delta ...`: the multi-machine case of
// the paper (§V.C, SPEC §6) on a MATPOWER case: load flow, phasor simulation with the GFL
// converter's PLL, LVRT and reset, an optional CSV trace and SVG figure.
#include <fmt/format.h>

#include <filesystem>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/units.h"
#include "solvers/network/case_file.h"
#include "solvers/network/multi_machine.h"
#include "solvers/network/network_figure.h"
#include "solvers/network/thevenin_trigger.h"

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

nlohmann::json load_flow_json(const NetworkStudy& s) {
  nlohmann::json buses = nlohmann::json::array();
  for (size_t i = 0; i < s.grid.nodes.size(); ++i)
    buses.push_back({{"bus", s.grid.nodes[i].id},
                     {"vm", std::abs(s.load_flow.v[i])},
                     {"va", std::arg(s.load_flow.v[i])}});
  nlohmann::json machines = nlohmann::json::array();
  for (const Machine& m : s.machines)
    machines.push_back({{"bus", s.grid.nodes[m.node].id},
                        {"internal_node", m.internal_id},
                        {"emf", m.emf},
                        {"delta", m.delta0},
                        {"pm", m.pm0}});
  const ConverterPoint& c = s.converter;
  return {{"buses", buses},
          {"machines", machines},
          {"converter",
           {{"bus", s.grid.nodes[c.node].id},
            {"p", c.s0.real()},
            {"q", c.s0.imag()},
            {"i_c", c.i_c},
            {"phi_I", c.phi_i},
            {"delta", c.delta0}}},
          {"extra_node", s.extra_node_id ? nlohmann::json(*s.extra_node_id) : nlohmann::json()},
          {"iterations", s.load_flow.iterations}};
}

void run(NetworkCommand cmd) {
  require_builtin_gfl(cmd.model, "network", "the multi-machine case (§V.C)");
  Stopwatch clock;
  StudyOptions study_options = cmd.study;
  study_options.extra = parse_extra_impedance(cmd.extra);
  if (cmd.lvrt != "on" && cmd.lvrt != "off")
    throw Error(fmt::format("network: --lvrt must be on or off, got '{}'", cmd.lvrt));
  study_options.converter.lvrt.enabled = cmd.lvrt == "on";
  MultiMachineOptions sim = cmd.sim;
  sim.reset.mode = parse_reset_mode(cmd.reset, "network: reset");
  sim.reset.trigger = parse_network_trigger(cmd.trigger);
  if (cmd.phi.size() != 3) throw Error("network: --phi takes three numbers q0,q1,q2");
  ZubovLyapunovOptions zubov = cmd.zubov;
  zubov.phi = {cmd.phi[0], cmd.phi[1], cmd.phi[2]};
  const std::string path = cmd.case_file.empty() ? default_case() : cmd.case_file;

  const NetworkStudy study = prepare_study(read_matpower_case(path), study_options);
  const ConverterOptions& conv = study.options.converter;
  const TriggerRule rule = sim.reset.trigger == NetworkTrigger::kLyapunov
                               ? make_thevenin_zubov_rule(study, zubov)
                               : TriggerRule{};
  const MultiMachineResult r = simulate_multi_machine(study, sim, rule);
  if (!cmd.trace.empty()) write_file_atomically(cmd.trace, network_trace_csv(r.trace), "--trace");
  if (!cmd.svg.empty()) {
    std::vector<FigureRun> runs;
    for (ResetMode mode : {ResetMode::kNone, ResetMode::kOmega, ResetMode::kOmegaDelta}) {
      MultiMachineOptions each = sim;
      each.reset.mode = mode;
      runs.push_back(
          {reset_mode_name(mode),
           mode == sim.reset.mode ? r.trace : simulate_multi_machine(study, each, rule).trace});
    }
    write_file_atomically(
        cmd.svg,
        network_figure_svg(runs, fmt::format("{}: fault at bus {} for {:g} s, extra impedance {}",
                                             path, sim.fault.bus, sim.fault.duration,
                                             extra_impedance_name(study_options.extra))),
        "--svg");
  }
  const double seconds = clock.seconds();
  const LvrtOptions& lv = conv.lvrt;

  if (cmd.json) {
    nlohmann::json j = {
        {"synchronized", r.synchronized},
        {"machines_synchronized", r.machines_synchronized},
        {"outcome", r.outcome},
        {"final_delta", r.final_delta},
        {"pre_fault_delta", r.pre_fault_delta},
        {"max_voltage_deviation", r.max_voltage_deviation},
        {"max_power_deviation", r.max_power_deviation},
        {"limiter_reached", r.limiter_reached},
        {"slips", r.slips},
        {"reset", reset_mode_name(sim.reset.mode)},
        {"trigger", network_trigger_name(sim.reset.trigger)},
        {"reset_time", optional_json(r.reset_time)},
        {"load_flow", load_flow_json(study)},
        {"trace_csv", cmd.trace.empty() ? nlohmann::json() : nlohmann::json(cmd.trace)},
        {"svg", cmd.svg.empty() ? nlohmann::json() : nlohmann::json(cmd.svg)},
        {"case", path},
        {"extra_impedance", extra_impedance_name(study_options.extra)},
        {"converter_bus", conv.bus},
        {"fault_bus", sim.fault.bus},
        {"fault_duration", sim.fault.duration},
        {"rf_ohm", sim.fault.rf_ohm},
        {"lvrt", cmd.lvrt},
        {"seconds", seconds}};
    if (lv.enabled)
      j["lvrt_rule"] = {{"u_threshold", lv.u_threshold},
                        {"k_q", lv.k_q},
                        {"i_max", lv.i_max},
                        {"id_ramp", lv.id_ramp},
                        {"t_measure", lv.t_measure}};
    if (r.decision)
      j["decision"] = {{"fire", r.decision->fire},
                       {"value", r.decision->value},
                       {"level", optional_json(r.decision->level)},
                       {"message", r.decision->message}};
    print_json(j);
    return;
  }
  const ConverterPoint& c = study.converter;
  fmt::print("Multi-machine case (SPEC §6): {}, converter at bus {}, extra impedance {}\n", path,
             conv.bus, extra_impedance_name(study_options.extra));
  fmt::print("load flow     {} iterations; bus |V| p.u. / angle deg:\n",
             study.load_flow.iterations);
  for (size_t i = 0; i < study.grid.nodes.size(); ++i)
    fmt::print("  bus {:>3}  {:.4f}  {:+8.3f}\n", study.grid.nodes[i].id,
               std::abs(study.load_flow.v[i]), std::arg(study.load_flow.v[i]) * 180.0 / kPi);
  for (const Machine& m : study.machines)
    fmt::print(
        "machine       bus {} (internal node {}): |E'| = {:.4f} p.u., delta = {:.4f} rad, "
        "P_m = {:.1f} MW\n",
        study.grid.nodes[m.node].id, m.internal_id, m.emf, m.delta0, m.pm0 * study.grid.base_mva);
  fmt::print(
      "converter     P = {:.1f} MW, Q = {:.1f} Mvar, I_c = {:.4f} p.u. on {:g} MVA, "
      "phi_I = {:+.4f} rad\n",
      c.s0.real() * study.grid.base_mva, c.s0.imag() * study.grid.base_mva, c.i_c, conv.rating_mva,
      c.phi_i);
  if (lv.enabled)
    fmt::print(
        "LVRT rule     I_q = {:g}*({:g} - U) + I_q0 below {:g} p.u., I_max = {:g} p.u., "
        "I_d ramp {:g} p.u./s\n",
        lv.k_q, lv.u_threshold, lv.u_threshold, lv.i_max, lv.id_ramp);
  else
    fmt::print("LVRT          off (constant current)\n");
  fmt::print("fault         bus {}, R_f = {:g} ohm, {:g} s at t = {:g} s\n", sim.fault.bus,
             sim.fault.rf_ohm, sim.fault.duration, sim.fault.start);
  fmt::print("reset         {} ({} trigger, {:g} s after clearing): {}\n",
             reset_mode_name(sim.reset.mode), network_trigger_name(sim.reset.trigger),
             sim.reset.delay,
             r.reset_time ? fmt::format("fired at t = {:.4f} s", *r.reset_time) : "not fired");
  if (r.decision) fmt::print("decision      {}\n", r.decision->message);
  fmt::print("outcome       {}\n", r.outcome);
  fmt::print("synchronised  {}\n", r.synchronized ? "yes" : "no");
  fmt::print("final delta   {:.4f} rad (pre-fault {:.4f} rad)\n", r.final_delta, r.pre_fault_delta);
  fmt::print("max |dU|      {:.4f} p.u. (from {:g} s after clearing)\n", r.max_voltage_deviation,
             sim.deviation_delay);
  fmt::print("max |dP|      {:.4f} p.u. on {:g} MVA\n", r.max_power_deviation, study.grid.base_mva);
  if (!cmd.trace.empty()) fmt::print("trace         {}\n", cmd.trace);
  if (!cmd.svg.empty()) fmt::print("figure        {}\n", cmd.svg);
  fmt::print("seconds       {:.2f}\n", seconds);
}

}  // namespace

void register_network(CLI::App& app) {
  auto* command = app.add_subcommand(
      "network", "Multi-machine case: MATPOWER network, GFL converter with PLL reset (SPEC §6)");
  auto cmd = std::make_shared<NetworkCommand>();
  add_model_option(*command, cmd->model);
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

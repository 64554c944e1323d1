#include "solvers/network/network_report.h"

#include <fmt/format.h>

#include <complex>
#include <iterator>
#include <nlohmann/json.hpp>

#include "lib/units.h"
#include "solvers/report_json_internal.h"

namespace lyapkit {

using internal::optional_json;
using nlohmann::json;

namespace {

json path_json(const std::string& path) { return path.empty() ? json() : json(path); }

json load_flow_json(const NetworkStudy& s) {
  json buses = json::array();
  for (size_t i = 0; i < s.grid.nodes.size(); ++i)
    buses.push_back({{"bus", s.grid.nodes[i].id},
                     {"vm", std::abs(s.load_flow.v[i])},
                     {"va", std::arg(s.load_flow.v[i])}});
  json machines = json::array();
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
          {"extra_node", s.extra_node_id ? json(*s.extra_node_id) : json()},
          {"iterations", s.load_flow.iterations}};
}

// The LVRT rule and the trigger's decision, where there are.
void add_rule_and_decision(json& j, const NetworkRun& run) {
  const LvrtOptions& lv = run.study.options.converter.lvrt;
  if (lv.enabled)
    j["lvrt_rule"] = {{"u_threshold", lv.u_threshold},
                      {"k_q", lv.k_q},
                      {"i_max", lv.i_max},
                      {"id_ramp", lv.id_ramp},
                      {"t_measure", lv.t_measure}};
  if (const auto& d = run.result.decision)
    j["decision"] = {{"fire", d->fire},
                     {"value", d->value},
                     {"level", optional_json(d->level)},
                     {"message", d->message}};
}

// The study: case, load flow, machines, converter and LVRT rule.
void add_study(std::string& out, const NetworkRun& run) {
  auto to = std::back_inserter(out);
  const NetworkStudy& study = run.study;
  const ConverterOptions& conv = study.options.converter;
  const ConverterPoint& c = study.converter;
  fmt::format_to(to, "Multi-machine case (SPEC §6): {}, converter at bus {}, extra impedance {}\n",
                 run.case_path, conv.bus, extra_impedance_name(study.options.extra));
  fmt::format_to(to, "load flow     {} iterations; bus |V| p.u. / angle deg:\n",
                 study.load_flow.iterations);
  for (size_t i = 0; i < study.grid.nodes.size(); ++i)
    fmt::format_to(to, "  bus {:>3}  {:.4f}  {:+8.3f}\n", study.grid.nodes[i].id,
                   std::abs(study.load_flow.v[i]), std::arg(study.load_flow.v[i]) * 180.0 / kPi);
  for (const Machine& m : study.machines)
    fmt::format_to(to,
                   "machine       bus {} (internal node {}): |E'| = {:.4f} p.u., delta = {:.4f} "
                   "rad, P_m = {:.1f} MW\n",
                   study.grid.nodes[m.node].id, m.internal_id, m.emf, m.delta0,
                   m.pm0 * study.grid.base_mva);
  fmt::format_to(to,
                 "converter     P = {:.1f} MW, Q = {:.1f} Mvar, I_c = {:.4f} p.u. on {:g} MVA, "
                 "phi_I = {:+.4f} rad\n",
                 c.s0.real() * study.grid.base_mva, c.s0.imag() * study.grid.base_mva, c.i_c,
                 conv.rating_mva, c.phi_i);
  const LvrtOptions& lv = conv.lvrt;
  if (lv.enabled)
    fmt::format_to(to,
                   "LVRT rule     I_q = {:g}*({:g} - U) + I_q0 below {:g} p.u., I_max = {:g} "
                   "p.u., I_d ramp {:g} p.u./s\n",
                   lv.k_q, lv.u_threshold, lv.u_threshold, lv.i_max, lv.id_ramp);
  else
    fmt::format_to(to, "LVRT          off (constant current)\n");
}

}  // namespace

std::string to_json(const NetworkRun& run) {
  const MultiMachineResult& r = run.result;
  const MultiMachineOptions& sim = run.sim;
  const StudyOptions& study = run.study.options;
  json j = {{"synchronized", r.synchronized},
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
            {"load_flow", load_flow_json(run.study)},
            {"trace_csv", path_json(run.trace_csv)},
            {"svg", path_json(run.svg)},
            {"case", run.case_path},
            {"extra_impedance", extra_impedance_name(study.extra)},
            {"converter_bus", study.converter.bus},
            {"fault_bus", sim.fault.bus},
            {"fault_duration", sim.fault.duration},
            {"rf_ohm", sim.fault.rf_ohm},
            {"lvrt", study.converter.lvrt.enabled ? "on" : "off"},
            {"seconds", run.seconds}};
  add_rule_and_decision(j, run);
  return internal::json_text(j);
}

std::string report(const NetworkRun& run) {
  const MultiMachineResult& r = run.result;
  const MultiMachineOptions& sim = run.sim;
  std::string out;
  add_study(out, run);
  auto to = std::back_inserter(out);
  fmt::format_to(to, "fault         bus {}, R_f = {:g} ohm, {:g} s at t = {:g} s\n", sim.fault.bus,
                 sim.fault.rf_ohm, sim.fault.duration, sim.fault.start);
  fmt::format_to(to, "reset         {} ({} trigger, {:g} s after clearing): {}\n",
                 reset_mode_name(sim.reset.mode), network_trigger_name(sim.reset.trigger),
                 sim.reset.delay,
                 r.reset_time ? fmt::format("fired at t = {:.4f} s", *r.reset_time) : "not fired");
  if (r.decision) fmt::format_to(to, "decision      {}\n", r.decision->message);
  fmt::format_to(to, "outcome       {}\n", r.outcome);
  fmt::format_to(to, "synchronised  {}\n", r.synchronized ? "yes" : "no");
  fmt::format_to(to, "final delta   {:.4f} rad (pre-fault {:.4f} rad)\n", r.final_delta,
                 r.pre_fault_delta);
  fmt::format_to(to, "max |dU|      {:.4f} p.u. (from {:g} s after clearing)\n",
                 r.max_voltage_deviation, sim.deviation_delay);
  fmt::format_to(to, "max |dP|      {:.4f} p.u. on {:g} MVA\n", r.max_power_deviation,
                 run.study.grid.base_mva);
  if (!run.trace_csv.empty()) fmt::format_to(to, "trace         {}\n", run.trace_csv);
  if (!run.svg.empty()) fmt::format_to(to, "figure        {}\n", run.svg);
  fmt::format_to(to, "seconds       {:.2f}\n", run.seconds);
  return out;
}

}  // namespace lyapkit

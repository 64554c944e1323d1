// lyapkit.simulate (`lyapkit simulate`): the built-in GFL's time-domain run with LVRT and the
// Zubov-triggered PLL reset, and its trace as NumPy columns. The GIL is released while
// computing.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/stopwatch.h"
#include "solvers/gfl/reset_trigger.h"
#include "solvers/gfl/simulation.h"

namespace lyapkit::python {

namespace {

bool on_off(const std::string& text, const char* option) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw Error(fmt::format("simulate: {} must be on or off, got '{}'", option, text));
}

// The trace as named columns (SPEC §7 trace_csv's): t s, U_c p.u., delta rad, omega rad/s,
// f_hz Hz, reset/lvrt/fault flags, i_d/i_q p.u.
py::dict trace_columns(const std::vector<TraceRow>& trace) {
  const auto n = static_cast<py::ssize_t>(trace.size());
  py::array_t<double> t(n), uc(n), delta(n), omega(n), f(n), id(n), iq(n);
  py::array_t<bool> reset(n), lvrt(n), fault(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    const TraceRow& row = trace[static_cast<size_t>(k)];
    t.mutable_at(k) = row.t;
    uc.mutable_at(k) = row.uc;
    delta.mutable_at(k) = row.delta;
    omega.mutable_at(k) = row.omega;
    f.mutable_at(k) = row.f_hz;
    reset.mutable_at(k) = row.reset;
    lvrt.mutable_at(k) = row.lvrt;
    fault.mutable_at(k) = row.fault;
    id.mutable_at(k) = row.i_d;
    iq.mutable_at(k) = row.i_q;
  }
  py::dict d;
  d["t"] = t;
  d["U_c"] = uc;
  d["delta"] = delta;
  d["omega"] = omega;
  d["f_hz"] = f;
  d["reset"] = reset;
  d["lvrt"] = lvrt;
  d["fault"] = fault;
  d["i_d"] = id;
  d["i_q"] = iq;
  return d;
}

SimulationOptions simulation_options(double fault_duration, const std::string& reset,
                                     const std::string& lvrt,
                                     const std::optional<std::string>& limiter,
                                     const std::optional<double>& fault_start,
                                     const std::optional<double>& t_end,
                                     const std::optional<double>& omega_reset) {
  SimulationOptions options;
  options.fault_duration = fault_duration;
  if (fault_start) options.fault_start = *fault_start;
  if (t_end) options.t_end = *t_end;
  if (omega_reset) options.reset.omega_cr = *omega_reset;
  options.lvrt.enabled = on_off(lvrt, "lvrt");
  options.limiter.enabled = limiter ? on_off(*limiter, "limiter") : options.lvrt.enabled;
  options.reset.mode = parse_reset_mode(reset);
  options.validate("simulate");
  return options;
}

// What the run did: its fate, exit, reset and end (absolute δ, and shifted by the SEP's).
py::dict run_fields(const SimulationResult& r, double sep) {
  py::dict d;
  d["synchronized"] = r.synchronized;
  d["outcome"] = r.outcome;
  d["slips"] = r.slips;
  d["slips_from"] = r.slips_from_reset ? "reset" : "clearing";
  d["settled_sep_k"] = r.settled_sep_k ? py::object(py::int_(*r.settled_sep_k)) : py::none();
  d["state_at_exit"] =
      r.decided ? py::object(pair(r.state_at_exit[0], r.state_at_exit[1])) : py::none();
  d["state_at_exit_shifted"] =
      r.decided ? py::object(pair(r.state_at_exit[0] - sep, r.state_at_exit[1])) : py::none();
  d["t_exit"] = r.t_exit;
  d["v_at_exit"] = r.decided ? py::object(py::float_(r.v_at_exit)) : py::none();
  d["decided"] = r.decided;
  d["level"] = optional_number(r.level);
  d["judged_unstable"] = r.judged_unstable;
  d["reset_fired"] = r.reset_fired;
  d["reset_time"] = optional_number(r.reset_time);
  d["state_after_reset"] =
      r.reset_fired ? py::object(pair(r.state_after_reset[0], r.state_after_reset[1])) : py::none();
  d["limiter_reached"] = r.limiter_reached;
  d["final_state"] = pair(r.final_state[0], r.final_state[1]);
  d["final_offset"] = r.final_offset;
  d["lvrt_at_end"] = r.lvrt_at_end;
  d["pre_fault_uc"] = r.pre_fault_uc;
  d["sep_delta"] = sep;
  return d;
}

// The options the run was made with.
void add_option_fields(py::dict& d, const SimulationOptions& options) {
  d["reset"] = reset_mode_name(options.reset.mode);
  d["lvrt"] = options.lvrt.enabled ? "on" : "off";
  d["limiter"] = options.limiter.enabled ? "on" : "off";
  d["fault_start"] = options.fault_start;
  d["fault_duration"] = options.fault_duration;
  d["t_end"] = options.t_end;
  d["f_max_hz"] = options.limiter.f_max_hz;
  d["f_min_hz"] = options.limiter.f_min_hz;
  d["omega_reset"] = options.reset.omega_cr;
  if (!options.lvrt.enabled) return;
  py::dict rule;
  rule["u_threshold"] = options.lvrt.u_threshold;
  rule["k_q"] = options.lvrt.k_q;
  rule["i_max"] = options.lvrt.i_max;
  rule["id_ramp"] = options.lvrt.id_ramp;
  rule["t_measure"] = options.lvrt.t_measure;
  d["lvrt_rule"] = rule;
}

Result simulate_command(double fault_duration, const std::string& reset, const std::string& lvrt,
                        const std::optional<std::string>& limiter,
                        const std::optional<double>& fault_start,
                        const std::optional<double>& t_end,
                        const std::optional<double>& omega_reset, int degree,
                        const std::vector<double>& phi, int rays, const OptionalParams& params,
                        const std::optional<std::string>& trace) {
  Stopwatch clock;
  const Params p = params.value_or(Params{});
  const SimulationOptions options =
      simulation_options(fault_duration, reset, lvrt, limiter, fault_start, t_end, omega_reset);
  if (phi.size() != 3) throw Error("simulate: phi takes three numbers q0,q1,q2");
  if (rays < 8) throw Error(fmt::format("simulate: rays must be >= 8, got {}", rays));
  ZubovLyapunovOptions zb;
  zb.degree = degree;
  zb.phi = {phi[0], phi[1], phi[2]};
  zb.rays = rays;
  const GflModel model(p);
  std::optional<ResetTrigger> trigger;
  SimulationResult r;
  {
    py::gil_scoped_release release;
    trigger.emplace(make_reset_trigger(model, build_zubov_lyapunov(model, zb, "simulate")));
    r = simulate(model, *trigger, options);
  }
  if (trace) write_file_atomically(*trace, trace_csv(r.trace), "simulate --trace");
  py::dict d = run_fields(r, model.sep_delta());
  d["decision"] = "certified";
  d["certified"] = trigger->certified();
  d["certificate"] = trigger->certificate_message;
  d["level_sampled"] = trigger->spec.level;
  d["level_sampled_check"] = trigger->level_verified;
  d["trace_csv"] = trace ? py::object(py::str(*trace)) : py::none();
  add_option_fields(d, options);
  d["zubov_degree"] = zb.degree;
  d["phi"] = phi;
  d["trace"] = trace_columns(r.trace);
  d["seconds"] = clock.seconds();
  return Result("Simulate", d);
}

}  // namespace

void bind_simulate(py::module_& m) {
  using py::arg;
  const py::none none;
  const ZubovLyapunovOptions zo;
  const SimulationOptions so;
  m.def("simulate", &simulate_command, py::kw_only(), arg("fault_duration"), arg("reset") = "none",
        arg("lvrt") = "on", arg("limiter") = none, arg("fault_start") = so.fault_start,
        arg("t_end") = so.t_end, arg("omega_reset") = so.reset.omega_cr, arg("degree") = zo.degree,
        arg("phi") = gfl_default_phi(), arg("rays") = zo.rays, arg("params") = none,
        arg("trace") = none,
        "Time-domain run with LVRT and Zubov-triggered PLL reset (`lyapkit simulate`); "
        "trace holds NumPy columns t, U_c, delta, omega, f_hz, reset, lvrt, fault, i_d, i_q.");
}

}  // namespace lyapkit::python

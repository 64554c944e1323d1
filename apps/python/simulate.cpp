// lyapkit.simulate (`lyapkit simulate`): the built-in GFL's time-domain run with LVRT and the
// Zubov-triggered PLL reset, and its trace as NumPy columns. The GIL is released while
// computing.
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/atomic_file.h"
#include "lib/gfl/gfl_system.h"
#include "lib/stopwatch.h"
#include "solvers/gfl/reset_trigger.h"
#include "solvers/gfl/simulation.h"
#include "solvers/gfl/simulation_report.h"
#include "solvers/option_words.h"

namespace lyapkit::python {

namespace {

// One column of the trace as an array.
template <class T>
py::array_t<T> column(const std::vector<TraceRow>& trace, T TraceRow::*member) {
  py::array_t<T> a(static_cast<py::ssize_t>(trace.size()));
  for (size_t k = 0; k < trace.size(); ++k)
    a.mutable_at(static_cast<py::ssize_t>(k)) = trace[k].*member;
  return a;
}

// The trace as named columns (SPEC §7 trace_csv's): t s, U_c p.u., delta rad, omega rad/s,
// f_hz Hz, reset/lvrt/fault flags, i_d/i_q p.u.
py::dict trace_columns(const std::vector<TraceRow>& trace) {
  py::dict d;
  d["t"] = column(trace, &TraceRow::t);
  d["U_c"] = column(trace, &TraceRow::uc);
  d["delta"] = column(trace, &TraceRow::delta);
  d["omega"] = column(trace, &TraceRow::omega);
  d["f_hz"] = column(trace, &TraceRow::f_hz);
  d["reset"] = column(trace, &TraceRow::reset);
  d["lvrt"] = column(trace, &TraceRow::lvrt);
  d["fault"] = column(trace, &TraceRow::fault);
  d["i_d"] = column(trace, &TraceRow::i_d);
  d["i_q"] = column(trace, &TraceRow::i_q);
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
  options.lvrt.enabled = on_off(lvrt, "simulate", "lvrt");
  options.limiter.enabled =
      limiter ? on_off(*limiter, "simulate", "limiter") : options.lvrt.enabled;
  options.reset.mode = parse_reset_mode(reset);
  options.validate("simulate");
  return options;
}

Result simulate_command(double fault_duration, const std::string& reset, const std::string& lvrt,
                        const std::optional<std::string>& limiter,
                        const std::optional<double>& fault_start,
                        const std::optional<double>& t_end,
                        const std::optional<double>& omega_reset, int degree,
                        const std::vector<double>& phi, int rays, const OptionalParams& params,
                        const std::optional<std::string>& trace) {
  Stopwatch clock;
  const GflModel model(params.value_or(Params{}));
  SimulationReport report;
  report.options =
      simulation_options(fault_duration, reset, lvrt, limiter, fault_start, t_end, omega_reset);
  report.zubov = zubov_options(degree, gfl_phi(phi, "simulate"), "v", "exact", rays, "simulate");
  {
    py::gil_scoped_release release;
    const FaultScenario scenario = gfl_scenario(model);
    report.trigger =
        make_reset_trigger(scenario, build_zubov_lyapunov(scenario, report.zubov, "simulate"));
    report.result = simulate(model, report.trigger, report.options);
  }
  if (trace) write_file_atomically(*trace, trace_csv(report.result.trace), "simulate --trace");
  report.sep_delta = model.sep_delta();
  report.trace_path = trace.value_or("");
  report.seconds = clock.seconds();
  py::dict d = json_dict(report.to_json());  // solvers/gfl/simulation_report.h
  d["trace"] = trace_columns(report.result.trace);
  return Result("Simulate", d);
}

}  // namespace

void bind_simulate(py::module_& m) {
  const ZubovLyapunovOptions zo;
  const SimulationOptions so;
  m.def("simulate", &simulate_command, py::kw_only(), arg("fault_duration"), arg("reset") = "none",
        arg("lvrt") = "on", none("limiter"), arg("fault_start") = so.fault_start,
        arg("t_end") = so.t_end, arg("omega_reset") = so.reset.omega_cr, arg("degree") = zo.degree,
        arg("phi") = default_phi(2), arg("rays") = CriticalLevelOptions{}.rays, none("params"),
        none("trace"),
        "Time-domain run with LVRT and Zubov-triggered PLL reset (`lyapkit simulate`); "
        "trace holds NumPy columns t, U_c, delta, omega, f_hz, reset, lvrt, fault, i_d, i_q.");
}

}  // namespace lyapkit::python

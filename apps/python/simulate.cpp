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
#include "solvers/gfl/simulation_report.h"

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
  report.zubov = zubov_options(degree, phi, "v", "exact", rays, "simulate");
  {
    py::gil_scoped_release release;
    report.trigger =
        make_reset_trigger(model, build_zubov_lyapunov(model, report.zubov, "simulate"));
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
        arg("phi") = gfl_default_phi(), arg("rays") = zo.rays, none("params"), none("trace"),
        "Time-domain run with LVRT and Zubov-triggered PLL reset (`lyapkit simulate`); "
        "trace holds NumPy columns t, U_c, delta, omega, f_hz, reset, lvrt, fault, i_d, i_q.");
}

}  // namespace lyapkit::python

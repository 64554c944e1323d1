#include "solvers/simulation.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <cmath>
#include <complex>
#include <fstream>

#include "lib/error.h"

namespace lyapkit {

const char* reset_mode_name(ResetMode mode) {
  switch (mode) {
    case ResetMode::kNone:
      return "none";
    case ResetMode::kOmega:
      return "omega";
    case ResetMode::kOmegaDelta:
      return "omega-delta";
  }
  return "?";
}

ResetMode parse_reset_mode(const std::string& text) {
  if (text == "none") return ResetMode::kNone;
  if (text == "omega") return ResetMode::kOmega;
  if (text == "omega-delta") return ResetMode::kOmegaDelta;
  throw Error(fmt::format("simulate: --reset must be none, omega or omega-delta, got '{}'", text));
}

namespace {

using Complex = std::complex<double>;
using State = Eigen::Vector3d;  // (δ rad, x_I rad/s, U_m p.u.)

// What is held constant over one step: the network of the stage and the converter current.
struct Inputs {
  Complex z1, z2;  // Z_eq1∠θ1, Z_eq2∠θ2
  double ug = 0;
  Complex i_pll;  // current phasor in the PLL frame: i_d − j i_q (i_q > 0 supports voltage)
};

Inputs network(const StageModel& s) {
  Inputs in;
  in.z1 = std::polar(s.Zeq1, s.theta1);
  in.z2 = std::polar(s.Zeq2, s.theta2);
  in.ug = s.Ug;
  return in;
}

struct Pll {
  double kp, ki, omega_min, omega_max, t_measure;
};

struct Point {
  Complex uc;  // PCC voltage phasor, grid frame (eq. (1))
  double ucq;  // q-axis PCC voltage in the PLL frame; equals eq. (2) for a constant current
  double omega_raw, omega;  // PI output before / after the limiter, rad/s
  bool hold;                // anti-windup: integrator held
};

Point evaluate(const State& y, const Inputs& in, const Pll& pll) {
  const Complex rot = std::polar(1.0, y[0]);
  Point p;
  p.uc = in.z1 * in.ug + in.z2 * in.i_pll * rot;
  p.ucq = (p.uc * std::conj(rot)).imag();
  p.omega_raw = pll.kp * p.ucq + y[1];
  p.omega = std::clamp(p.omega_raw, pll.omega_min, pll.omega_max);
  p.hold = (p.omega_raw > pll.omega_max && p.ucq > 0) || (p.omega_raw < pll.omega_min && p.ucq < 0);
  return p;
}

State derivative(const State& y, const Inputs& in, const Pll& pll) {
  const Point p = evaluate(y, in, pll);
  return {p.omega, p.hold ? 0.0 : pll.ki * p.ucq, (std::abs(p.uc) - y[2]) / pll.t_measure};
}

// One fixed step of the classical Runge–Kutta method (Boost.Odeint runge_kutta4). Fixed
// steps, because the LVRT rule, the limiter's hold and the reset act between steps.
State rk4(const State& y, double h, const Inputs& in, const Pll& pll) {
  using Array = std::array<double, 3>;
  Array x = {y[0], y[1], y[2]};
  boost::numeric::odeint::runge_kutta4<Array>().do_step(
      [&](const Array& a, Array& dadt, double) {
        const State d = derivative(State(a[0], a[1], a[2]), in, pll);
        dadt = {d[0], d[1], d[2]};
      },
      x, 0.0, h);
  return {x[0], x[1], x[2]};
}

void validate(const SimulationOptions& o) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw Error("simulate: " + what);
  };
  need(o.fault_start >= 0, fmt::format("--fault-start must be >= 0 s, got {}", o.fault_start));
  need(o.fault_duration > 0,
       fmt::format("--fault-duration must be > 0 s, got {}", o.fault_duration));
  need(o.t_end <= 600.0, fmt::format("--t-end must be <= 600 s, got {}", o.t_end));
  need(o.t_end > o.fault_start + o.fault_duration,
       fmt::format("--t-end must be after the clearing instant {} s, got {}",
                   o.fault_start + o.fault_duration, o.t_end));
  need(o.dt > 0 && o.dt <= 1e-3, fmt::format("time step must be in (0, 1e-3] s, got {}", o.dt));
  need(o.trace_interval > 0, "trace interval must be > 0 s");
  need(o.limiter.f_max_hz > 50.0 && o.limiter.f_min_hz < 50.0,
       fmt::format("frequency limits must satisfy f_min < 50 Hz < f_max, got {} and {}",
                   o.limiter.f_min_hz, o.limiter.f_max_hz));
  const double w_max = 2.0 * kPi * (o.limiter.f_max_hz - 50.0);
  const double w_min = 2.0 * kPi * (o.limiter.f_min_hz - 50.0);
  need(o.reset.omega_cr >= w_min && o.reset.omega_cr <= w_max,
       fmt::format("--omega-reset {} rad/s is outside the frequency limiter", o.reset.omega_cr));
  need(o.reset.omega_after_delta >= w_min && o.reset.omega_after_delta <= w_max,
       "omega&delta reset target is outside the frequency limiter");
  if (o.lvrt.enabled) {
    need(o.lvrt.u_threshold > 0, "LVRT threshold must be > 0 p.u.");
    need(o.lvrt.k_q >= 0, fmt::format("--lvrt-k must be >= 0, got {}", o.lvrt.k_q));
    need(o.lvrt.i_max > 0, fmt::format("--lvrt-imax must be > 0 p.u., got {}", o.lvrt.i_max));
    need(o.lvrt.id_ramp > 0, fmt::format("--lvrt-ramp must be > 0 p.u./s, got {}", o.lvrt.id_ramp));
    need(o.lvrt.t_measure >= 10 * o.dt,
         fmt::format("LVRT measurement time constant must be >= 10 time steps, got {} s",
                     o.lvrt.t_measure));
  }
}

}  // namespace

SimulationResult simulate(const GflModel& model, const ResetTrigger& trigger,
                          const SimulationOptions& o) {
  validate(o);
  const Params& params = model.params();
  const Pll pll{params.Kp, params.Ki, 2.0 * kPi * (o.limiter.f_min_hz - 50.0),
                2.0 * kPi * (o.limiter.f_max_hz - 50.0), o.lvrt.t_measure};
  const Inputs normal = network(model.stage(Stage::kPostFault));
  const Inputs faulted = network(model.stage(Stage::kFault));
  const double id0 = params.Ic * std::cos(params.phi_I);
  const double iq0 = -params.Ic * std::sin(params.phi_I);  // voltage-supporting sign
  const double t_fault = o.fault_start, t_clear = o.fault_start + o.fault_duration;
  const double eps = 1e-9;

  SimulationResult r;
  r.level = trigger.region.c;
  // Pre-fault steady state: the SEP, U_cq = 0 so x_I = 0.
  Inputs in = normal;
  in.i_pll = Complex(id0, -iq0);
  State y(model.sep_delta(), 0.0, 0.0);
  y[2] = std::abs(evaluate(y, in, pll).uc);
  r.pre_fault_uc = y[2];
  double i_d = id0;  // ramp state of the active current
  bool lvrt_active = false, decided = false;
  double t = 0, next_row = 0;
  bool window_ok = true, in_window = false;
  double delta_lo = 0, delta_hi = 0;

  // Converter current for the coming step (LVRT rule, SPEC §5); updates the ramp state.
  auto currents = [&](const State& s, double* id, double* iq) {
    if (o.lvrt.enabled && lvrt_active) {
      *iq = std::clamp(o.lvrt.k_q * (o.lvrt.u_threshold - s[2]) + iq0, -o.lvrt.i_max, o.lvrt.i_max);
      *id = std::min(i_d, std::sqrt(std::max(0.0, o.lvrt.i_max * o.lvrt.i_max - *iq * *iq)));
    } else {
      *iq = iq0;
      *id = i_d;
    }
  };

  while (true) {
    const bool fault_on = t >= t_fault - eps && t < t_clear - eps;
    in = fault_on ? faulted : normal;
    double id = 0, iq = 0;
    currents(y, &id, &iq);
    in.i_pll = Complex(id, -iq);
    bool event = std::abs(t - t_fault) < eps || std::abs(t - t_clear) < eps;
    bool reset_now = false;

    // The decision (Fig. 6): at the first instant at/after clearing with LVRT inactive.
    if (!decided && t >= t_clear - eps && !lvrt_active) {
      decided = true;
      event = true;
      const Point p = evaluate(y, in, pll);
      r.t_exit = t;
      r.state_at_exit = {y[0], p.omega};
      r.v_at_exit = trigger.value(y[0], p.omega);
      r.judged_unstable = trigger.fires(y[0], p.omega);
      if (r.judged_unstable && o.reset.mode != ResetMode::kNone) {
        // Fig. 5: the integrator is set to ω_target − K_p U_cq; the ω&δ reset also holds the
        // angle so that δ restarts from 0 (the grid reference, constant here).
        double target = o.reset.omega_cr;
        if (o.reset.mode == ResetMode::kOmegaDelta) {
          y[0] = 0.0;
          target = o.reset.omega_after_delta;
        }
        y[1] = target - pll.kp * evaluate(y, in, pll).ucq;
        r.reset_fired = true;
        r.reset_time = t;
        reset_now = true;
        r.state_after_reset = {y[0], evaluate(y, in, pll).omega};
      }
    }

    const Point p = evaluate(y, in, pll);
    if (decided && p.omega_raw != p.omega) r.limiter_reached = true;
    if (t >= o.t_end - o.settle.window - eps) {
      if (!in_window) delta_lo = delta_hi = y[0];
      in_window = true;
      delta_lo = std::min(delta_lo, y[0]);
      delta_hi = std::max(delta_hi, y[0]);
      if (std::abs(p.omega) >= o.settle.omega_tol || delta_hi - delta_lo >= o.settle.delta_tol)
        window_ok = false;
    }
    const bool last = t >= o.t_end - eps;
    if (event || reset_now || last || t >= next_row - eps) {
      r.trace.push_back({t, std::abs(p.uc), y[0], p.omega, pll_frequency_hz(p.omega), reset_now,
                         lvrt_active, fault_on, id, iq});
      while (next_row <= t + eps) next_row += o.trace_interval;
    }
    if (last) break;

    double boundary = o.t_end;
    if (t < t_fault - eps)
      boundary = t_fault;
    else if (t < t_clear - eps)
      boundary = t_clear;
    const double h = std::min(o.dt, boundary - t);
    y = rk4(y, h, in, pll);
    if (!y.allFinite())
      throw Error(fmt::format("simulate: the state became non-finite at t = {} s", t));
    t = (boundary - (t + h) < eps) ? boundary : t + h;
    if (o.lvrt.enabled) {
      i_d = std::min(id0, id + o.lvrt.id_ramp * h);  // drops with the limit, rises on the ramp
      const bool was = lvrt_active;
      if (!lvrt_active && y[2] < o.lvrt.u_threshold)
        lvrt_active = true;
      else if (lvrt_active && y[2] >= o.lvrt.u_threshold)
        lvrt_active = false;
      if (was != lvrt_active && !r.trace.empty()) next_row = t;  // a row at entry and exit
    }
  }

  r.final_state = {y[0], r.trace.back().omega};
  r.slips = static_cast<int>(std::lround((y[0] - model.sep_delta()) / (2.0 * kPi)));
  r.final_offset = shifted_delta(y[0], model.sep_delta());
  r.lvrt_at_end = lvrt_active;
  r.decided = decided;
  r.synchronized = window_ok;
  if (r.synchronized) {
    r.outcome = r.slips == 0 ? "synchronised on delta_s"
                             : fmt::format("synchronised on delta_s {:+d}*2pi", r.slips);
    if (lvrt_active)
      r.outcome +=
          fmt::format(" (LVRT still active; equilibrium offset {:+.1e} rad)", r.final_offset);
  } else if (r.limiter_reached) {
    r.outcome = fmt::format(
        "loss of synchronism: PLL frequency runs to the limiter, {} slips by t_end", r.slips);
  } else if (std::abs(r.final_state[1]) > o.settle.omega_tol) {
    r.outcome =
        fmt::format("loss of synchronism: delta keeps slipping ({} slips by t_end)", r.slips);
  } else {
    r.outcome = "not settled by t_end (treated as not synchronised)";
  }
  if (!decided) r.outcome += "; no reset decision: LVRT never exited after clearing";
  return r;
}

void write_trace_csv(const std::vector<TraceRow>& trace, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw Error(fmt::format("simulate: cannot write trace file '{}'", path));
  out << "t,U_c,delta,omega,f_hz,reset,lvrt,fault,i_d,i_q\n";
  for (const auto& row : trace)
    out << fmt::format("{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:d},{:d},{:d},{:.6f},{:.6f}\n", row.t,
                       row.uc, row.delta, row.omega, row.f_hz, int(row.reset), int(row.lvrt),
                       int(row.fault), row.i_d, row.i_q);
  if (!out) throw Error(fmt::format("simulate: error while writing trace file '{}'", path));
}

}  // namespace lyapkit

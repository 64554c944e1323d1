#include "solvers/gfl/simulation.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <cmath>
#include <complex>

#include "lib/enum_names.h"
#include "lib/error.h"

namespace lyapkit {

namespace {

constexpr EnumNames<ResetMode, 3> kResetModeNames{{{ResetMode::kNone, "none"},
                                                   {ResetMode::kOmega, "omega"},
                                                   {ResetMode::kOmegaDelta, "omega-delta"}}};

}  // namespace

const char* reset_mode_name(ResetMode mode) { return enum_name(kResetModeNames, mode); }

ResetMode parse_reset_mode(const std::string& text, const std::string& where) {
  return parse_enum(kResetModeNames, text, where);
}

namespace {

// ω = 2π(f − 50), rad/s.
double omega_of_hz(double f_hz) { return 2.0 * kPi * (f_hz - 50.0); }

// Throws "WHERE: FIELD must be RULE, got VALUE" unless `value` is finite and `ok`.
void require(const char* where, bool ok, double value, const char* field, const std::string& rule) {
  if (!ok || !std::isfinite(value))
    throw Error(fmt::format("{}: {} must be {}, got {}", where, field, rule, value));
}

}  // namespace

void SimulationOptions::validate(const char* where) const {
  const std::string within_run = fmt::format("<= t_end's limit {} s", kMaxSimulationTime);
  require(where, fault_start >= 0 && fault_start <= kMaxSimulationTime, fault_start, "fault_start",
          "a finite number >= 0 s and " + within_run);
  require(where, fault_duration > 0 && fault_duration <= kMaxSimulationTime, fault_duration,
          "fault_duration", "a finite number > 0 s and " + within_run);
  require(where, settle.window > 0, settle.window, "settle.window", "a finite number > 0 s");
  require(where, settle.omega_tol > 0, settle.omega_tol, "settle.omega_tol",
          "a finite number > 0 rad/s");
  require(where, settle.delta_tol > 0, settle.delta_tol, "settle.delta_tol",
          "a finite number > 0 rad");
  const double t_clear = fault_start + fault_duration;
  require(where, t_end <= kMaxSimulationTime, t_end, "t_end",
          fmt::format("a finite number <= {} s", kMaxSimulationTime));
  require(where, t_end >= t_clear + settle.window, t_end, "t_end",
          fmt::format("at least settle.window = {} s after the clearing instant {} s",
                      settle.window, t_clear));
  require(where, dt >= kMinSimulationStep && dt <= kMaxSimulationStep, dt, "dt",
          fmt::format("a finite number in [{}, {}] s", kMinSimulationStep, kMaxSimulationStep));
  const double steps = t_end / dt;
  if (steps > kMaxSimulationSteps)
    throw Error(
        fmt::format("{}: t_end / dt = {:.3g} steps exceeds the work budget of {:.0e} steps "
                    "(raise dt or shorten t_end)",
                    where, steps, kMaxSimulationSteps));
  require(where, trace_interval >= dt && trace_interval <= t_end, trace_interval, "trace_interval",
          fmt::format("a finite number in [dt, t_end] = [{}, {}] s", dt, t_end));
  require(where, t_end / trace_interval <= kMaxTraceRows, trace_interval, "trace_interval",
          fmt::format("at least t_end / {:.0e} rows = {} s", kMaxTraceRows, t_end / kMaxTraceRows));

  require(where, limiter.f_max_hz > 50.0, limiter.f_max_hz, "limiter.f_max_hz",
          "a finite number > 50 Hz");
  require(where, limiter.f_min_hz >= 0.0 && limiter.f_min_hz < 50.0, limiter.f_min_hz,
          "limiter.f_min_hz", "a finite number in [0, 50) Hz");
  const double w_reach = omega_of_hz(kMaxResetFrequencyHz);
  const double w_max = limiter.enabled ? omega_of_hz(limiter.f_max_hz) : w_reach;
  const double w_min = limiter.enabled ? omega_of_hz(limiter.f_min_hz) : -w_reach;
  const std::string target_rule =
      fmt::format("a finite number in [{:.4g}, {:.4g}] rad/s ({}, {} Hz{})", w_min, w_max,
                  50.0 + w_min / (2.0 * kPi), 50.0 + w_max / (2.0 * kPi),
                  limiter.enabled ? ": the frequency limiter" : "");
  require(where, reset.omega_cr >= w_min && reset.omega_cr <= w_max, reset.omega_cr,
          "reset.omega_cr", target_rule);
  require(where, reset.omega_after_delta >= w_min && reset.omega_after_delta <= w_max,
          reset.omega_after_delta, "reset.omega_after_delta", target_rule);

  require(where, lvrt.u_threshold > 0 && lvrt.u_threshold <= 2.0, lvrt.u_threshold,
          "lvrt.u_threshold", "a finite number in (0, 2] p.u.");
  require(where, lvrt.k_q >= 0, lvrt.k_q, "lvrt.k_q", "a finite number >= 0 p.u. per p.u. of dip");
  require(where, lvrt.i_max > 0 && lvrt.i_max <= 10.0, lvrt.i_max, "lvrt.i_max",
          "a finite number in (0, 10] p.u.");
  require(where, lvrt.id_ramp > 0, lvrt.id_ramp, "lvrt.id_ramp", "a finite number > 0 p.u./s");
  require(where, lvrt.t_measure >= kMinFilterSteps * dt, lvrt.t_measure, "lvrt.t_measure",
          fmt::format("a finite number >= {} time steps = {} s", kMinFilterSteps,
                      kMinFilterSteps * dt));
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
  double kp, ki, t_measure;
  PllLimiterOptions limiter;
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
  const PllOutput out = pll_output(pll.kp, y[1], p.ucq, pll.limiter);
  p.omega_raw = out.omega_raw;
  p.omega = out.omega;
  p.hold = out.hold;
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

// One run of simulate(), step by step: the state, the LVRT and decision flags, the settle
// window and the result being filled.
class Simulator {
 public:
  Simulator(const GflModel& model, const ResetTrigger& trigger, const SimulationOptions& o)
      : trigger_(trigger), o_(o), sep_(model.sep_delta()) {
    const Params& params = model.params();
    pll_ = {params.Kp, params.Ki, o.lvrt.t_measure, o.limiter};
    normal_ = network(model.stage(Stage::kPostFault));
    faulted_ = network(model.stage(Stage::kFault));
    id0_ = params.Ic * std::cos(params.phi_I);
    iq0_ = -params.Ic * std::sin(params.phi_I);  // voltage-supporting sign
    t_fault_ = o.fault_start;
    t_clear_ = o.fault_start + o.fault_duration;
  }

  SimulationResult run() {
    start_in_steady_state();
    while (true) {
      const bool fault_on = t_ >= t_fault_ - kEps && t_ < t_clear_ - kEps;
      Inputs in = fault_on ? faulted_ : normal_;
      const ConverterCurrent i = lvrt_current(o_.lvrt, lvrt_active_, y_[2], i_d_, iq0_);
      in.i_pll = Complex(i.i_d, -i.i_q);
      const bool cleared = t_ >= t_clear_ - kEps;
      if (cleared && !slip_reference_) slip_reference_ = sep_index(y_[0]);
      const bool deciding = cleared && !decided_ && !lvrt_active_;
      const bool reset_now = deciding && decide(in);
      const bool event =
          deciding || std::abs(t_ - t_fault_) < kEps || std::abs(t_ - t_clear_) < kEps;
      const bool last = t_ >= o_.t_end - kEps;
      observe(in, fault_on, event, reset_now, i, last);
      if (last) break;
      advance(in, i.i_d);
    }
    conclude();
    return std::move(r_);
  }

 private:
  static constexpr double kEps = 1e-9;  // s, instants closer than this are the same

  int sep_index(double delta) const {
    return static_cast<int>(std::lround((delta - sep_) / (2.0 * kPi)));
  }

  // Pre-fault steady state: the SEP, U_cq = 0 so x_I = 0; the voltage filter settled.
  void start_in_steady_state() {
    Inputs in = normal_;
    in.i_pll = Complex(id0_, -iq0_);
    y_ = State(sep_, 0.0, 0.0);
    y_[2] = std::abs(evaluate(y_, in, pll_).uc);
    r_.pre_fault_uc = y_[2];
    r_.level = trigger_.level();
    i_d_ = id0_;
  }

  // The decision (Fig. 6) at the first instant at/after clearing with LVRT inactive; fires
  // the reset (Fig. 5) when the state is outside the region. Returns whether it fired.
  bool decide(const Inputs& in) {
    decided_ = true;
    const Point p = evaluate(y_, in, pll_);
    r_.t_exit = t_;
    r_.state_at_exit = {y_[0], p.omega};
    r_.v_at_exit = trigger_.value(y_[0], p.omega);
    if (!std::isfinite(r_.v_at_exit))
      throw Error(fmt::format("simulate: V at the decision instant t = {} s is not finite", t_));
    r_.judged_unstable = trigger_.fires(y_[0], p.omega);
    if (!r_.judged_unstable || o_.reset.mode == ResetMode::kNone) return false;
    // The integrator is set to ω_target − K_p U_cq; the ω&δ reset also holds the angle so
    // that δ restarts from 0 (the grid reference, constant here).
    double target = o_.reset.omega_cr;
    if (o_.reset.mode == ResetMode::kOmegaDelta) {
      y_[0] = 0.0;
      target = o_.reset.omega_after_delta;
    }
    y_[1] = target - pll_.kp * evaluate(y_, in, pll_).ucq;
    r_.reset_fired = true;
    r_.reset_time = t_;
    r_.state_after_reset = {y_[0], evaluate(y_, in, pll_).omega};
    slip_reference_ = sep_index(y_[0]);
    r_.slips_from_reset = true;
    return true;
  }

  // The limiter flag, the settle window over the last settle.window s, and the trace row.
  void observe(const Inputs& in, bool fault_on, bool event, bool reset_now,
               const ConverterCurrent& i, bool last) {
    const Point p = evaluate(y_, in, pll_);
    if (decided_ && p.omega_raw != p.omega) r_.limiter_reached = true;
    if (t_ >= o_.t_end - o_.settle.window - kEps) {
      if (!in_window_) delta_lo_ = delta_hi_ = y_[0];
      in_window_ = true;
      delta_lo_ = std::min(delta_lo_, y_[0]);
      delta_hi_ = std::max(delta_hi_, y_[0]);
      if (std::abs(p.omega) >= o_.settle.omega_tol || delta_hi_ - delta_lo_ >= o_.settle.delta_tol)
        window_ok_ = false;
    }
    if (event || last || t_ >= next_row_ - kEps) {
      r_.trace.push_back({t_, std::abs(p.uc), y_[0], p.omega, pll_frequency_hz(p.omega), reset_now,
                          lvrt_active_, fault_on, i.i_d, i.i_q});
      while (next_row_ <= t_ + kEps) next_row_ += o_.trace_interval;
    }
  }

  // One RK4 step to the next step boundary (fault instants are boundaries), then the LVRT
  // entry/exit on the filtered voltage and the d-axis ramp.
  void advance(const Inputs& in, double id) {
    double boundary = o_.t_end;
    if (t_ < t_fault_ - kEps)
      boundary = t_fault_;
    else if (t_ < t_clear_ - kEps)
      boundary = t_clear_;
    const double h = std::min(o_.dt, boundary - t_);
    y_ = rk4(y_, h, in, pll_);
    if (!y_.allFinite())
      throw Error(fmt::format("simulate: the state became non-finite at t = {} s", t_));
    t_ = (boundary - (t_ + h) < kEps) ? boundary : t_ + h;
    i_d_ = ramp_active_current(o_.lvrt, id, id0_, h);  // drops with the limit, rises on the ramp
    const bool was = lvrt_active_;
    lvrt_active_ = lvrt_active(o_.lvrt, y_[2]);
    if (was != lvrt_active_ && !r_.trace.empty()) next_row_ = t_;  // a row at entry and exit
  }

  // The verdict: synchronised (on which SEP, after how many slips) or not, and its text.
  void conclude() {
    r_.final_state = {y_[0], r_.trace.back().omega};
    const int k_end = sep_index(y_[0]);
    r_.slips = std::abs(k_end - slip_reference_.value_or(0));
    r_.final_offset = shifted_coordinate(y_[0], sep_, 2 * kPi);
    r_.lvrt_at_end = lvrt_active_;
    r_.decided = decided_;
    r_.synchronized = window_ok_;
    const std::string since = r_.slips_from_reset ? "the reset" : "clearing";
    const std::string slipped =
        fmt::format("{} pole slip{} after {}", r_.slips, r_.slips == 1 ? "" : "s", since);
    if (r_.synchronized) {
      r_.settled_sep_k = k_end;
      const int turns = std::abs(k_end);
      r_.outcome = k_end == 0 ? "synchronised on the original SEP delta_s"
                              : fmt::format(
                                    "synchronised on delta_s {:+d}*2pi, {} pole slip{} "
                                    "from the original SEP",
                                    k_end, turns, turns == 1 ? "" : "s");
      if (k_end != 0 || r_.slips != 0) r_.outcome += fmt::format(" ({})", slipped);
      if (lvrt_active_)
        r_.outcome +=
            fmt::format(" (LVRT still active; equilibrium offset {:+.1e} rad)", r_.final_offset);
    } else if (r_.limiter_reached) {
      r_.outcome = fmt::format(
          "loss of synchronism: PLL frequency runs to the limiter, {} by t_end", slipped);
    } else if (std::abs(r_.final_state[1]) > o_.settle.omega_tol) {
      r_.outcome = fmt::format("loss of synchronism: delta keeps slipping, {} by t_end", slipped);
    } else {
      r_.outcome = "not settled by t_end (treated as not synchronised)";
    }
    if (!decided_) r_.outcome += "; no reset decision: LVRT never exited after clearing";
  }

  const ResetTrigger& trigger_;
  const SimulationOptions& o_;
  const double sep_;
  Pll pll_{};
  Inputs normal_, faulted_;
  double id0_ = 0, iq0_ = 0, t_fault_ = 0, t_clear_ = 0;

  State y_ = State::Zero();
  double t_ = 0, next_row_ = 0;
  double i_d_ = 0;  // ramp state of the active current
  bool lvrt_active_ = false, decided_ = false;
  std::optional<int> slip_reference_;  // k(δ) at clearing, replaced by k(δ) after the reset
  bool window_ok_ = true, in_window_ = false;
  double delta_lo_ = 0, delta_hi_ = 0;
  SimulationResult r_;
};

}  // namespace

SimulationResult simulate(const GflModel& model, const ResetTrigger& trigger,
                          const SimulationOptions& options) {
  options.validate("simulate");
  return Simulator(model, trigger, options).run();
}

std::string trace_csv(const std::vector<TraceRow>& trace) {
  std::string out = "t,U_c,delta,omega,f_hz,reset,lvrt,fault,i_d,i_q\n";
  for (const auto& row : trace)
    out += fmt::format("{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:d},{:d},{:d},{:.6f},{:.6f}\n", row.t,
                       row.uc, row.delta, row.omega, row.f_hz, int(row.reset), int(row.lvrt),
                       int(row.fault), row.i_d, row.i_q);
  return out;
}

}  // namespace lyapkit

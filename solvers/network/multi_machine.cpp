#include "solvers/network/multi_machine.h"

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <cmath>

#include "lib/enum_names.h"
#include "lib/error.h"
#include "lib/lyapunov_region.h"
#include "lib/units.h"
#include "solvers/gfl/converter_control.h"

namespace lyapkit {

namespace {

constexpr EnumNames<NetworkTrigger, 2> kTriggerNames{
    {{NetworkTrigger::kDelay, "delay"}, {NetworkTrigger::kLyapunov, "lyapunov"}}};

}  // namespace

const char* network_trigger_name(NetworkTrigger trigger) {
  return enum_name(kTriggerNames, trigger);
}

NetworkTrigger parse_network_trigger(const std::string& text) {
  return parse_enum(kTriggerNames, text, "network: trigger");
}

void MultiMachineOptions::validate(const char* where) const {
  auto need = [where](bool ok, const std::string& what) {
    if (!ok) throw Error(fmt::format("{}: {}", where, what));
  };
  need(fault.start >= 0 && std::isfinite(fault.start),
       fmt::format("fault.start must be >= 0 s, got {}", fault.start));
  need(fault.duration > 0 && fault.duration <= 10,
       fmt::format("fault.duration must be in (0, 10] s, got {}", fault.duration));
  need(fault.rf_ohm > 0 && std::isfinite(fault.rf_ohm),
       fmt::format("fault.rf_ohm must be > 0 ohm, got {}", fault.rf_ohm));
  need(reset.delay >= 0 && reset.delay <= 10,
       fmt::format("reset.delay must be in [0, 10] s, got {}", reset.delay));
  need(std::isfinite(reset.omega_target) && std::abs(reset.omega_target) < 2 * kPi * 50,
       fmt::format("reset.omega_target must be a finite rad/s within ±100π, got {}",
                   reset.omega_target));
  need(std::isfinite(reset.delta_target),
       fmt::format("reset.delta_target must be finite rad, got {}", reset.delta_target));
  need(t_end > fault.start + fault.duration + reset.delay && t_end <= 600,
       fmt::format("t_end must be after the reset instant {:g} s and <= 600 s, got {}",
                   fault.start + fault.duration + reset.delay, t_end));
  need(dt > 0 && dt <= 1e-3, fmt::format("dt must be in (0, 1e-3] s, got {}", dt));
  need(trace_interval >= dt && trace_interval <= 1,
       fmt::format("trace_interval must be in [dt, 1] s, got {}", trace_interval));
  need(deviation_delay >= 0 && std::isfinite(deviation_delay),
       fmt::format("deviation_delay must be >= 0 s, got {}", deviation_delay));
  need(settle.window > 0 && settle.window < t_end - fault.start - fault.duration,
       fmt::format("settle.window must be in (0, t_end - clearing) s, got {}", settle.window));
  need(settle.angle_band > 0 && settle.omega_tol > 0,
       "settle.angle_band (rad) and settle.omega_tol (rad/s) must be > 0");
}

namespace {

using State = std::vector<double>;

// What one stage holds fixed: the factorised network and the converter current reference.
struct NetworkStage {
  const Eigen::SparseLU<Eigen::SparseMatrix<Complex>>* lu = nullptr;
  ConverterCurrent current;
};

// The state layout: (δ_g, Δω_g, P_m,g) per machine, then (δ_c, x_I, U_m) of the converter.
class Dynamics {
 public:
  Dynamics(const NetworkStudy& study, const ConverterOptions& converter)
      : s_(study), c_(converter), base_(3 * study.machines.size()) {}

  size_t size() const { return base_ + 3; }
  size_t pll() const { return base_; }

  State initial() const {
    State y(size());
    for (size_t k = 0; k < s_.machines.size(); ++k)
      y[3 * k] = s_.machines[k].delta0, y[3 * k + 1] = 0, y[3 * k + 2] = s_.machines[k].pm0;
    y[base_] = s_.converter.delta0;
    y[base_ + 1] = 0;
    y[base_ + 2] = std::abs(s_.load_flow.v[s_.converter.node]);
    return y;
  }

  Complex emf(const State& y, size_t k) const { return std::polar(s_.machines[k].emf, y[3 * k]); }

  // The converter's injected current in the grid frame, p.u. on the base MVA.
  Complex converter_current(const State& y, const ConverterCurrent& i) const {
    return Complex(i.i_d, -i.i_q) * std::polar(s_.converter.scale, y[base_]);
  }

  // Node voltages: one solve of Y U = I with the machines' Norton currents and the converter's.
  Eigen::VectorXcd voltages(const State& y, const NetworkStage& stage) const {
    Eigen::VectorXcd injection = Eigen::VectorXcd::Zero(s_.grid.nodes.size());
    for (size_t k = 0; k < s_.machines.size(); ++k)
      injection[s_.machines[k].node] += emf(y, k) / Complex(0, s_.machines[k].xd);
    injection[s_.converter.node] += converter_current(y, stage.current);
    return stage.lu->solve(injection);
  }

  double ucq(const State& y, const Eigen::VectorXcd& u) const {
    return (u[s_.converter.node] * std::polar(1.0, -y[base_])).imag();
  }

  void derivative(const State& y, State& dydt, const NetworkStage& stage) const {
    const Eigen::VectorXcd u = voltages(y, stage);
    for (size_t k = 0; k < s_.machines.size(); ++k) {
      const Machine& m = s_.machines[k];
      const Complex e = emf(y, k);
      const double pe = (e * std::conj((e - u[m.node]) / Complex(0, m.xd))).real();
      dydt[3 * k] = y[3 * k + 1];
      dydt[3 * k + 1] = kOmega0 / m.two_h * (y[3 * k + 2] - pe);  // swing equation
      dydt[3 * k + 2] = (m.pm0 - m.droop_gain * y[3 * k + 1] / kOmega0 - y[3 * k + 2]) / m.lag;
    }
    const double q = ucq(y, u);
    const PllOutput p = pll_output(c_.kp, y[base_ + 1], q, c_.limiter);
    dydt[base_] = p.omega;
    dydt[base_ + 1] = p.hold ? 0.0 : c_.ki * q;
    dydt[base_ + 2] = (std::abs(u[s_.converter.node]) - y[base_ + 2]) / c_.lvrt.t_measure;
  }

  // Centre of inertia angle and speed deviation.
  std::pair<double, double> coi(const State& y) const {
    double h = 0, d = 0, w = 0;
    for (size_t k = 0; k < s_.machines.size(); ++k) {
      h += s_.machines[k].two_h;
      d += s_.machines[k].two_h * y[3 * k];
      w += s_.machines[k].two_h * y[3 * k + 1];
    }
    return {d / h, w / h};
  }

 private:
  const NetworkStudy& s_;
  const ConverterOptions& c_;
  size_t base_;
};

int fault_node(const NetworkStudy& study, int bus) {
  for (const Machine& m : study.machines)
    if (m.internal_id == bus)
      throw Error(fmt::format(
          "network: fault bus {} is the internal EMF node of the generator at bus {}; a fault "
          "must be at a network bus",
          bus, study.grid.nodes[m.node].id));
  const int node = study.grid.index(bus);
  if (node < 0)
    throw Error(fmt::format("network: fault bus {} is not a bus of {}", bus, study.grid.source));
  return node;
}

double wrap(double angle) { return std::remainder(angle, 2.0 * kPi); }

}  // namespace

MultiMachineResult simulate_multi_machine(const NetworkStudy& study, const MultiMachineOptions& o,
                                          const TriggerRule& rule) {
  o.validate("network");
  const ConverterOptions& converter = study.options.converter;
  const double w_max = 2.0 * kPi * (converter.limiter.f_max_hz - 50.0);
  const double w_min = 2.0 * kPi * (converter.limiter.f_min_hz - 50.0);
  if (o.reset.omega_target < w_min || o.reset.omega_target > w_max)
    throw Error(
        fmt::format("network: reset.omega_target {} rad/s is outside the PLL limiter "
                    "[{:.4g}, {:.4g}] rad/s",
                    o.reset.omega_target, w_min, w_max));
  if (converter.lvrt.t_measure < 10 * o.dt)
    throw Error(fmt::format("network: dt must be <= converter.lvrt.t_measure / 10 = {} s, got {}",
                            converter.lvrt.t_measure / 10, o.dt));
  if (o.reset.trigger == NetworkTrigger::kLyapunov && !rule)
    throw Error("network: the lyapunov trigger needs a trigger rule");
  const int fault = fault_node(study, o.fault.bus);
  const double kv = study.grid.nodes[fault].base_kv;
  if (!(kv > 0))
    throw Error(
        fmt::format("network: fault bus {} has no BASE_KV in {}, so R_f in ohm has no "
                    "per-unit value",
                    o.fault.bus, study.grid.source));
  const double rf = o.fault.rf_ohm * study.grid.base_mva / (kv * kv);

  Eigen::SparseLU<Eigen::SparseMatrix<Complex>> normal_lu, fault_lu;
  normal_lu.compute(dynamic_admittance(study));
  fault_lu.compute(dynamic_admittance(study, fault, 1.0 / rf));
  if (normal_lu.info() != Eigen::Success || fault_lu.info() != Eigen::Success)
    throw Error(
        "network: the network admittance matrix is singular (an island without a machine?)");

  Dynamics dyn(study, converter);
  const ConverterPoint& cp = study.converter;
  State y = dyn.initial();
  const double rel_0 = y[dyn.pll()] - dyn.coi(y).first;
  const double t_fault = o.fault.start, t_clear = t_fault + o.fault.duration;
  const double t_reset = t_clear + o.reset.delay;
  const double u0 = std::abs(study.load_flow.v[cp.node]), p0 = cp.s0.real();
  const double eps = 1e-9;

  MultiMachineResult r;
  r.pre_fault_delta = cp.delta0;
  double i_d = cp.i_d0;
  bool lvrt = lvrt_active(converter.lvrt, y[dyn.pll() + 2]);
  std::vector<Complex> emf_at_clearing;
  boost::numeric::odeint::runge_kutta4<State> stepper;
  double t = 0, next_row = 0;
  double rel_lo = 0, rel_hi = 0, worst_omega = 0, worst_machine = 0;
  bool in_window = false, reset_done = false;

  while (true) {
    const bool fault_on = t >= t_fault - eps && t < t_clear - eps;
    NetworkStage stage{fault_on ? &fault_lu : &normal_lu,
                       lvrt_current(converter.lvrt, lvrt, y[dyn.pll() + 2], i_d, cp.i_q0)};
    bool event = std::abs(t - t_fault) < eps || std::abs(t - t_clear) < eps;
    if (emf_at_clearing.empty() && t >= t_clear - eps)
      for (size_t k = 0; k < study.machines.size(); ++k) emf_at_clearing.push_back(dyn.emf(y, k));

    bool reset_now = false;
    if (!reset_done && t >= t_reset - eps) {
      reset_done = true;
      event = true;
      const PllOutput p = pll_output(converter.kp, y[dyn.pll() + 1],
                                     dyn.ucq(y, dyn.voltages(y, stage)), converter.limiter);
      bool fire = o.reset.mode != ResetMode::kNone;
      if (o.reset.trigger == NetworkTrigger::kLyapunov) {
        r.decision = rule(emf_at_clearing, y[dyn.pll()], p.omega);
        fire = fire && r.decision->fire;
      }
      if (fire) {
        // Fig. 5: the integrator is set to ω_target − K_p U_cq; the ω&δ reset first holds
        // the angle at delta_target.
        if (o.reset.mode == ResetMode::kOmegaDelta) y[dyn.pll()] = o.reset.delta_target;
        y[dyn.pll() + 1] = o.reset.omega_target - converter.kp * dyn.ucq(y, dyn.voltages(y, stage));
        r.reset_time = t;
        reset_now = true;
      }
    }

    const Eigen::VectorXcd u = dyn.voltages(y, stage);
    const Complex uc = u[cp.node];
    const Complex s = uc * std::conj(dyn.converter_current(y, stage.current));
    const PllOutput p =
        pll_output(converter.kp, y[dyn.pll() + 1], dyn.ucq(y, u), converter.limiter);
    const auto [delta_coi, omega_coi] = dyn.coi(y);
    if (t >= t_clear + o.deviation_delay - eps) {
      r.max_voltage_deviation = std::max(r.max_voltage_deviation, std::abs(std::abs(uc) - u0));
      r.max_power_deviation = std::max(r.max_power_deviation, std::abs(s.real() - p0));
    }
    if (t >= t_clear - eps && p.omega != p.omega_raw) r.limiter_reached = true;
    if (t >= o.t_end - o.settle.window - eps) {
      const double rel = y[dyn.pll()] - delta_coi;
      if (!in_window) rel_lo = rel_hi = rel;
      in_window = true;
      rel_lo = std::min(rel_lo, rel);
      rel_hi = std::max(rel_hi, rel);
      worst_omega = std::max(worst_omega, std::abs(p.omega - omega_coi));
      for (size_t k = 0; k < study.machines.size(); ++k)
        worst_machine = std::max(worst_machine, std::abs(y[3 * k] - delta_coi));
    }
    const bool last = t >= o.t_end - eps;
    if (event || reset_now || last || t >= next_row - eps) {
      r.trace.push_back({t, std::abs(uc), s.real(), s.imag(), y[dyn.pll()], p.omega,
                         pll_frequency_hz(p.omega), omega_coi, delta_coi, stage.current.i_d,
                         stage.current.i_q, fault_on, lvrt, reset_now});
      while (next_row <= t + eps) next_row += o.trace_interval;
    }
    if (last) break;

    double boundary = o.t_end;
    for (double instant : {t_fault, t_clear, t_reset})
      if (t < instant - eps) boundary = std::min(boundary, instant);
    const double h = std::min(o.dt, boundary - t);
    stepper.do_step([&](const State& x, State& dxdt, double) { dyn.derivative(x, dxdt, stage); }, y,
                    t, h);
    for (double v : y)
      if (!std::isfinite(v))
        throw Error(fmt::format("network: the state became non-finite at t = {} s", t));
    t = (boundary - (t + h) < eps) ? boundary : t + h;
    i_d = ramp_active_current(converter.lvrt, stage.current.i_d, cp.i_d0, h);
    const bool was = lvrt;
    lvrt = lvrt_active(converter.lvrt, y[dyn.pll() + 2]);
    if (was != lvrt) next_row = t;  // a row at LVRT entry and exit
  }

  r.final_delta = wrap(y[dyn.pll()]);
  r.machines_synchronized = worst_machine < kPi;
  r.slips = static_cast<int>(std::lround((y[dyn.pll()] - dyn.coi(y).first - rel_0) / (2 * kPi)));
  const double band = rel_hi - rel_lo;
  const bool settled =
      r.machines_synchronized && band < o.settle.angle_band && worst_omega < o.settle.omega_tol;
  r.synchronized = settled && r.slips == 0;
  if (settled && r.slips != 0)
    r.outcome = fmt::format(
        "loss of synchronism: the PLL slipped {:+d} pole(s), then "
        "resynchronised",
        r.slips);
  else if (r.synchronized)
    r.outcome = fmt::format(
        "synchronised (PLL angle to the machines' centre of inertia varies "
        "{:.3f} rad over the last {:g} s)",
        band, o.settle.window);
  else if (!r.machines_synchronized)
    r.outcome = "loss of synchronism between the synchronous machines";
  else if (r.limiter_reached)
    r.outcome = fmt::format(
        "loss of synchronism: the PLL frequency reached the limiter ({:.2f} "
        "rad of slip over the last {:g} s)",
        band, o.settle.window);
  else
    r.outcome = fmt::format(
        "loss of synchronism: the PLL angle slips {:.2f} rad over the last "
        "{:g} s",
        band, o.settle.window);
  return r;
}

std::string network_trace_csv(const std::vector<NetworkTraceRow>& trace) {
  std::string out = "t,U,P,Q,delta,omega,f_hz,omega_coi,delta_coi,i_d,i_q,fault,lvrt,reset\n";
  for (const NetworkTraceRow& row : trace)
    out += fmt::format(
        "{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},"
        "{:.6f},{:d},{:d},{:d}\n",
        row.t, row.u, row.p, row.q, row.delta, row.omega, row.f_hz, row.omega_coi, row.delta_coi,
        row.i_d, row.i_q, int(row.fault), int(row.lvrt), int(row.reset));
  return out;
}

}  // namespace lyapkit

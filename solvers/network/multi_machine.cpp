#include "solvers/network/multi_machine.h"

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <cmath>
#include <limits>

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
using NetworkLu = Eigen::SparseLU<Eigen::SparseMatrix<Complex>>;

constexpr double kEps = 1e-9;  // s: instants this close are one
constexpr double kInf = std::numeric_limits<double>::infinity();

// What one stage holds fixed: the factorised network and the converter current reference.
struct NetworkStage {
  const NetworkLu* lu = nullptr;
  ConverterCurrent current;
};

// The state layout: (δ_g, Δω_g, P_m,g) per machine, then (δ_c, x_I, U_m) of the converter.
class Dynamics {
 public:
  Dynamics(const NetworkStudy& study, const ConverterOptions& converter)
      : s_(study), c_(converter), base_(3 * study.machines.size()) {}

  size_t size() const { return base_ + 3; }
  size_t machines() const { return s_.machines.size(); }
  size_t pll() const { return base_; }
  double kp() const { return c_.kp; }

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

  // The PLL's output at the state, with U_cq from the node voltages `u`.
  PllOutput pll_of(const State& y, const Eigen::VectorXcd& u) const {
    return pll_output(c_.kp, y[base_ + 1], ucq(y, u), c_.limiter);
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

// The options' checks that need the study's converter: the ω target within the PLL limiter,
// a step resolving the voltage measurement, a rule for the Lyapunov trigger.
void check_against_converter(const ConverterOptions& converter, const MultiMachineOptions& o,
                             const TriggerRule& rule) {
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
}

// The network factorised without and with the fault shunt R_f (ohm on the bus's BASE_KV).
struct Networks {
  NetworkLu normal, fault;

  Networks(const NetworkStudy& study, const NetworkFaultOptions& f) {
    const int node = fault_node(study, f.bus);
    const double kv = study.grid.nodes[node].base_kv;
    if (!(kv > 0))
      throw Error(
          fmt::format("network: fault bus {} has no BASE_KV in {}, so R_f in ohm has no "
                      "per-unit value",
                      f.bus, study.grid.source));
    const double rf = f.rf_ohm * study.grid.base_mva / (kv * kv);
    normal.compute(dynamic_admittance(study));
    fault.compute(dynamic_admittance(study, node, 1.0 / rf));
    if (normal.info() != Eigen::Success || fault.info() != Eigen::Success)
      throw Error(
          "network: the network admittance matrix is singular (an island without a machine?)");
  }
};

// At the reset instant: the Lyapunov trigger's decision (for that trigger), then the reset if it
// fires (Fig. 5: the integrator is set to ω_target − K_p U_cq; the ω&δ reset first holds the
// angle at delta_target). Whether it fired.
bool reset_pll(const NetworkResetOptions& reset, const TriggerRule& rule,
               const std::vector<Complex>& emf_at_clearing, const Dynamics& dyn,
               const NetworkStage& stage, State& y, MultiMachineResult& r) {
  bool fire = reset.mode != ResetMode::kNone;
  if (reset.trigger == NetworkTrigger::kLyapunov) {
    r.decision = rule(emf_at_clearing, y[dyn.pll()], dyn.pll_of(y, dyn.voltages(y, stage)).omega);
    fire = fire && r.decision->fire;
  }
  if (!fire) return false;
  if (reset.mode == ResetMode::kOmegaDelta) y[dyn.pll()] = reset.delta_target;
  y[dyn.pll() + 1] = reset.omega_target - dyn.kp() * dyn.ucq(y, dyn.voltages(y, stage));
  return true;
}

// The result's measures, observed at every step: the deviations after clearing, the limiter,
// and over the settling window the range of δ_c − δ_COI, the worst |ω_c − ω_COI| and the worst
// machine angle to the centre of inertia; then the outcome (NetworkSettleOptions).
class Measures {
 public:
  Measures(const MultiMachineOptions& o, const Dynamics& dyn, const State& y0, double u0, double p0)
      : o_(o), dyn_(dyn), rel_0_(y0[dyn.pll()] - dyn.coi(y0).first), u0_(u0), p0_(p0) {}

  void observe(double t, const State& y, Complex uc, Complex s, const PllOutput& p,
               std::pair<double, double> coi, MultiMachineResult& r) {
    const double t_clear = o_.fault.start + o_.fault.duration;
    const auto [delta_coi, omega_coi] = coi;
    if (t >= t_clear + o_.deviation_delay - kEps) {
      r.max_voltage_deviation = std::max(r.max_voltage_deviation, std::abs(std::abs(uc) - u0_));
      r.max_power_deviation = std::max(r.max_power_deviation, std::abs(s.real() - p0_));
    }
    if (t >= t_clear - kEps && p.omega != p.omega_raw) r.limiter_reached = true;
    if (t < o_.t_end - o_.settle.window - kEps) return;
    const double rel = y[dyn_.pll()] - delta_coi;
    rel_lo_ = std::min(rel_lo_, rel);
    rel_hi_ = std::max(rel_hi_, rel);
    worst_omega_ = std::max(worst_omega_, std::abs(p.omega - omega_coi));
    for (size_t k = 0; k < dyn_.machines(); ++k)
      worst_machine_ = std::max(worst_machine_, std::abs(y[3 * k] - delta_coi));
  }

  // The final angle, slips, synchronisation and outcome from the state at t_end.
  void conclude(const State& y, MultiMachineResult& r) const {
    r.final_delta = std::remainder(y[dyn_.pll()], 2.0 * kPi);
    r.machines_synchronized = worst_machine_ < kPi;
    r.slips =
        static_cast<int>(std::lround((y[dyn_.pll()] - dyn_.coi(y).first - rel_0_) / (2 * kPi)));
    const double band = rel_hi_ - rel_lo_, window = o_.settle.window;
    const bool settled = r.machines_synchronized && band < o_.settle.angle_band &&
                         worst_omega_ < o_.settle.omega_tol;
    r.synchronized = settled && r.slips == 0;
    if (settled && r.slips != 0)
      r.outcome = fmt::format(
          "loss of synchronism: the PLL slipped {:+d} pole(s), then resynchronised", r.slips);
    else if (r.synchronized)
      r.outcome = fmt::format(
          "synchronised (PLL angle to the machines' centre of inertia varies {:.3f} rad over the "
          "last {:g} s)",
          band, window);
    else if (!r.machines_synchronized)
      r.outcome = "loss of synchronism between the synchronous machines";
    else if (r.limiter_reached)
      r.outcome = fmt::format(
          "loss of synchronism: the PLL frequency reached the limiter ({:.2f} rad of slip over "
          "the last {:g} s)",
          band, window);
    else
      r.outcome = fmt::format(
          "loss of synchronism: the PLL angle slips {:.2f} rad over the last {:g} s", band, window);
  }

 private:
  const MultiMachineOptions& o_;
  const Dynamics& dyn_;
  double rel_0_, u0_, p0_;  // δ_c − δ_COI, |U| and P at the operating point
  // The window always holds the last step: validate() keeps it shorter than the run after clearing.
  double rel_lo_ = kInf, rel_hi_ = -kInf, worst_omega_ = 0, worst_machine_ = 0;
};

}  // namespace

MultiMachineResult simulate_multi_machine(const NetworkStudy& study, const MultiMachineOptions& o,
                                          const TriggerRule& rule) {
  o.validate("network");
  const ConverterOptions& converter = study.options.converter;
  check_against_converter(converter, o, rule);
  const Networks networks(study, o.fault);
  const Dynamics dyn(study, converter);
  const ConverterPoint& cp = study.converter;
  State y = dyn.initial();
  Measures measures(o, dyn, y, std::abs(study.load_flow.v[cp.node]), cp.s0.real());
  const double t_fault = o.fault.start, t_clear = t_fault + o.fault.duration;
  const double t_reset = t_clear + o.reset.delay;

  MultiMachineResult r;
  r.pre_fault_delta = cp.delta0;
  double i_d = cp.i_d0;
  bool lvrt = lvrt_active(converter.lvrt, y[dyn.pll() + 2]);
  std::vector<Complex> emf_at_clearing;
  boost::numeric::odeint::runge_kutta4<State> stepper;
  double t = 0, next_row = 0;
  bool reset_done = false;
  while (true) {
    const bool fault_on = t >= t_fault - kEps && t < t_clear - kEps;
    const NetworkStage stage{fault_on ? &networks.fault : &networks.normal,
                             lvrt_current(converter.lvrt, lvrt, y[dyn.pll() + 2], i_d, cp.i_q0)};
    bool event = std::abs(t - t_fault) < kEps || std::abs(t - t_clear) < kEps;
    if (emf_at_clearing.empty() && t >= t_clear - kEps)
      for (size_t k = 0; k < dyn.machines(); ++k) emf_at_clearing.push_back(dyn.emf(y, k));
    bool reset_now = false;
    if (!reset_done && t >= t_reset - kEps) {
      reset_done = event = true;
      reset_now = reset_pll(o.reset, rule, emf_at_clearing, dyn, stage, y, r);
      if (reset_now) r.reset_time = t;
    }

    const Eigen::VectorXcd u = dyn.voltages(y, stage);
    const Complex uc = u[cp.node];
    const Complex s = uc * std::conj(dyn.converter_current(y, stage.current));
    const PllOutput p = dyn.pll_of(y, u);
    const auto [delta_coi, omega_coi] = dyn.coi(y);
    measures.observe(t, y, uc, s, p, {delta_coi, omega_coi}, r);
    const bool last = t >= o.t_end - kEps;
    if (event || reset_now || last || t >= next_row - kEps) {
      r.trace.push_back({t, std::abs(uc), s.real(), s.imag(), y[dyn.pll()], p.omega,
                         pll_frequency_hz(p.omega), omega_coi, delta_coi, stage.current.i_d,
                         stage.current.i_q, fault_on, lvrt, reset_now});
      while (next_row <= t + kEps) next_row += o.trace_interval;
    }
    if (last) break;

    double boundary = o.t_end;
    for (double instant : {t_fault, t_clear, t_reset})
      if (t < instant - kEps) boundary = std::min(boundary, instant);
    const double h = std::min(o.dt, boundary - t);
    stepper.do_step([&](const State& x, State& dxdt, double) { dyn.derivative(x, dxdt, stage); }, y,
                    t, h);
    for (double v : y)
      if (!std::isfinite(v))
        throw Error(fmt::format("network: the state became non-finite at t = {} s", t));
    t = (boundary - (t + h) < kEps) ? boundary : t + h;
    i_d = ramp_active_current(converter.lvrt, stage.current.i_d, cp.i_d0, h);
    const bool was = lvrt;
    lvrt = lvrt_active(converter.lvrt, y[dyn.pll() + 2]);
    if (was != lvrt) next_row = t;  // a row at LVRT entry and exit
  }
  measures.conclude(y, r);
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

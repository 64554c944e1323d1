#include "solvers/gfl/converter_control.h"

#include <algorithm>
#include <cmath>

#include "lib/units.h"

namespace lyapkit {

PllOutput pll_output(double kp, double x_i, double ucq, const PllLimiterOptions& limiter) {
  PllOutput p;
  p.omega_raw = kp * ucq + x_i;
  p.omega = p.omega_raw;
  if (!limiter.enabled) return p;
  const double omega_max = 2.0 * kPi * (limiter.f_max_hz - 50.0);
  const double omega_min = 2.0 * kPi * (limiter.f_min_hz - 50.0);
  p.omega = std::clamp(p.omega_raw, omega_min, omega_max);
  p.hold = (p.omega_raw > omega_max && ucq > 0) || (p.omega_raw < omega_min && ucq < 0);
  return p;
}

ConverterCurrent lvrt_current(const LvrtOptions& lvrt, bool active, double u_measured,
                              double i_d_available, double i_q0) {
  if (!lvrt.enabled || !active) return {i_d_available, i_q0};
  ConverterCurrent c;
  c.i_q = std::clamp(lvrt.k_q * (lvrt.u_threshold - u_measured) + i_q0, -lvrt.i_max, lvrt.i_max);
  c.i_d =
      std::min(i_d_available, std::sqrt(std::max(0.0, lvrt.i_max * lvrt.i_max - c.i_q * c.i_q)));
  return c;
}

double ramp_active_current(const LvrtOptions& lvrt, double drawn, double i_d0, double h) {
  if (!lvrt.enabled) return i_d0;
  return std::min(i_d0, drawn + lvrt.id_ramp * h);
}

bool lvrt_active(const LvrtOptions& lvrt, double u_measured) {
  return lvrt.enabled && u_measured < lvrt.u_threshold;
}

}  // namespace lyapkit

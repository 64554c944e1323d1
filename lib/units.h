// Per-unit bases of the paper's Table VI (SPEC §1).
#pragma once

#include <cmath>

namespace lyapkit {

inline constexpr double kBasePowerMVA = 100.0;
inline constexpr double kBaseVoltageKV = 230.0;
inline constexpr double kBaseImpedanceOhm = kBaseVoltageKV * kBaseVoltageKV / kBasePowerMVA;  // 529
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kOmega0 = 100.0 * kPi;  // rad/s, 50 Hz grid

// Ohms to per unit on Z_base = U_b^2 / S_b.
inline constexpr double ohm_to_pu(double ohm) { return ohm / kBaseImpedanceOhm; }

// PLL angular-frequency deviation (rad/s) to the PLL frequency in Hz.
inline double pll_frequency_hz(double omega) { return (kOmega0 + omega) / (2.0 * kPi); }

}  // namespace lyapkit

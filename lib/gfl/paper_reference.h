// Reference numbers quoted by the paper (Tables II–IV), for side-by-side reports and tests.
// Valid for Table VI parameters (X_c = 0.36 p.u.) only.
#pragma once

#include <array>
#include <optional>

#include "lib/gfl/params.h"

namespace lyapkit::paper {

inline constexpr std::array<double, 4> kFaultResistancesOhm = {3.0, 1.0, 0.5, 0.1};
inline constexpr std::array<double, 4> kRealCct = {0.2319, 0.2235, 0.2218, 0.2203};  // s, Table II
inline constexpr std::array<double, 4> kRayCct = {0.2432, 0.2354, 0.2338, 0.2325};   // s, Table II
inline constexpr std::array<double, 4> kTrapezoidCct = {0.3742, 0.3703, 0.3692,
                                                        0.3688};  // s, Table II
inline constexpr std::array<double, 4> kZubovCct = {0.2303, 0.2221, 0.2200,
                                                    0.2186};                         // s, Table III
inline constexpr std::array<double, 4> kAtrmCct = {0.2132, 0.2044, 0.2024, 0.2007};  // s, Table IV

// Whether params equal Table VI except R_f (the tables' setting).
bool is_table_vi(const Params& params);
// The paper's SCR label (2.8405, 2.1195, 1.4054) when params are Table VI with X_c = 0.24,
// 0.36 or 0.6 (PLL gains and R_f aside); empty otherwise. Reported beside lyapkit's scr(),
// never instead of it.
std::optional<double> scr_label(const Params& params);
// Index of rf_ohm in kFaultResistancesOhm, or -1.
int fault_index(double rf_ohm);

}  // namespace lyapkit::paper

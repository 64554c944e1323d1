// The network seen from the converter bus as one source behind one impedance, and the
// single-machine model of SPEC §1 (paper eq. (1)-(3)) that has exactly that equivalent: how the
// multi-machine study borrows the single-machine Zubov region for its reset trigger.
#pragma once

#include <vector>

#include "lib/gfl/params.h"
#include "solvers/network/study.h"

namespace lyapkit {

struct TheveninEquivalent {
  Complex u_th;  // open-circuit voltage at the converter bus (converter current 0), p.u.
  Complex z_th;  // driving-point impedance there, p.u. on the base MVA
};

// The post-fault network (impedance loads, machines' x'd) with the machines' EMFs `emf`
// (p.u., synchronous frame), seen from the converter bus.
TheveninEquivalent thevenin_equivalent(const NetworkStudy& study, const std::vector<Complex>& emf);

// SPEC §1's model has U_c = Z_eq1 U_g + Z_eq2 I_c with δ measured from U_g. It reproduces the
// equivalent exactly with Z_g = Z_th/2, Z_l = 100 Z_th (then Z_eq1 = 100/100.5, θ1 = 0),
// Z_c = Z_th − Z_g∥Z_l (so Z_eq2 = Z_th) and U_g = |U_th|/Z_eq1; only U_th and Z_th enter
// eq. (2)-(3), so the split is immaterial. The converter keeps its current (I_c scaled to the
// base MVA, φ_I) and PLL gains. δ_single = δ_c − angle_offset, with angle_offset = arg U_th.
struct SingleMachineEquivalent {
  Params params;
  double angle_offset = 0;  // rad
};
SingleMachineEquivalent single_machine_equivalent(const TheveninEquivalent& th,
                                                  const NetworkStudy& study);

}  // namespace lyapkit

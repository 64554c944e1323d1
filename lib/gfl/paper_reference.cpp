#include "lib/gfl/paper_reference.h"

namespace lyapkit::paper {

bool is_table_vi(const Params& p) {
  Params d;
  return p.Rc == d.Rc && p.Xc == d.Xc && p.Rg == d.Rg && p.Xg == d.Xg && p.Rl == d.Rl &&
         p.Xl == d.Xl && p.Ug == d.Ug && p.Ki == d.Ki && p.Kp == d.Kp && p.Ic == d.Ic &&
         p.phi_I == d.phi_I;
}

std::optional<double> scr_label(const Params& p) {
  Params network = p;
  network.Xc = Params().Xc;
  network.Ki = Params().Ki;
  network.Kp = Params().Kp;
  if (!is_table_vi(network)) return std::nullopt;
  if (p.Xc == 0.24) return 2.8405;
  if (p.Xc == 0.36) return 2.1195;
  if (p.Xc == 0.6) return 1.4054;
  return std::nullopt;
}

int fault_index(double rf_ohm) {
  for (size_t k = 0; k < kFaultResistancesOhm.size(); ++k)
    if (kFaultResistancesOhm[k] == rf_ohm) return static_cast<int>(k);
  return -1;
}

}  // namespace lyapkit::paper

#include "solvers/network/thevenin.h"

#include <Eigen/SparseLU>

#include "lib/error.h"

namespace lyapkit {

TheveninEquivalent thevenin_equivalent(const NetworkStudy& study, const std::vector<Complex>& emf) {
  LYAPKIT_ASSERT(emf.size() == study.machines.size());
  Eigen::SparseLU<Eigen::SparseMatrix<Complex>> lu;
  lu.compute(dynamic_admittance(study));
  if (lu.info() != Eigen::Success)
    throw Error("network: the network admittance matrix is singular");
  const int n = static_cast<int>(study.grid.nodes.size()), c = study.converter.node;
  Eigen::VectorXcd sources = Eigen::VectorXcd::Zero(n), unit = Eigen::VectorXcd::Zero(n);
  for (size_t k = 0; k < emf.size(); ++k)
    sources[study.machines[k].node] += emf[k] / Complex(0, study.machines[k].xd);
  unit[c] = 1.0;
  return {Eigen::VectorXcd(lu.solve(sources))[c], Eigen::VectorXcd(lu.solve(unit))[c]};
}

SingleMachineEquivalent single_machine_equivalent(const TheveninEquivalent& th,
                                                  const NetworkStudy& study) {
  const ConverterOptions& converter = study.options.converter;
  constexpr double kGridShare = 0.5, kLoadRatio = 100.0;  // Z_g = Z_th/2, Z_l = 100 Z_th
  const Complex zg = kGridShare * th.z_th, zl = kLoadRatio * th.z_th;
  const Complex zc = th.z_th - zg * zl / (zg + zl);
  const double zeq1 = kLoadRatio / (kGridShare + kLoadRatio);
  SingleMachineEquivalent e;
  Params& p = e.params;
  p.Rg = zg.real(), p.Xg = zg.imag();
  p.Rl = zl.real(), p.Xl = zl.imag();
  p.Rc = zc.real(), p.Xc = zc.imag();
  p.Ug = std::abs(th.u_th) / zeq1;
  p.Ki = converter.ki;
  p.Kp = converter.kp;
  p.Ic = study.converter.i_c * study.converter.scale;
  p.phi_I = study.converter.phi_i;
  e.angle_offset = std::arg(th.u_th);
  return e;
}

}  // namespace lyapkit

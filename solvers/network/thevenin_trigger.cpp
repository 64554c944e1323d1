#include "solvers/network/thevenin_trigger.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/gfl/model.h"
#include "solvers/gfl/reset_trigger.h"
#include "solvers/network/thevenin.h"

namespace lyapkit {

TriggerRule make_thevenin_zubov_rule(const NetworkStudy& study, const ZubovLyapunovOptions& zubov) {
  zubov.validate("network: zubov");
  if (!zubov.phi.empty() && !phi_positive_definite(zubov.phi, 2))
    throw Error(
        fmt::format("network: zubov.phi must be positive definite, three numbers q0,q1,q2, got {}",
                    fmt::join(zubov.phi, ",")));
  return [&study, zubov](const std::vector<Complex>& emf, double delta_c, double omega_c) {
    const TheveninEquivalent th = thevenin_equivalent(study, emf);
    const SingleMachineEquivalent sm = single_machine_equivalent(th, study);
    TriggerDecision d;
    if (!make_stage(sm.params, Stage::kPostFault).has_equilibrium()) {
      d.message = fmt::format(
          "the Thevenin equivalent (U_th = {:.4f} p.u., Z_th = {:.4f}{:+.4f}j p.u.) has no "
          "equilibrium: reset",
          std::abs(th.u_th), th.z_th.real(), th.z_th.imag());
      return d;
    }
    const FaultScenario scenario = gfl_scenario(GflModel(sm.params));
    const ResetTrigger trigger =
        make_reset_trigger(scenario, build_zubov_lyapunov(scenario, zubov, "network"));
    const double delta = delta_c - sm.angle_offset;
    d.value = trigger.value(delta, omega_c);
    d.level = trigger.level();
    d.fire = trigger.fires(delta, omega_c);
    d.message = fmt::format(
        "Thevenin U_th = {:.4f} p.u., Z_th = {:.4f}{:+.4f}j p.u.; state ({:.4f} rad, {:.4f} "
        "rad/s) from U_th; V = {:.4g}, {} ({}, Zubov M = {})",
        std::abs(th.u_th), th.z_th.real(), th.z_th.imag(), delta, omega_c, d.value,
        trigger.certificate_message,
        d.fire ? "outside the certified region: reset" : "inside the certified region: no reset",
        zubov.degree);
    return d;
  };
}

}  // namespace lyapkit

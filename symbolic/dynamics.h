// Factories of TaylorSystem: the GFL model of eq. (3) about its SEP in closed form, and
// `taylor_of`, the Taylor data of a fault scenario's post-fault stage for any n. Both lead to
// the same Zubov construction (symbolic/zubov.h).
#pragma once

#include "lib/gfl/model.h"
#include "lib/system.h"
#include "symbolic/taylor_options.h"
#include "symbolic/taylor_system.h"

namespace lyapkit {

// Throws Error (message prefixed by `where`) unless δ is an equilibrium of eq. (3) for the
// stage: |P_m − P_e sin(δ − θ1)| ≤ 1e-9·max(1, P_e).
void require_equilibrium(const StageModel& stage, double delta, const char* where);

// Eq. (3) of `stage` in shifted coordinates x1 = δ − δ_s, x2 = ω:
//   dx1/dt = x2,  dx2/dt = P_m − P_e sin(x1 + a) − D cos(x1 + a) x2,  a = δ_s − θ1.
// The coefficients are exact: P_e sin a, P_e cos a, D sin a, D cos a are rationalised and
// divided by k!; the constant term is taken as exactly 0 (the SEP condition P_e sin a = P_m).
// The built-in's Zubov V is computed from these coefficients (the paper's pins).
// Throws Error if δ_s is not an equilibrium of the stage or the order is out of range.
TaylorSystem taylor_gfl(const StageModel& stage, double sep_delta, const TaylorOptions& options);

// The Taylor data of the scenario's post-fault stage about its SEP: the built-in's closed form
// (taylor_gfl), a model file's symbolic right-hand side (taylor_about). Throws Error prefixed by
// `where` for a stage that offers neither.
TaylorSystem taylor_of(const FaultScenario& scenario, const TaylorOptions& order,
                       const char* where);

}  // namespace lyapkit

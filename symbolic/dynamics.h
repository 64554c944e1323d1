// Factories of TaylorSystem: the GFL model of eq. (3) about its SEP in closed form, a 2-state
// system written as formulas, and `taylor_of`, the Taylor data of a fault scenario's post-fault
// stage for any n. All lead to the same Zubov construction (symbolic/zubov.h).
#pragma once

#include <string>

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

// dx1/dt = f1(x1, x2), dx2/dt = f2(x1, x2), formulas in GiNaC syntax (e.g. "-x2" and
// "x1 + (x1^2 - 1)*x2", or "x2" and "0.8 - 2*sin(x1 + asin(2/5)) - 0.3*x2"), expanded by series
// about the origin. Exact numbers stay exact; floats and constants such as sin(1/2) are
// rationalised. Throws Error for a formula beyond the limits of
// symbolic/model/expression_text_internal.h (size, nesting, exponents, functions), one that does
// not parse, uses other symbols, is not analytic or not real at the origin, or when the origin is
// not an equilibrium (|F(0)| > 1e-9).
TaylorSystem taylor_from_strings(const std::string& f1, const std::string& f2,
                                 const TaylorOptions& options);

}  // namespace lyapkit

// Shared test fixture (tests/symbolic): the built-in GFL's post-fault dynamics about its SEP as
// a 2-state Taylor system of the given order.
#pragma once

#include "lib/gfl/model.h"
#include "symbolic/dynamics.h"

namespace lyapkit::test {

inline TaylorSystem gfl(int order) {
  const StageModel stage = make_stage(Params{}, Stage::kPostFault);
  return taylor_gfl(stage, *stage.sep_delta(), {order});
}

}  // namespace lyapkit::test

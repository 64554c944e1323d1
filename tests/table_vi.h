// Shared test fixtures: the paper's Table VI system with one parameter changed.
#pragma once

#include "lib/gfl/model.h"

namespace lyapkit::test {

inline GflModel table_vi_with(double Params::*member, double value) {
  Params p;
  p.*member = value;
  return GflModel(p);
}
inline GflModel model_with_xc(double xc) { return table_vi_with(&Params::Xc, xc); }
inline GflModel model_with_rf(double rf_ohm) { return table_vi_with(&Params::Rf_ohm, rf_ohm); }

}  // namespace lyapkit::test

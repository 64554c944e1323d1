// Example controller (SPEC §7 generated evaluator; paper Fig. 6): at LVRT exit, reset the PLL
// unless the state lies inside the certified region (proved to settle on the SEP: the header's
// lyapkit_v_is_inside, V ≤ lyapkit_v_certified_level in the proof's cells). The header lyapkit_v.h
// is written at build time by `lyapkit codegen --method zubov --degree 16 --lang cpp` (see
// apps/CMakeLists.txt); this program needs nothing from lyapkit but that one header.
#include <cstdio>

#include "lyapkit_v.h"

namespace {

using namespace lyapkit::generated;

// Fig. 6: inside the certified region at LVRT exit → keep the PLL; otherwise reset it.
const char* decision(double delta, double omega) {
  return lyapkit_v_is_inside(delta, omega) ? "no reset" : "reset";
}

void report(const char* what, double x1, double omega) {
  const double delta = x1 + lyapkit_v_sep_delta;  // the evaluator takes absolute δ
  std::printf("%-28s %9.4f %9.4f %12.6f %10.6f  %s\n", what, delta, omega,
              lyapkit_v_value(delta, omega), lyapkit_v_certified_level, decision(delta, omega));
}

}  // namespace

int main() {
  std::printf("Zubov V^(%d), certified c = %.6f, delta_s = %.6f rad\n", lyapkit_v_degree,
              lyapkit_v_certified_level, lyapkit_v_sep_delta);
  std::printf("%-28s %9s %9s %12s %10s  %s\n", "state", "delta", "omega", "V", "c", "decision");
  report("SEP", 0.0, 0.0);
  report("inside (0.5, 2)", 0.5, 2.0);
  // The paper's PSCAD state at LVRT exit after a 0.27 s fault (shifted δ, ω).
  report("LVRT exit (2.5036, 10.7548)", 2.5036, 10.7548);
  // The boundary V = c along the ω axis through the SEP, bisected on the evaluator itself.
  double lo = 0.0, hi = 200.0;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (lyapkit_v_is_inside(lyapkit_v_sep_delta, mid) ? lo : hi) = mid;
  }
  report("just inside (0, 0.99 w_b)", 0.0, 0.99 * lo);
  report("just outside (0, 1.01 w_b)", 0.0, 1.01 * lo);
  return 0;
}

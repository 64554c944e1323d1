// Links the installed lyapkit::solvers through the umbrella header and prints the real CCT of
// the Table VI system (s).
#include <lyapkit/lyapkit.h>
#include <lyapkit/solvers/flow/cct.h>  // the prefixed form of a single header resolves too

#include <cstdio>
int main() {
  const lyapkit::GflModel model{lyapkit::Params{}};
  std::printf("%.5f\n", *lyapkit::real_cct(lyapkit::gfl_scenario(model)).cct);
}

// Links the installed lyapkit::solvers and prints the real CCT of the Table VI system (s).
#include <cstdio>
#include "solvers/cct.h"
int main() {
  const lyapkit::GflModel model{lyapkit::Params{}};
  std::printf("%.5f\n", *lyapkit::real_cct(model).cct);
}

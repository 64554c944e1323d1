#include <algorithm>

#include "solvers/certify/certify_search_internal.h"

namespace lyapkit::internal {

void search_level(double level, bool certified, const CertifyOptions& options,
                  const std::function<bool(double)>& attempt, const std::function<double()>& reach,
                  const std::function<bool()>& exhausted) {
  // Bracket [lo certified, hi not certified], then bisect to the tolerance.
  auto jump = [&](double& lo, double hi) {
    const double up = std::min(reach(), hi) * (1 - 1e-9);
    if (up > lo && attempt(up)) lo = up;
  };
  if (!certified && exhausted()) return;  // the first proof ran out of boxes
  double lo = 0, hi = 0;
  bool bracketed = true;
  if (certified) {
    lo = level;
    hi = level * (1 + options.max_raise);
    if (options.max_raise == 0 || attempt(hi)) bracketed = false;  // certified at the cap
  } else {
    hi = level;
    lo = 0.5 * hi;
    while (lo > 0 && !attempt(lo)) {
      hi = lo;
      lo *= 0.5;
      if (lo < level * 1e-3 || exhausted()) {
        bracketed = false;
        break;
      }
    }
    if (!(lo > 0)) bracketed = false;  // a level of a few denormals: halving it reaches 0
  }
  while (bracketed && hi - lo > options.tolerance * hi && !exhausted()) {
    jump(lo, hi);
    if (hi - lo <= options.tolerance * hi || exhausted()) break;
    const double mid = 0.5 * (lo + hi);
    (attempt(mid) ? lo : hi) = mid;
  }
}

}  // namespace lyapkit::internal

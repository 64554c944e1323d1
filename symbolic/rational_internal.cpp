#include "symbolic/rational_internal.h"

#include <cln/dfloat.h>
#include <cln/integer.h>
#include <cln/rational_io.h>
#include <cln/real.h>

#include <cmath>
#include <sstream>

#include "lib/error.h"

namespace lyapkit::internal {

cln::cl_RA rationalize(double x, double relative_tolerance) {
  LYAPKIT_ASSERT(std::isfinite(x) && relative_tolerance >= 0.0);
  const cln::cl_RA target = cln::rational(cln::cl_DF(x));
  const cln::cl_RA tolerance = cln::abs(target) * cln::rational(cln::cl_DF(relative_tolerance));
  // Convergents h/k of the continued fraction [a0; a1, a2, ...] of target.
  cln::cl_I h_prev = 1, h = cln::floor1(target), k_prev = 0, k = 1;
  cln::cl_RA rest = target - h;
  while (cln::abs(target - h / k) > tolerance) {
    LYAPKIT_ASSERT(!cln::zerop(rest));  // an exact convergent always meets the tolerance
    const cln::cl_RA inverse = cln::recip(rest);
    const cln::cl_I a = cln::floor1(inverse);
    rest = inverse - a;
    const cln::cl_I h_next = a * h + h_prev, k_next = a * k + k_prev;
    h_prev = h;
    h = h_next;
    k_prev = k;
    k = k_next;
  }
  return h / k;
}

double to_double(const cln::cl_RA& x) { return cln::double_approx(x); }

std::string to_string(const cln::cl_RA& x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace lyapkit::internal

// sin and cos of many angles at once, in a form GCC vectorises (the level search evaluates the
// GFL field at whole blocks of points of a ray, solvers/level/critical_level.cpp).
#pragma once

namespace lyapkit {

// s[k] = sin(x[k]), c[k] = cos(x[k]) for k < n, x in rad: within 2 ulp of std::sin and std::cos
// for |x| ≤ 1e5 (Cody-Waite reduction by π/2, fdlibm's kernel polynomials on [−π/4, π/4]);
// other x (larger, ±∞, NaN) go through std::sin and std::cos.
void sincos_batch(int n, const double* x, double* s, double* c);

}  // namespace lyapkit

#include "lib/sincos_batch.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "lib/simd_clone.h"

namespace lyapkit {

namespace {

constexpr double kMaxReduced = 1e5;  // |k| < 2^17: k·kPio2Hi is exact (33-bit constant)
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2Hi = 1.57079632673412561417e+00;  // π/2's first 33 bits
constexpr double kPio2Lo = 6.07710050650619224932e-11;  // π/2 − kPio2Hi
constexpr double kRoundShift = 0x1.8p52;  // x + 1.5·2^52 − 1.5·2^52 rounds x to an integer
// sin y = y + y³(S1 + y² S2 + … + y¹⁰ S6), cos y = 1 − y²/2 + y⁴(C1 + … + y¹⁰ C6), |y| ≤ π/4.
constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                 kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                 kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                 kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                 kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;

uint64_t bits(double x) {
  uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

double from_bits(uint64_t u) {
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

}  // namespace

LYAPKIT_SIMD_CLONE void sincos_batch(int n, const double* x, double* s, double* c) {
  for (int k = 0; k < n; ++k) {
    // x = q·π/2 + y, |y| ≤ π/4; q mod 4 is in the low bits of the shifted sum.
    const double shifted = x[k] * kTwoOverPi + kRoundShift;
    const double q = shifted - kRoundShift;
    const uint64_t quadrant = bits(shifted);
    const double y = (x[k] - q * kPio2Hi) - q * kPio2Lo;
    const double z = y * y, w = z * z;
    const double rs = kS2 + z * (kS3 + z * kS4) + z * w * (kS5 + z * kS6);
    const double sy = y + z * y * (kS1 + z * rs);
    const double rc = z * (kC1 + z * (kC2 + z * kC3)) + w * w * (kC4 + z * (kC5 + z * kC6));
    const double hz = 0.5 * z, one_minus_hz = 1.0 - hz;
    const double cy = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * rc);
    // Quadrant q: (sin, cos) = (sy, cy), (cy, −sy), (−sy, −cy), (−cy, sy).
    const uint64_t swap = 0 - (quadrant & 1), sign_s = (quadrant & 2) << 62,
                   sign_c = ((quadrant + 1) & 2) << 62;
    const uint64_t bs = bits(sy), bc = bits(cy);
    s[k] = from_bits(((bc & swap) | (bs & ~swap)) ^ sign_s);
    c[k] = from_bits(((bs & swap) | (bc & ~swap)) ^ sign_c);
  }
  for (int k = 0; k < n; ++k)
    if (!(std::abs(x[k]) <= kMaxReduced)) {
      s[k] = std::sin(x[k]);
      c[k] = std::cos(x[k]);
    }
}

}  // namespace lyapkit

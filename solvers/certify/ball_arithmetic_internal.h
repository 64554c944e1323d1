// Outward-rounded ball arithmetic (Arb) for the interval provers (solvers/certify/certify.h,
// solvers/certify/certify.h): a Ball value type whose every operation encloses the exact result,
// with sqrt and rigorous sin/cos. Internal to solvers/: Arb types stay in the ball headers and the
// certify sources.
#pragma once

#include <arb.h>

namespace lyapkit::internal {

inline constexpr slong kBallPrecision = 64;  // bits of the midpoints

// An arb_t with value semantics. Every operation encloses the exact result.
class Ball {
 public:
  Ball() { arb_init(b_); }
  explicit Ball(double x) : Ball() { arb_set_d(b_, x); }
  // [mid − rad, mid + rad], rad ≥ 0 (rounded up).
  Ball(double mid, double rad);
  Ball(const Ball& o) : Ball() { arb_set(b_, o.b_); }
  Ball& operator=(const Ball& o) {
    arb_set(b_, o.b_);
    return *this;
  }
  ~Ball() { arb_clear(b_); }

  arb_ptr get() { return b_; }
  arb_srcptr get() const { return b_; }
  double upper() const;      // an upper bound of every point of the ball
  double lower() const;      // a lower bound
  double mag_upper() const;  // an upper bound of |x| on the ball

  friend Ball operator+(const Ball& a, const Ball& b);
  friend Ball operator-(const Ball& a, const Ball& b);
  friend Ball operator*(const Ball& a, const Ball& b);
  friend Ball operator/(const Ball& a, const Ball& b);
  friend Ball operator-(const Ball& a);

 private:
  arb_t b_;
};

Ball sqrt(const Ball& x);
// sin and cos of x, both enclosed.
void sin_cos(const Ball& x, Ball& s, Ball& c);

}  // namespace lyapkit::internal

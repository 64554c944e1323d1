#include "solvers/certify/ball_arithmetic_internal.h"

namespace lyapkit::internal {

Ball::Ball(double mid, double rad) : Ball() {
  arb_set_d(b_, mid);
  mag_set_d(arb_radref(b_), rad);  // rounds up
}

namespace {

// The upper (or lower) end of b, rounded outward to a double.
double end(const arb_t b, bool upper) {
  arf_t e;
  arf_init(e);
  (upper ? arb_get_ubound_arf : arb_get_lbound_arf)(e, b, kBallPrecision);
  const double d = arf_get_d(e, upper ? ARF_RND_UP : ARF_RND_DOWN);
  arf_clear(e);
  return d;
}

}  // namespace

double Ball::upper() const { return end(b_, true); }

double Ball::lower() const { return end(b_, false); }

double Ball::mag_upper() const {
  mag_t m;
  mag_init(m);
  arb_get_mag(m, b_);
  const double d = mag_get_d(m);  // rounds up
  mag_clear(m);
  return d;
}

Ball operator+(const Ball& a, const Ball& b) {
  Ball r;
  arb_add(r.b_, a.b_, b.b_, kBallPrecision);
  return r;
}
Ball operator-(const Ball& a, const Ball& b) {
  Ball r;
  arb_sub(r.b_, a.b_, b.b_, kBallPrecision);
  return r;
}
Ball operator*(const Ball& a, const Ball& b) {
  Ball r;
  arb_mul(r.b_, a.b_, b.b_, kBallPrecision);
  return r;
}
Ball operator/(const Ball& a, const Ball& b) {
  Ball r;
  arb_div(r.b_, a.b_, b.b_, kBallPrecision);
  return r;
}
Ball operator-(const Ball& a) {
  Ball r;
  arb_neg(r.b_, a.b_);
  return r;
}

Ball sqrt(const Ball& x) {
  Ball r;
  arb_sqrt(r.get(), x.get(), kBallPrecision);
  return r;
}

void sin_cos(const Ball& x, Ball& s, Ball& c) {
  arb_sin_cos(s.get(), c.get(), x.get(), kBallPrecision);
}

}  // namespace lyapkit::internal

#include "solvers/certify/ball_arithmetic_internal.h"

namespace lyapkit::internal {

Ball::Ball(double mid, double rad) : Ball() {
  arb_set_d(b_, mid);
  mag_set_d(arb_radref(b_), rad);  // rounds up
}

double Ball::upper() const {
  arf_t u;
  arf_init(u);
  arb_get_ubound_arf(u, b_, kBallPrecision);
  const double d = arf_get_d(u, ARF_RND_UP);
  arf_clear(u);
  return d;
}

double Ball::lower() const {
  arf_t l;
  arf_init(l);
  arb_get_lbound_arf(l, b_, kBallPrecision);
  const double d = arf_get_d(l, ARF_RND_DOWN);
  arf_clear(l);
  return d;
}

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

// The canonical text and operand order of GiNaC expressions (symbolic/model/
// canonical_text_internal.h): GiNaC orders a sum's terms by hashes, and so by the creation
// order of its symbols (and, across runs, by addresses). Building the same expression from
// symbols created in opposite orders gives two GiNaC orders; the canonical text, and the tape's
// rounding, must not see the difference.
#include <ginac/ginac.h>
#include <gtest/gtest.h>

#include <cstring>

#include "symbolic/model/canonical_text_internal.h"
#include "symbolic/model/expression_tape_internal.h"

namespace lyapkit {
namespace {

struct Built {
  GiNaC::symbol x, y;
  GiNaC::ex e;
};

// e = 1e16*x + y − 1e16*x·y + (1 − x²)·y, with x created first or second.
Built build(bool x_first) {
  Built b;
  if (x_first) {
    b.x = GiNaC::symbol("x");
    b.y = GiNaC::symbol("y");
  } else {
    b.y = GiNaC::symbol("y");
    b.x = GiNaC::symbol("x");
  }
  const GiNaC::ex big = GiNaC::numeric(10000000000000000LL);
  b.e = big * b.x + b.y - big * b.x * b.y + (1 - GiNaC::pow(b.x, 2)) * b.y;
  return b;
}

TEST(CanonicalText, IsTheSameWhateverOrderTheSymbolsWereMadeIn) {
  const Built a = build(true), b = build(false);
  internal::CanonicalText ca, cb;
  EXPECT_EQ(ca.text(a.e), cb.text(b.e));
  // Terms sorted by their text (GiNaC writes (1 − x²)y as −(−1 + x²)y).
  EXPECT_EQ(ca.text(a.e), "-(-1+x^2)*y-10000000000000000*x*y+10000000000000000*x+y");
}

TEST(CanonicalText, PrintsPowersProductsAndFunctionsInGinacNotation) {
  const GiNaC::symbol x("x"), y("y");
  internal::CanonicalText c;
  EXPECT_EQ(c.text(-y), "-y");
  EXPECT_EQ(c.text(GiNaC::pow(x + y, 3)), "(x+y)^3");
  EXPECT_EQ(c.text(GiNaC::pow(x, -1) * y), "x^(-1)*y");
  EXPECT_EQ(c.text(GiNaC::sin(x) * GiNaC::numeric(1, 2)), "1/2*sin(x)");
  EXPECT_EQ(c.text(GiNaC::atan2(y, x)), "atan2(y,x)");
}

TEST(CanonicalText, TheTapeRoundsTheSameWhateverTheGinacOrder) {
  const Built a = build(true), b = build(false);
  const ExpressionTape ta = compile_tape({a.e}, {a.x, a.y}, "a");
  const ExpressionTape tb = compile_tape({b.e}, {b.x, b.y}, "b");
  for (const auto& [x, y] : {std::pair{0.3, 0.7}, {1.0 / 3.0, -2.5}, {1e-8, 1e8}}) {
    const double in[2] = {x, y};
    double va = 0, vb = 0;
    ta.evaluate(in, &va);
    tb.evaluate(in, &vb);
    EXPECT_EQ(std::memcmp(&va, &vb, sizeof va), 0) << x << ' ' << y << ": " << va << " vs " << vb;
    // And the value is the expression's (to the rounding of its large terms).
    const double want = 1e16 * x + y - 1e16 * x * y + (1 - x * x) * y;
    EXPECT_NEAR(va, want, 4 * std::abs(1e16 * x) * 1e-16 + 1e-9 * std::abs(want));
  }
}

}  // namespace
}  // namespace lyapkit

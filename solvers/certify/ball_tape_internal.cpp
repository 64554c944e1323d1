#include "solvers/certify/ball_tape_internal.h"

#include <algorithm>
#include <array>
#include <utility>

#include "lib/error.h"

namespace lyapkit::internal {

namespace {

using Op = ExpressionTape::Op;
using Unary = void (*)(arb_ptr, arb_srcptr, slong);
using Binary = void (*)(arb_ptr, arb_srcptr, arb_srcptr, slong);

// Indexed by Op: the Arb function of an op that is one call with a precision, of one slot or
// two (atan2(y = slot a, x = slot b)); neither for kInput, kConst, kNeg and kAbs.
struct ArbCall {
  Unary unary = nullptr;
  Binary binary = nullptr;
};
const std::array<ArbCall, static_cast<size_t>(Op::kAbs) + 1> kArbCalls = [] {
  std::array<ArbCall, static_cast<size_t>(Op::kAbs) + 1> t{};
  auto at = [&t](Op op) -> ArbCall& { return t[static_cast<size_t>(op)]; };
  at(Op::kAdd).binary = arb_add;
  at(Op::kSub).binary = arb_sub;
  at(Op::kMul).binary = arb_mul;
  at(Op::kDiv).binary = arb_div;
  at(Op::kPow).binary = arb_pow;
  at(Op::kAtan2).binary = arb_atan2;
  at(Op::kSqrt).unary = arb_sqrt;
  at(Op::kSin).unary = arb_sin;
  at(Op::kCos).unary = arb_cos;
  at(Op::kTan).unary = arb_tan;
  at(Op::kExp).unary = arb_exp;
  at(Op::kLog).unary = arb_log;
  at(Op::kSinh).unary = arb_sinh;
  at(Op::kCosh).unary = arb_cosh;
  at(Op::kTanh).unary = arb_tanh;
  at(Op::kAsin).unary = arb_asin;
  at(Op::kAcos).unary = arb_acos;
  at(Op::kAtan).unary = arb_atan;
  return t;
}();

}  // namespace

void evaluate(const ExpressionTape& tape, const Ball* in, Ball* out) {
  const auto& code = tape.code();
  std::vector<Ball> s(code.size());
  for (size_t i = 0; i < code.size(); ++i) {
    const ExpressionTape::Instruction& k = code[i];
    arb_ptr r = s[i].get();
    if (k.op == Op::kInput) {
      arb_set(r, in[k.a].get());
    } else if (k.op == Op::kConst) {
      arb_set_d(r, k.c);
    } else if (k.op == Op::kNeg) {
      arb_neg(r, s[k.a].get());
    } else if (k.op == Op::kAbs) {
      arb_abs(r, s[k.a].get());
    } else if (const ArbCall& f = kArbCalls[static_cast<size_t>(k.op)]; f.binary) {
      f.binary(r, s[k.a].get(), s[k.b].get(), kBallPrecision);
    } else {
      f.unary(r, s[k.a].get(), kBallPrecision);
    }
  }
  const auto& slots = tape.output_slots();
  for (size_t o = 0; o < slots.size(); ++o) out[o] = s[static_cast<size_t>(slots[o])];
}

BallPolynomial::BallPolynomial(const Polynomial& p) : n_(p.dimension()), degree_(p.degree()) {
  LYAPKIT_ASSERT(n_ >= 1 && n_ <= 3 && degree_ >= 0);
  stride_.assign(static_cast<size_t>(n_), 1);
  for (int d = n_ - 2; d >= 0; --d) stride_[d] = stride_[d + 1] * (degree_ + 1);
  int size = 1;
  for (int d = 0; d < n_; ++d) size *= degree_ + 1;
  std::vector<Ball> c(static_cast<size_t>(size), Ball(0.0));
  for (int d = 0; d <= degree_; ++d)
    for (const MultiIndex& alpha : p.order().monomials(d)) {
      int index = 0;
      for (int e = 0; e < n_; ++e) index += alpha[e] * stride_[e];
      terms_.push_back(index);
      alpha_.push_back(alpha);
      arb_set_d(c[static_cast<size_t>(index)].get(), p.at(alpha));
    }
  c_.push_back(std::move(c));
  derive();
}

int BallPolynomial::second_table(int j, int k) const {
  if (j > k) std::swap(j, k);
  // Pairs (0,0), (0,1), .., (0,n−1), (1,1), ..: row j starts after Σ_{i<j} (n − i) pairs.
  return 1 + n_ + j * n_ - j * (j - 1) / 2 + (k - j);
}

void BallPolynomial::derive() {
  const size_t size = c_[0].size();
  c_.resize(1);
  top_.assign(1, degree_);
  for (int j = 0; j < n_; ++j) {
    c_.emplace_back(size, Ball(0.0));
    top_.push_back(std::max(0, degree_ - 1));
  }
  for (int j = 0; j < n_; ++j)
    for (int k = j; k < n_; ++k) {
      c_.emplace_back(size, Ball(0.0));
      top_.push_back(std::max(0, degree_ - 2));
    }
  for (size_t t = 0; t < terms_.size(); ++t) {
    const std::vector<int>& a = alpha_[t];
    const Ball& v = c_[0][static_cast<size_t>(terms_[t])];
    for (int j = 0; j < n_; ++j) {
      if (a[j] < 1) continue;
      const int down = terms_[t] - stride_[j];
      arb_mul_si(c_[1 + j][static_cast<size_t>(down)].get(), v.get(), a[j], kBallPrecision);
      for (int k = j; k < n_; ++k) {
        const int factor = k == j ? a[j] * (a[j] - 1) : a[j] * a[k];
        if (factor == 0) continue;
        arb_mul_si(c_[second_table(j, k)][static_cast<size_t>(down - stride_[k])].get(), v.get(),
                   factor, kBallPrecision);
      }
    }
  }
}

BallPolynomial BallPolynomial::with_values(std::vector<Ball> values) const {
  BallPolynomial s;
  s.n_ = n_;
  s.degree_ = degree_;
  s.stride_ = stride_;
  s.terms_ = terms_;
  s.alpha_ = alpha_;
  s.c_.push_back(std::move(values));
  s.derive();
  return s;
}

BallPolynomial BallPolynomial::shifted(const double* m) const {
  std::vector<Ball> c = c_[0];
  // p(h + m) by repeated synthetic division along each axis d, on every line of exponents
  // α + k e_d (α_d = 0, k = 0..M − |α|): for r = 0..L−1, for k = L−1 down to r, a_k += m·a_{k+1}.
  for (int d = 0; d < n_; ++d) {
    const Ball md(m[d]);
    for (size_t t = 0; t < terms_.size(); ++t) {
      const std::vector<int>& a = alpha_[t];
      if (a[d] != 0) continue;
      int used = 0;
      for (int e = 0; e < n_; ++e) used += a[e];
      const int L = degree_ - used, base = terms_[t], step = stride_[d];
      for (int r = 0; r < L; ++r)
        for (int k = L - 1; k >= r; --k)
          arb_addmul(c[static_cast<size_t>(base + k * step)].get(), md.get(),
                     c[static_cast<size_t>(base + (k + 1) * step)].get(), kBallPrecision);
    }
  }
  return with_values(std::move(c));
}

BallPolynomial BallPolynomial::along_linear(const double* A) const {
  std::vector<Ball> c(c_[0].size(), Ball(0.0));
  // Σ_i Σ_j A_ij x_j ∂_i p: the term x^α of ∂_i p (|α| ≤ M − 1) moves to x^(α + e_j).
  for (size_t t = 0; t < terms_.size(); ++t) {
    int used = 0;
    for (int e = 0; e < n_; ++e) used += alpha_[t][static_cast<size_t>(e)];
    if (used >= degree_) continue;
    for (int i = 0; i < n_; ++i) {
      const Ball& d = c_[static_cast<size_t>(1 + i)][static_cast<size_t>(terms_[t])];
      for (int j = 0; j < n_; ++j) {
        const double a = A[i * n_ + j];
        if (a == 0) continue;
        const size_t up = static_cast<size_t>(terms_[t] + stride_[static_cast<size_t>(j)]);
        arb_addmul(c[up].get(), Ball(a).get(), d.get(), kBallPrecision);
      }
    }
  }
  return with_values(std::move(c));
}

void BallPolynomial::horner(const std::vector<Ball>& c, int level, int offset, int rem,
                            const Ball* x, Ball& out) const {
  const int step = stride_[static_cast<size_t>(level)];
  if (level == n_ - 1) {
    arb_set(out.get(), c[static_cast<size_t>(offset + rem * step)].get());
    for (int a = rem - 1; a >= 0; --a) {
      arb_mul(out.get(), out.get(), x[level].get(), kBallPrecision);
      arb_add(out.get(), out.get(), c[static_cast<size_t>(offset + a * step)].get(),
              kBallPrecision);
    }
    return;
  }
  Ball inner;
  horner(c, level + 1, offset + rem * step, 0, x, out);
  for (int a = rem - 1; a >= 0; --a) {
    horner(c, level + 1, offset + a * step, rem - a, x, inner);
    arb_mul(out.get(), out.get(), x[level].get(), kBallPrecision);
    arb_add(out.get(), out.get(), inner.get(), kBallPrecision);
  }
}

Ball BallPolynomial::eval(int table, const Ball* x) const {
  Ball out;
  horner(c_[static_cast<size_t>(table)], 0, 0, top_[static_cast<size_t>(table)], x, out);
  return out;
}

}  // namespace lyapkit::internal

#include "symbolic/scaled_form_internal.h"

#include <algorithm>

#include "lib/error.h"

namespace lyapkit::internal {
namespace {

long nonzeros(const ScaledForm& f) {
  return std::count_if(f.num.begin(), f.num.end(), [](const cln::cl_I& c) { return !zerop(c); });
}

}  // namespace

ScaledForm scaled(const HomogeneousForm<cln::cl_RA>& f) {
  ScaledForm out;
  for (const auto& c : f) out.den = cln::lcm(out.den, cln::denominator(c));
  for (const auto& c : f)
    out.num.push_back(cln::numerator(c) * cln::exquopos(out.den, cln::denominator(c)));
  return out;
}

HomogeneousForm<cln::cl_RA> rationals(const ScaledForm& f) {
  HomogeneousForm<cln::cl_RA> out;
  for (const auto& c : f.num) out.push_back(c / f.den);
  return out;
}

void reduce(ScaledForm& f) {
  cln::cl_I g = f.den;
  for (const auto& c : f.num) {
    if (cln::equal(g, 1)) return;
    g = cln::gcd(g, c);
  }
  f.den = cln::exquopos(f.den, g);
  for (auto& c : f.num) c = cln::exquo(c, g);
}

void accumulate(ScaledForm& out, const ScaledForm& a, const ScaledForm& b, int sign) {
  LYAPKIT_ASSERT(out.num.size() + 1 == a.num.size() + b.num.size());
  const cln::cl_I factor = cln::exquopos(out.den, a.den * b.den);
  // The operand with fewer nonzero coefficients takes the factor: fewer multiplications.
  const bool a_first = nonzeros(a) <= nonzeros(b);
  const ScaledForm &sparse = a_first ? a : b, &dense = a_first ? b : a;
  for (size_t j = 0; j < sparse.num.size(); ++j) {
    if (zerop(sparse.num[j])) continue;
    const cln::cl_I c = sign > 0 ? factor * sparse.num[j] : -(factor * sparse.num[j]);
    for (size_t i = 0; i < dense.num.size(); ++i)
      if (!zerop(dense.num[i])) out.num[i + j] = out.num[i + j] + c * dense.num[i];
  }
}

std::array<ScaledForm, 2> gradient(const ScaledForm& f) {
  const int k = static_cast<int>(f.num.size()) - 1;
  std::array<ScaledForm, 2> d;  // degree k − 1
  for (int i = 0; i < k; ++i) {
    d[0].num.push_back((i + 1) * f.num[i + 1]);
    d[1].num.push_back((k - i) * f.num[i]);
  }
  d[0].den = d[1].den = f.den;
  return d;
}

}  // namespace lyapkit::internal

// Exact homogeneous forms in 2 variables as integer numerators over one common denominator:
// sums of products cost integer multiplications only, where CLN rationals spend most of their
// time in the gcd that normalises every sum. Internal: includes CLN, so only symbolic/*.cpp may
// include it.
#pragma once

#include <cln/integer.h>
#include <cln/rational.h>

#include <array>
#include <vector>

namespace lyapkit::internal {

// A homogeneous polynomial of degree size() − 1 in 2 variables: c[i] multiplies
// x1^i x2^(degree − i).
template <class Scalar>
using HomogeneousForm = std::vector<Scalar>;

// The form Σ (num[i]/den) x1^i x2^(degree − i), degree = num.size() − 1, den > 0 (not
// necessarily in lowest terms).
struct ScaledForm {
  std::vector<cln::cl_I> num;
  cln::cl_I den = 1;
};

// f over the least common denominator of its coefficients.
ScaledForm scaled(const HomogeneousForm<cln::cl_RA>& f);
// f's coefficients in canonical form (one gcd each).
HomogeneousForm<cln::cl_RA> rationals(const ScaledForm& f);
// f with the common factor of its numerators and denominator divided out.
void reduce(ScaledForm& f);

// out += sign · a · b (the product of forms, degree a + b = degree out). out.den must be a
// multiple of a.den · b.den.
void accumulate(ScaledForm& out, const ScaledForm& a, const ScaledForm& b, int sign);
// ∂f/∂x1 and ∂f/∂x2, over f's denominator.
std::array<ScaledForm, 2> gradient(const ScaledForm& f);

}  // namespace lyapkit::internal

// Exact conversions between a Polynomial of 2 variables (the public type) and Polynomial2, the
// dense bivariate layout of the 2-state kernels (nested Horner, ray batches, the tridiagonal
// Zubov solve). The coefficients are copied, never rounded, so a kernel run on the converted
// polynomial gives the same bits as on the original.
#pragma once

#include "lib/poly/polynomial.h"
#include "lib/poly/polynomial2_internal.h"

namespace lyapkit {

Polynomial graded(const Polynomial2& p);
// Throws Error naming `where` unless p has 2 variables.
Polynomial2 dense2(const Polynomial& p, const char* where);

}  // namespace lyapkit

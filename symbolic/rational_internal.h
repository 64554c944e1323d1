// Exact rationals for lyapkit::symbolic. Internal: includes CLN, so only symbolic/*.cpp may
// include it (never a public header).
#pragma once

#include <cln/rational.h>

#include <string>

namespace lyapkit::internal {

// The first continued-fraction convergent p/q of the double x with |p/q − x| ≤ tolerance·|x|
// (exact when x is 0). Keeps denominators small: an exact binary double has a power-of-two
// denominator of up to 2^1074.
cln::cl_RA rationalize(double x, double relative_tolerance);

double to_double(const cln::cl_RA& x);
// "p/q" (or "p" for an integer), readable back by cln::cl_RA's string constructor and GiNaC.
std::string to_string(const cln::cl_RA& x);

}  // namespace lyapkit::internal

#include <fmt/format.h>

#include "lib/error.h"
#include "lib/poly/two_variable_internal.h"

namespace lyapkit {

Polynomial graded(const Polynomial2& p) {
  Polynomial out(2, p.degree());
  for (int d = 0; d <= p.degree(); ++d)
    for (int i = d; i >= 0; --i) out.at({i, d - i}) = p.at(i, d - i);
  return out;
}

Polynomial2 dense2(const Polynomial& p, const char* where) {
  if (p.dimension() != 2)
    throw Error(
        fmt::format("{}: a polynomial of 2 variables is needed, got {}", where, p.dimension()));
  Polynomial2 out(p.degree());
  for (int d = 0; d <= p.degree(); ++d)
    for (int i = d; i >= 0; --i) out.at(i, d - i) = p.at({i, d - i});
  return out;
}

}  // namespace lyapkit

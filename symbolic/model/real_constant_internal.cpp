#include "symbolic/model/real_constant_internal.h"

#include <cmath>
#include <limits>
#include <string>

namespace lyapkit::internal {

namespace {

// Beyond it exp, sinh and cosh leave a double's range (log DBL_MAX = 709.78), and CLN computes
// them wrongly once far beyond (exp(exp(exp(10))) evaluated to 1); tanh is ±1 to a double's
// precision.
constexpr double kMaxExponential = 709;

bool is_exponential(const GiNaC::ex& e) {
  if (!GiNaC::is_a<GiNaC::function>(e)) return false;
  const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
  return name == "exp" || name == "sinh" || name == "cosh" || name == "tanh";
}

}  // namespace

std::optional<double> real_constant(const GiNaC::ex& e) {
  for (size_t i = 0; i < e.nops(); ++i) {
    const std::optional<double> part = real_constant(e.op(i));
    if (!part || (is_exponential(e) && std::abs(*part) > kMaxExponential)) return std::nullopt;
  }
  const GiNaC::ex v = e.evalf();
  if (!GiNaC::is_a<GiNaC::numeric>(v)) return std::nullopt;
  const GiNaC::numeric& n = GiNaC::ex_to<GiNaC::numeric>(v);
  if (!n.is_real()) return std::nullopt;
  const GiNaC::numeric magnitude = GiNaC::abs(n);
  if (magnitude > GiNaC::numeric(std::numeric_limits<double>::max())) return std::nullopt;
  if (magnitude < GiNaC::numeric(std::numeric_limits<double>::min())) return 0.0;  // as a double
  return n.to_double();
}

}  // namespace lyapkit::internal

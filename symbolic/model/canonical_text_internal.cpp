#include "symbolic/model/canonical_text_internal.h"

#include <algorithm>
#include <sstream>

namespace lyapkit::internal {

namespace {

std::string printed(const GiNaC::ex& e) {
  std::ostringstream out;
  out << e;
  return out.str();
}

bool is_negative_number(const GiNaC::ex& e) {
  return GiNaC::is_a<GiNaC::numeric>(e) && GiNaC::ex_to<GiNaC::numeric>(e).is_negative();
}

// Whether e, printed as a factor of a product or a base of a power, needs parentheses.
bool needs_parentheses(const GiNaC::ex& e, bool as_base) {
  if (GiNaC::is_a<GiNaC::add>(e)) return true;
  if (!as_base) return false;
  if (GiNaC::is_a<GiNaC::mul>(e) || GiNaC::is_a<GiNaC::power>(e) || is_negative_number(e))
    return true;
  return GiNaC::is_a<GiNaC::numeric>(e) && !GiNaC::ex_to<GiNaC::numeric>(e).is_integer();
}

}  // namespace

const std::string& CanonicalText::text(const GiNaC::ex& e) {
  const auto found = memo_.find(e);
  if (found != memo_.end()) return found->second;
  std::string t = make_text(e);
  return memo_.emplace(e, std::move(t)).first->second;
}

std::vector<GiNaC::ex> CanonicalText::operands(const GiNaC::ex& e) {
  std::vector<GiNaC::ex> ops(e.begin(), e.end());
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e))
    std::stable_sort(ops.begin(), ops.end(), [this](const GiNaC::ex& a, const GiNaC::ex& b) {
      // Numbers first (GiNaC's "-1+x1^2"), then by text.
      const bool na = GiNaC::is_a<GiNaC::numeric>(a), nb = GiNaC::is_a<GiNaC::numeric>(b);
      if (na != nb) return na;
      return text(a) < text(b);
    });
  return ops;
}

std::string CanonicalText::make_text(const GiNaC::ex& e) {
  if (GiNaC::is_a<GiNaC::add>(e)) {
    std::string out;
    for (const auto& term : operands(e)) {
      const std::string& t = text(term);
      if (!out.empty() && t.front() != '-') out += '+';
      out += t;
    }
    return out;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    std::string out;
    for (const auto& factor : operands(e)) {
      if (out.empty() && GiNaC::is_a<GiNaC::numeric>(factor) && factor.is_equal(-1)) {
        out = "-";
        continue;
      }
      const std::string& t = text(factor);
      if (!out.empty() && out != "-") out += '*';
      out += needs_parentheses(factor, false) ? "(" + t + ")" : t;
    }
    return out;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const GiNaC::ex &base = e.op(0), &exponent = e.op(1);
    const std::string b = needs_parentheses(base, true) ? "(" + text(base) + ")" : text(base);
    const bool plain = GiNaC::is_a<GiNaC::symbol>(exponent) ||
                       (GiNaC::is_a<GiNaC::numeric>(exponent) &&
                        GiNaC::ex_to<GiNaC::numeric>(exponent).is_nonneg_integer());
    return b + "^" + (plain ? text(exponent) : "(" + text(exponent) + ")");
  }
  if (GiNaC::is_a<GiNaC::function>(e)) {
    std::string out = GiNaC::ex_to<GiNaC::function>(e).get_name() + "(";
    for (size_t i = 0; i < e.nops(); ++i) out += (i ? "," : "") + text(e.op(i));
    return out + ")";
  }
  return printed(e);  // numbers, symbols, constants: their text does not depend on order
}

}  // namespace lyapkit::internal

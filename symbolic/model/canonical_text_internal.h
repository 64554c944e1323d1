// A canonical text of a GiNaC expression, and a canonical order of its operands. GiNaC orders
// the terms of a sum and the factors of a product by hashes that depend on addresses (its
// type-name seeds), so its own printing, and any evaluation in its operand order, change from run
// to run. Here the operands of every sum and product are sorted by their own canonical text,
// recursively. (The numbers GiNaC computed while building the expression from floating-point
// parameters can still differ in their last digits between runs: it multiplies them in its
// order. That is not fixed here.) Internal: includes GiNaC, so only symbolic/*.cpp may include it.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

namespace lyapkit::internal {

class CanonicalText {
 public:
  // e as text in GiNaC's notation ("x2*(-1+x1^2)+x1"), the operands of sums and products in
  // canonical order.
  const std::string& text(const GiNaC::ex& e);
  // The operands of e (a sum's terms, a product's factors; any other expression's operands as
  // they are) in canonical order.
  std::vector<GiNaC::ex> operands(const GiNaC::ex& e);

 private:
  std::string make_text(const GiNaC::ex& e);
  std::map<GiNaC::ex, std::string, GiNaC::ex_is_less> memo_;
};

}  // namespace lyapkit::internal

// Shared test fixture (tests/symbolic, tests/solvers): a 2-state system written as formulas,
// expanded by series about the origin into TaylorSystem data (the model files' path, without a
// file).
#pragma once

#include <fmt/format.h>
#include <ginac/ginac.h>

#include <exception>
#include <string>

#include "lib/error.h"
#include "symbolic/message_internal.h"
#include "symbolic/model/expression_text_internal.h"
#include "symbolic/taylor_system_internal.h"

namespace lyapkit::test {

// dx1/dt = f1(x1, x2), dx2/dt = f2(x1, x2), formulas in GiNaC syntax (e.g. "-x2" and
// "x1 + (x1^2 - 1)*x2"). Exact numbers stay exact; floats and constants such as sin(1/2) are
// rationalised. Throws Error "taylor_from_strings: ..." for a formula beyond the limits of
// symbolic/model/expression_text_internal.h, one that does not parse, uses other symbols, is
// not analytic or not real at the origin, or when the origin is not an equilibrium
// (|F(0)| > 1e-9).
inline TaylorSystem taylor_from_strings(const std::string& f1, const std::string& f2,
                                        const TaylorOptions& options) {
  constexpr const char* kWhere = "taylor_from_strings";
  const std::vector<GiNaC::symbol> x = {GiNaC::symbol("x1"), GiNaC::symbol("x2")};
  GiNaC::symtab symbols;
  symbols["x1"] = x[0];
  symbols["x2"] = x[1];
  GiNaC::parser reader(symbols, /*strict=*/true);
  const auto parse = [&](const std::string& text, const char* name) {
    const std::string problem = internal::expression_text_problem(text);
    if (!problem.empty())
      throw Error(fmt::format("{}: cannot parse {} = {}", kWhere, name, problem));
    try {
      return reader(text);
    } catch (const std::exception& e) {
      throw Error(fmt::format("{}: cannot parse {} = '{}' (formulas in x1, x2): {}", kWhere, name,
                              text, internal::first_line(e.what())));
    }
  };
  return taylor_expand({parse(f1, "f1"), parse(f2, "f2")}, x, Eigen::Vector2d::Zero(), options,
                       fmt::format("dx1/dt = {}, dx2/dt = {}", f1, f2), kWhere, "the origin");
}

}  // namespace lyapkit::test

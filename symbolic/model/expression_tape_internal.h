// Compiles GiNaC expressions to an ExpressionTape. Internal: includes GiNaC, so only
// symbolic/*.cpp may include it.
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "symbolic/model/expression_tape.h"

namespace lyapkit {

// The tape of `outputs` as functions of `inputs` (each output one slot; common subexpressions
// and constant subexpressions are evaluated once). Throws Error, prefixed by `where`, for a
// symbol that is not an input, a complex constant, or a function the tape does not know.
ExpressionTape compile_tape(const std::vector<GiNaC::ex>& outputs,
                            const std::vector<GiNaC::symbol>& inputs, const std::string& where);

}  // namespace lyapkit

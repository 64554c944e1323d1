// The generated evaluator of SPEC §7: one self-contained C99 or C++17 header with
// NAME_value, NAME_gradient, NAME_value_gradient, NAME_is_inside (lib/lyapunov_region.h),
// NAME_x1 and the
// constants NAME_critical_level, NAME_sep_delta, NAME_degree, for any polynomial V in shifted
// coordinates (Zubov, ATRM, ...), printed by symbolic/c_printer.h.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "lib/params.h"
#include "lib/polynomial.h"
#include "symbolic/c_printer.h"

namespace lyapkit {

struct EvaluatorSpec {
  Polynomial2 V;                   // x1 = δ − δ_s, x2 = ω
  double level = 0.0;              // c: inside ⇔ V ≤ c
  double sep_delta = 0.0;          // δ_s, rad
  std::string name = "lyapkit_v";  // prefix of every generated name; a C identifier
  std::string method;              // "zubov", "atrm", ... (banner)
  // Every further input that produced V, in banner order: degree, φ, V0/k0, t_s, the command...
  std::vector<std::pair<std::string, std::string>> inputs;
  std::vector<std::pair<std::string, std::string>> parameters;  // see add_parameters
  bool wrap = true;  // δ − δ_s wrapped to (−π, π]; false: used as is (--no-wrap)
};

enum class EvaluationScheme {
  kHorner,             // nested Horner: rows in x2, then x1 (Polynomial2::value's operations)
  kSecondOrderHorner,  // the same with E(x²) + x·O(x²) for 5+ coefficients: half the latency
};

struct CodegenOptions {
  CodegenLanguage language = CodegenLanguage::kC;
  CodegenPrecision precision = CodegenPrecision::kDouble;
  EvaluationScheme scheme = EvaluationScheme::kSecondOrderHorner;
};

// Appends every model parameter (param_table() order, with its unit) to spec.parameters.
void add_parameters(EvaluatorSpec& spec, const Params& params);

// [A-Za-z_][A-Za-z0-9_]*, not a C/C++ keyword.
bool is_c_identifier(const std::string& name);

// The header text. Polynomials are nested (second-order) Horner, rows in x2 then x1, the rows
// shared by the value and ∂V/∂x1. Throws Error naming the input for a bad name or a non-finite
// number.
std::string generate_evaluator(const EvaluatorSpec& spec, const CodegenOptions& options);

// Writes generate_evaluator(...) to `path`; throws Error naming the file if it cannot.
void write_evaluator(const std::string& path, const EvaluatorSpec& spec,
                     const CodegenOptions& options);

// The library's membership decision that NAME_is_inside reproduces: LyapunovRegion::contains
// (V ≤ c along the segment from the SEP; lib/lyapunov_region.h). NAME_x1 is shifted_delta.
bool evaluator_is_inside(const EvaluatorSpec& spec, double delta, double omega);

}  // namespace lyapkit

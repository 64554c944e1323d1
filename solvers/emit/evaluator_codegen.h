// The generated evaluator of SPEC §7: one self-contained C99 or C++17 header with
// NAME_value, NAME_gradient, NAME_value_gradient, the decision NAME_is_inside (the certified
// region; without one, only the sampled segment test NAME_is_inside_sampled of
// lib/lyapunov_region.h, with a warning in the banner), NAME_in_range, NAME_x1 and the constants
// NAME_critical_level, NAME_sep_delta, NAME_degree, NAME_delta_range, NAME_omega_range, for any
// polynomial V in shifted coordinates (Zubov, ATRM, ...), printed by solvers/emit/c_printer.h. For
// a model file's V of n ≠ 2 states (EvaluatorSpecN) the functions take the states as an array:
// NAME_value(const double x[n]), NAME_gradient(x, g), NAME_is_inside(x); a 2-state model keeps the
// 2-argument functions.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lib/gfl/params.h"
#include "lib/lyapunov_region.h"
#include "lib/poly/polynomial.h"
#include "lib/poly/polynomial_n.h"
#include "lib/system.h"
#include "solvers/emit/c_printer.h"

namespace lyapkit {

// The model a V belongs to, for the banner: its name, description and states.
struct EvaluatorModel {
  std::string name, description;
  std::vector<StateInfo> states;  // names, units, periods
};

// A certified region (solvers/certify/certify.h): {x ∈ B : V(x) ≤ level}, B the cells
// of a uniform grid in shifted coordinates; cell (i_1, .., i_n) = ∏ [min_d + i_d h_d, +h_d).
struct CertifiedRegionSpec {
  double level = 0;
  std::vector<double> min, h;  // per state, in its unit
  std::vector<int> n;          // cells per state
  std::vector<char> cells;     // cells[Σ i_d stride_d] = 1: in B (row-major, the last fastest)
};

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
  // A model file's 2 states (delta, omega are then its x1, x2); empty: the GFL converter's PLL.
  std::optional<EvaluatorModel> model;
  // Emits NAME_is_inside_certified, NAME_certified_level and the grid of B (banner: add the
  // proof's summary to `inputs`), and NAME_is_inside, the certified test. Empty: the header has
  // only the sampled segment test, NAME_is_inside_sampled, and says so in its banner.
  std::optional<CertifiedRegionSpec> certified;
  // The domain {y : yᵀ D y ≤ 1} (row-major D, y = (x1, x2)) the level was searched on, outside
  // which the segment test rejects (lib/lyapunov_region.h): default the built-in level search's
  // box; a model file's two_state() sets its search ellipsoid.
  std::vector<double> domain = box_domain(kLevelDeltaMax, kLevelOmegaMax);
};

// V of a model file (symbolic/model/model_file.h) in y = x − equilibrium, each periodic state
// wrapped to (−P/2, P/2] (lib/lyapunov_region.h, shifted_state).
struct EvaluatorSpecN {
  PolynomialN V;
  double level = 0.0;           // c: inside ⇔ V ≤ c along the segment from the SEP
  Eigen::VectorXd equilibrium;  // the SEP, absolute states
  EvaluatorModel model;         // model.states has one entry per state
  std::string name = "lyapkit_v";
  std::string method;
  std::vector<std::pair<std::string, std::string>> inputs;      // as EvaluatorSpec
  std::vector<std::pair<std::string, std::string>> parameters;  // name, "value"
  // As EvaluatorSpec::certified, in y: NAME_is_inside_certified(x), NAME_certified_level, the
  // grid NAME_certified_x<d>_min, _h<d>, _n<d> and NAME_certified_cells, and NAME_is_inside, the
  // certified test. Empty: only NAME_is_inside_sampled (the segment test), said in the banner.
  std::optional<CertifiedRegionSpec> certified;
  // CriticalLevelOptions::radius of the level search: the segment test's domain is
  // level_domain(V, level_radius) (lib/lyapunov_region.h).
  double level_radius = kLevelRadius;

  // The 2-state spec of a 2-state model (delta = x1, omega = x2). Throws Error("codegen: ...")
  // unless the second state's equilibrium is 0, it is not periodic, and the first state is
  // either not periodic or of period 2π (the wrap of the 2-argument header).
  EvaluatorSpec two_state() const;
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

// Throws Error("codegen: name ...") unless NAME_value etc. are ordinary identifiers in C and
// C++: a C identifier, no C/C++ keyword, no leading underscore, no double underscore and no
// trailing underscore (NAME_ would make one), ASCII only.
void validate_evaluator_name(const std::string& name);

// The states the header decides on (NAME_in_range): finite, |δ − δ_s| < delta and |ω| < omega,
// both powers of two so that the test reads the exponent bits (it holds under -ffast-math).
// With the wrap, delta = 2^26 rad in double and 2^12 rad in float: below it the wrap's error is
// at most wrap_error (4u·delta, u the unit roundoff: 3e-8 and 1e-3 rad); beyond it the wrap
// collapses. omega (and delta without the wrap) is the largest power of two up to that bound
// at which every term of V and of its gradient stays below 2^-16 of the type's largest number,
// so V, ∇V and the segment test are finite there.
struct EvaluatorRange {
  int delta_exponent = 0, omega_exponent = 0;  // the ranges are 2^exponent
  double delta = 0, omega = 0;                 // rad, rad/s
  double wrap_error = 0;                       // rad; 0 without the wrap
};
// Throws Error when V overflows the type already for |x| < 4.
EvaluatorRange evaluator_range(const EvaluatorSpec& spec, CodegenPrecision precision);

// The header text. Polynomials are nested (second-order) Horner, rows in x2 then x1, the rows
// shared by the value and ∂V/∂x1. NAME_is_inside is 0 outside NAME_in_range; NAME_value and
// NAME_gradient are not checked there (their result is unspecified: inf, NaN or a collapsed
// wrap). The include guard holds the name (case kept), the language and the precision; every
// other text (the model's name, description and units, the inputs) is in the banner, through
// comment_text (solvers/emit/c_printer.h). Throws Error naming the input for a bad name
// (validate_evaluator_name) or a non-finite number.
std::string generate_evaluator(const EvaluatorSpec& spec, const CodegenOptions& options);

// Writes generate_evaluator(...) to `path` atomically (lib/atomic_file.h: a failure leaves the
// old file in place); throws Error naming the file if it cannot.
void write_evaluator(const std::string& path, const EvaluatorSpec& spec,
                     const CodegenOptions& options);

// The n-state header (n ≠ 2; n = 2 gives the 2-argument header of spec.two_state()): NAME_value,
// NAME_gradient, NAME_is_inside, NAME_in_range, NAME_shift (x − equilibrium, wrapped) and the
// constants NAME_critical_level, NAME_degree, NAME_states, NAME_equilibrium[n] and NAME_range
// (|x_i − equilibrium_i| < NAME_range = 2^e, e the largest up to 2^26 rad in double, 2^12 in
// float, at which every term of V and ∇V stays below 2^-16 of the type's largest number).
// Nested Horner in x1, then x2, ... (options.scheme is for 2 states only). Throws as the
// 2-state generate_evaluator, and for states that do not match V or the equilibrium.
std::string generate_evaluator(const EvaluatorSpecN& spec, const CodegenOptions& options);
void write_evaluator(const std::string& path, const EvaluatorSpecN& spec,
                     const CodegenOptions& options);
// The n-state NAME_range exponent e (see above).
int evaluator_range_exponent(const EvaluatorSpecN& spec, CodegenPrecision precision);
// NAME_is_inside's decision: every |x_i − equilibrium_i| < NAME_range and
// LyapunovRegionN::contains (with spec.certified: evaluator_is_inside_certified); for n = 2 the
// 2-state evaluator_is_inside of two_state().
bool evaluator_is_inside(const EvaluatorSpecN& spec, CodegenPrecision precision,
                         const Eigen::VectorXd& x);
// NAME_is_inside_certified's decision: y = shifted_state(x) in a cell of B and V(y) ≤ the
// certified level (n = 2: that of two_state()). False without spec.certified.
bool evaluator_is_inside_certified(const EvaluatorSpecN& spec, const Eigen::VectorXd& x);

// The library's membership decision that NAME_is_inside reproduces: inside evaluator_range and
// LyapunovRegion::contains (V ≤ c along the segment from the SEP; lib/lyapunov_region.h), or,
// with spec.certified, evaluator_is_inside_certified. NAME_x1 is shifted_delta.
bool evaluator_is_inside(const EvaluatorSpec& spec, CodegenPrecision precision, double delta,
                         double omega);

// The library's decision that NAME_is_inside_certified reproduces: x1 = shifted_delta, (x1, ω)
// in a cell of B and V ≤ the certified level. False without spec.certified.
bool evaluator_is_inside_certified(const EvaluatorSpec& spec, double delta, double omega);

}  // namespace lyapkit

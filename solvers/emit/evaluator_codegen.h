// The generated evaluator of SPEC §7: one self-contained C99 or C++17 header of a polynomial V
// in shifted coordinates (Zubov, ATRM, ...): value, gradient, range test and the decision, the
// certified region's NAME_is_inside or, without one, only the sampled segment test
// NAME_is_inside_sampled of lib/lyapunov_region.h with a warning in the banner
// (generate_evaluator lists them), printed by solvers/emit/c_printer.h. The ABI is chosen by the
// number of states: NAME_value(delta, omega) for 2, NAME_value(const double x[n]) otherwise.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lib/gfl/params.h"
#include "lib/lyapunov_region.h"
#include "lib/poly/polynomial.h"
#include "lib/system.h"
#include "solvers/emit/c_printer.h"

namespace lyapkit {

// The model file a V belongs to, for the banner (empty in EvaluatorSpec: the built-in GFL
// converter's PLL).
struct EvaluatorModel {
  std::string name, description;
};

// A certified region (solvers/certify/certify.h): {x ∈ B : V(x) ≤ level}, B the cells
// of a uniform grid in shifted coordinates; cell (i_1, .., i_n) = ∏ [min_d + i_d h_d, +h_d).
struct CertifiedRegionSpec {
  double level = 0;
  std::vector<double> min, h;  // per state, in its unit
  std::vector<int> n;          // cells per state
  std::vector<char> cells;     // cells[Σ i_d stride_d] = 1: in B (row-major, the last fastest)
};

// V in y = x − equilibrium, each periodic state wrapped to (−P/2, P/2] (lib/lyapunov_region.h,
// shifted_state). The header's ABI is chosen by the number of states: 2 states give the
// 2-argument functions (delta = x1, omega = x2; the second state must be 0 at the equilibrium
// and not periodic, the first not periodic or of period 2π), any other number the array ones.
struct EvaluatorSpec {
  Polynomial V;
  double level = 0.0;           // c: inside ⇔ V ≤ c along the segment from the SEP
  Eigen::VectorXd equilibrium;  // the SEP, absolute states (the built-in: (δ_s, 0))
  // One per state: its name and unit (banner) and its period (the wrap). The built-in GFL:
  // delta (rad, period 2π; none with --no-wrap) and omega (rad/s).
  std::vector<StateInfo> states;
  std::optional<EvaluatorModel> model;  // a model file's name and description
  std::string name = "lyapkit_v";       // prefix of every generated name; a C identifier
  std::string method;                   // "zubov", "atrm", ... (banner)
  // Every further input that produced V, in banner order: degree, φ, V0/k0, t_s, the command...
  std::vector<std::pair<std::string, std::string>> inputs;
  std::vector<std::pair<std::string, std::string>> parameters;  // name, "value unit"
  // Emits NAME_is_inside_certified, NAME_certified_level and the grid of B (banner: add the
  // proof's summary to `inputs`), and NAME_is_inside, the certified test. Empty: the header has
  // only the sampled segment test, NAME_is_inside_sampled, and says so in its banner.
  std::optional<CertifiedRegionSpec> certified;
  // The domain {y : yᵀ D y ≤ 1} (row-major n × n) the level was searched on, outside which the
  // segment test rejects (lib/lyapunov_region.h): the built-in's box_domain(kLevelDeltaMax,
  // kLevelOmegaMax), a model file's level_domain(V, radius). Needed without `certified`.
  std::vector<double> domain;

  // Throws Error("codegen: FIELD ...") unless the name is valid (validate_evaluator_name), V
  // has a state and degree >= 1, equilibrium and states have one entry per state of V with a
  // finite equilibrium and level, a model file is given for n != 2, and for 2 states the
  // 2-argument header can take the states (see above).
  void validate() const;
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

// The built-in GFL's spec of V (x1 = δ − δ_s, x2 = ω) at `level`: equilibrium (δ_s, 0), states
// delta (rad, period 2π) and omega (rad/s), the level search's box domain; no model.
EvaluatorSpec gfl_evaluator_spec(const Polynomial& V, double level, double sep_delta);
// Appends every model parameter (param_table() order, with its unit) to spec.parameters.
void add_parameters(EvaluatorSpec& spec, const Params& params);

// [A-Za-z_][A-Za-z0-9_]*, not a C/C++ keyword.
bool is_c_identifier(const std::string& name);

// Throws Error("codegen: name ...") unless NAME_value etc. are ordinary identifiers in C and
// C++: a C identifier, no C/C++ keyword, no leading underscore, no double underscore and no
// trailing underscore (NAME_ would make one), ASCII only.
void validate_evaluator_name(const std::string& name);

// The states the header decides on (NAME_in_range): finite and |x_i − equilibrium_i| < 2^e_i,
// powers of two so that the test reads the exponent bits (it holds under -ffast-math). With a
// period, 2^e is 2^26 in double and 2^12 in float: below it the wrap's error is at most
// wrap_error (4u·2^e, u the unit roundoff: 3e-8 and 1e-3 rad); beyond it the wrap collapses.
// Otherwise e is the largest up to that bound at which every term of V and of its gradient stays
// below 2^-16 of the type's largest number, so V, ∇V and the segment test are finite there.
// 2 states (the 2-argument header): e_1 for delta, e_2 for omega, found with |x1| < 4 when delta
// is wrapped; n states: one e for all (NAME_range).
struct EvaluatorRange {
  std::vector<int> exponents;  // e_i: the ranges are 2^e_i
  std::vector<double> bounds;  // 2^e_i, in the states' units
  double wrap_error = 0;       // 0 without a periodic state
};
// Throws Error when V overflows the type already for |x| < 4.
EvaluatorRange evaluator_range(const EvaluatorSpec& spec, CodegenPrecision precision);

// The header text. 2 states: NAME_value(delta, omega), NAME_gradient, NAME_value_gradient, the
// batch forms, NAME_in_range, NAME_x1 and the constants NAME_critical_level, NAME_sep_delta,
// NAME_degree, NAME_delta_range, NAME_omega_range; (second-order) Horner, rows in x2 then x1,
// the rows shared by the value and ∂V/∂x1. n states: NAME_value(const double x[n]),
// NAME_gradient(x, g), NAME_in_range(x), NAME_shift (x − equilibrium, wrapped) and the constants
// NAME_critical_level, NAME_degree, NAME_states, NAME_equilibrium[n] and NAME_range; nested Horner
// in x1, then x2, ... (options.scheme is for 2 states only). Both: the decision NAME_is_inside
// (certified) or only NAME_is_inside_sampled, 0 outside NAME_in_range; NAME_value and
// NAME_gradient are not checked there (their result is unspecified: inf, NaN or a collapsed
// wrap). The include guard holds the name (case kept), the language and the precision; every
// other text (the model's name, description and units, the inputs) is in the banner, through
// comment_text (solvers/emit/c_printer.h). Throws as spec.validate() and for a non-finite
// number.
std::string generate_evaluator(const EvaluatorSpec& spec, const CodegenOptions& options);

// Writes generate_evaluator(...) to `path` atomically (lib/atomic_file.h: a failure leaves the
// old file in place); throws Error naming the file if it cannot.
void write_evaluator(const std::string& path, const EvaluatorSpec& spec,
                     const CodegenOptions& options);

// The region NAME_is_inside_sampled decides (lib/lyapunov_region.h): V, level, equilibrium,
// the states' periods (2 states: the 2-argument header's wrap, period 2π) and the domain. Throws
// as spec.validate(), as do the decisions below (and for x of another size).
LyapunovRegion evaluator_region(const EvaluatorSpec& spec);

// The library's membership decision that NAME_is_inside reproduces: inside evaluator_range and
// evaluator_region(spec).contains(x), or, with spec.certified, evaluator_is_inside_certified.
bool evaluator_is_inside(const EvaluatorSpec& spec, CodegenPrecision precision,
                         const Eigen::VectorXd& x);

// The library's decision that NAME_is_inside_certified reproduces: y = shifted_state(x) in a
// cell of B and V(y) ≤ the certified level. False without spec.certified.
bool evaluator_is_inside_certified(const EvaluatorSpec& spec, const Eigen::VectorXd& x);

}  // namespace lyapkit

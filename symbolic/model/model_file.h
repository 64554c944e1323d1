// A model file (SPEC §8) read into Systems: each stage an ExpressionSystem (expressions by
// GiNaC's parser, evaluation on compiled tapes), and their FaultScenario with the jump map.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "lib/model_spec.h"
#include "lib/system.h"
#include "symbolic/model/expression_system.h"
#include "symbolic/taylor_system.h"

namespace lyapkit {

// A period (periodic = { x = P }) is one turn of an angle-like state (2π rad, 360 deg), in the
// state's unit. Below kMinPeriod every state would wrap onto the SEP (cct 0 s, area 0); above
// kMaxPeriod no trajectory turns once, and a wrap in double keeps 10 digits only for |x| within
// 1e6 periods.
inline constexpr double kMinPeriod = 1e-6;
inline constexpr double kMaxPeriod = 1e6;
// A state name, parameter or derived value is at most this long: C99 guarantees 63 significant
// characters of an identifier, and names reach messages, reports and generated headers.
inline constexpr int kMaxNameChars = 63;

class ModelFile {
 public:
  // Reads `path`; each override "KEY=VALUE" sets a parameter before the stages are built.
  // Throws Error "FILE:LINE: KEY: message" for anything read_model_spec rejects, and, before any
  // expression is parsed, for more than kMaxStates states (lib/poly/multi_index.h: every command's
  // bound), a name used twice, not an identifier or longer than kMaxNameChars, a period outside
  // [kMinPeriod, kMaxPeriod], and a formula that expression_text_problem refuses (size, nesting,
  // exponents, functions: symbolic/model/expression_text_internal.h); then for an expression that
  // does not parse or names an unknown symbol, a missing or extra equation (not one per state), a
  // stage or override that sets an unknown parameter, a derived value that is not a real number
  // (is_model_number), no equilibrium found by Newton, a pre- or post-fault equilibrium that is
  // not hyperbolic (lib/system.h: kHyperbolicTolerance), and a post-fault equilibrium whose
  // linearisation is not Hurwitz.
  static ModelFile load(const std::string& path, const std::vector<std::string>& overrides = {});
  static ModelFile from_spec(const ModelSpec& spec, const std::vector<std::string>& overrides = {});

  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  const std::string& source() const { return source_; }
  int dimension() const { return scenario_->dimension(); }
  const FaultScenario& scenario() const { return *scenario_; }
  // The stage's system; Stage::kFault throws Error when the file has no [fault].
  const ExpressionSystem& stage(Stage stage) const;
  // The post-fault stage's Taylor data about its SEP (the input of zubov).
  TaylorSystem taylor(const TaylorOptions& options) const;

 private:
  ModelFile() = default;
  std::string name_, description_, source_;
  std::shared_ptr<const ExpressionSystem> pre_, fault_, post_;
  std::shared_ptr<const FaultScenario> scenario_;
};

}  // namespace lyapkit

#include "solvers/option_words.h"

#include <fmt/format.h>

#include "lib/error.h"

namespace lyapkit {

namespace {

// The value named `word` of the two, `a` (first) or `b`.
template <class T>
T one_of(const std::string& word, const char* first, T a, const char* second, T b,
         const char* where, const char* field) {
  if (word == first) return a;
  if (word == second) return b;
  throw Error(fmt::format("{}: {} must be {} or {}, got '{}'", where, field, first, second, word));
}

}  // namespace

CodegenLanguage codegen_language(const std::string& word, const char* where, const char* field) {
  return one_of(word, "c", CodegenLanguage::kC, "cpp", CodegenLanguage::kCpp, where, field);
}

CodegenPrecision codegen_precision(const std::string& word, const char* where, const char* field) {
  return one_of(word, "double", CodegenPrecision::kDouble, "float", CodegenPrecision::kFloat, where,
                field);
}

EvaluationScheme evaluation_scheme(const std::string& word, const char* where, const char* field) {
  return one_of(word, "horner", EvaluationScheme::kHorner, "horner2",
                EvaluationScheme::kSecondOrderHorner, where, field);
}

ZubovForm zubov_form(const std::string& word, const char* where, const char* field) {
  return one_of(word, "v", ZubovForm::kV, "w", ZubovForm::kW, where, field);
}

Arithmetic zubov_arithmetic(const std::string& word, const char* where, const char* field) {
  return one_of(word, "exact", Arithmetic::kExact, "double", Arithmetic::kDouble, where, field);
}

bool on_off(const std::string& word, const char* where, const char* field) {
  return one_of(word, "on", true, "off", false, where, field);
}

}  // namespace lyapkit

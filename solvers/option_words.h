// The words that name an option's value (SPEC §7): the header generator's language, precision
// and scheme, Zubov's form and arithmetic, and on/off switches. One reader for every front end:
// each names the field as its users know it (`field`: "lang" in Python, "--lang" on the command
// line), and a word that is none of the values throws Error "WHERE: FIELD must be A or B, got
// 'WORD'".
#pragma once

#include <string>

#include "solvers/emit/evaluator_codegen.h"
#include "symbolic/zubov.h"

namespace lyapkit {

// "c" or "cpp".
CodegenLanguage codegen_language(const std::string& word, const char* where, const char* field);
// "double" or "float".
CodegenPrecision codegen_precision(const std::string& word, const char* where, const char* field);
// "horner" or "horner2" (second-order Horner).
EvaluationScheme evaluation_scheme(const std::string& word, const char* where, const char* field);
// "v" (eq. (9)) or "w".
ZubovForm zubov_form(const std::string& word, const char* where, const char* field);
// "exact" or "double".
Arithmetic zubov_arithmetic(const std::string& word, const char* where, const char* field);
// "on" (true) or "off".
bool on_off(const std::string& word, const char* where, const char* field);

}  // namespace lyapkit

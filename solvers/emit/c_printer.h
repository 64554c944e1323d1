// Source printers for the generated evaluator (SPEC §7, STYLE "Generated code"): one printer
// per target language (C99, C++17) over what the C family shares — literals that round-trip,
// Horner expressions, the real type — so the generator (solvers/emit/evaluator_codegen.h) writes
// the same functions in either language without knowing its spelling.
#pragma once

#include <string>
#include <vector>

namespace lyapkit {

enum class CodegenLanguage { kC, kCpp };
enum class CodegenPrecision { kDouble, kFloat };

// The C99 printer writes static functions and constants; the C++17 one puts everything in
// namespace lyapkit::generated (names keep the NAME_ prefix of SPEC §7).
class CFamilyPrinter {
 public:
  CFamilyPrinter(CodegenLanguage language, CodegenPrecision precision)
      : language_(language), precision_(precision) {}

  CodegenPrecision precision() const { return precision_; }
  // "double" or "float".
  const char* real() const;
  // A literal of the real type that reads back to the same value: 17 significant digits
  // for double; for float the value rounded to float, 9 digits and the `f` suffix. Always
  // has a '.' or an exponent ("2.0", "1e-05f"). Throws Error for a value that is not finite.
  std::string literal(double value) const;
  // Σ coeffs[k]·var^k in Horner form, "c0 + var*(c1 + var*(c2))"; an empty string is a zero
  // coefficient and is left out (x2*(x2*c2)), so the rounding is that of the plain Horner
  // loop. All zero: the literal 0.
  std::string horner(const std::string& var, const std::vector<std::string>& coeffs) const;
  // Second-order Horner: E(var²) + var·O(var²), the even and odd coefficients each in Horner
  // form in `var_sq` (a name holding var*var). Half the dependency chain of horner() at the
  // same operation count and the same order of rounding error (≤ 1.5n + 2 roundings per
  // term instead of 2n). Below kMinSecondOrderTerms coefficients it is plain horner().
  static constexpr int kMinSecondOrderTerms = 5;
  std::string horner2(const std::string& var, const std::string& var_sq,
                      const std::vector<std::string>& coeffs) const;
  // True when horner2 on these coefficients uses var_sq.
  static bool uses_square(const std::vector<std::string>& coeffs);

  // Language-specific spelling.
  std::string preamble() const;    // #include of the math header
  std::string open_scope() const;  // "" or "namespace ... {\n"
  std::string close_scope() const;
  // A named compile-time constant of the real type, and the integer constant `name`.
  std::string real_constant(const std::string& name, double value) const;
  std::string int_constant(const std::string& name, int value) const;
  // A named constant array of the real type: "static const double a[2] = {1.0, 2.0};".
  std::string real_array_constant(const std::string& name, const std::vector<double>& values) const;
  // Function head: "static inline double f(double a)" / "inline double f(double a) noexcept".
  std::string function_head(const std::string& result, const std::string& name,
                            const std::string& params) const;
  const char* bool_type() const;                        // "int" / "bool"
  std::string ceil_call(const std::string& arg) const;  // ceil/ceilf / std::ceil
  const char* language_name() const;                    // "C99" / "C++17"
  const char* std_prefix() const;                       // "" / "std::" (memcpy, uint64_t)
  // The unsigned integer type as wide as the real type: "uint64_t" / "std::uint32_t".
  std::string bits_type() const;

 private:
  bool is_c() const { return language_ == CodegenLanguage::kC; }
  CodegenLanguage language_;
  CodegenPrecision precision_;
};

// `text` made safe inside a /* */ comment of C99 and C++17 (generated banners hold model files'
// names and descriptions): no "*/" or "/*" (a blank between), no "??" (a C99 trigraph), no
// backslash (a line splice; written '/'), no control character but '\n' (a blank), no invalid
// UTF-8 byte (written '?'), and no Unicode bidirectional or line-separator control (dropped:
// they can make a comment look like code).
std::string comment_text(const std::string& text);

}  // namespace lyapkit

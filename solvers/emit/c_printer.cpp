#include "solvers/emit/c_printer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "lib/error.h"

namespace lyapkit {

namespace {

// An operand that needs no parentheses after '*': a name or an unsigned literal.
bool is_atom(const std::string& e) {
  return !e.empty() && e.find(' ') == std::string::npos && e.find('*') == std::string::npos &&
         e[0] != '-';
}

std::string parenthesised(const std::string& e) { return is_atom(e) ? e : "(" + e + ")"; }

// The length of the UTF-8 sequence at text[i], or 0 for an invalid one (overlong forms,
// surrogates and code points above U+10FFFF included).
size_t utf8_length(const std::string& text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  const size_t n = b < 0x80                 ? 1
                   : b >= 0xC2 && b <= 0xDF ? 2
                   : b >= 0xE0 && b <= 0xEF ? 3
                   : b >= 0xF0 && b <= 0xF4 ? 4
                                            : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  if ((b == 0xE0 && byte(i + 1) < 0xA0) || (b == 0xED && byte(i + 1) >= 0xA0) ||
      (b == 0xF0 && byte(i + 1) < 0x90) || (b == 0xF4 && byte(i + 1) >= 0x90))
    return 0;
  return n;
}

// U+061C, U+200E, U+200F, U+2028..U+202E and U+2066..U+2069 in UTF-8.
bool is_layout_control(const std::string& sequence) {
  static const std::set<std::string> kControls = {
      "\xD8\x9C",     "\xE2\x80\x8E", "\xE2\x80\x8F", "\xE2\x80\xA8", "\xE2\x80\xA9",
      "\xE2\x80\xAA", "\xE2\x80\xAB", "\xE2\x80\xAC", "\xE2\x80\xAD", "\xE2\x80\xAE",
      "\xE2\x81\xA6", "\xE2\x81\xA7", "\xE2\x81\xA8", "\xE2\x81\xA9"};
  return kControls.count(sequence) > 0;
}

}  // namespace

std::string comment_text(const std::string& text) {
  std::string out;
  const auto put = [&](char c) {
    if (!out.empty() && ((out.back() == '*' && c == '/') || (out.back() == '/' && c == '*') ||
                         (out.back() == '?' && c == '?')))
      out += ' ';
    out += c;
  };
  for (size_t i = 0; i < text.size();) {
    const size_t n = utf8_length(text, i);
    const char c = text[i];
    if (n == 0) {
      put('?');
      ++i;
    } else if (n > 1) {
      const std::string sequence = text.substr(i, n);
      if (!is_layout_control(sequence)) out += sequence;
      i += n;
    } else {
      put(c == '\\' ? '/' : c != '\n' && std::iscntrl(static_cast<unsigned char>(c)) ? ' ' : c);
      ++i;
    }
  }
  return out;
}

const char* CFamilyPrinter::real() const {
  return precision_ == CodegenPrecision::kDouble ? "double" : "float";
}

std::string CFamilyPrinter::literal(double value) const {
  if (!std::isfinite(value))
    throw Error(fmt::format("codegen: cannot print the non-finite constant {}", value));
  const bool is_float = precision_ == CodegenPrecision::kFloat;
  std::string text = is_float
                         ? fmt::format("{:.9g}", static_cast<double>(static_cast<float>(value)))
                         : fmt::format("{:.17g}", value);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  if (is_float) text += "f";
  return text;
}

std::string CFamilyPrinter::horner(const std::string& var,
                                   const std::vector<std::string>& coeffs) const {
  int top = static_cast<int>(coeffs.size()) - 1;
  while (top >= 0 && coeffs[static_cast<size_t>(top)].empty()) --top;
  if (top < 0) return literal(0.0);
  std::string e = coeffs[static_cast<size_t>(top)];
  for (int k = top - 1; k >= 0; --k) {
    const std::string& c = coeffs[static_cast<size_t>(k)];
    e = (c.empty() ? "" : c + " + ") + var + "*" + parenthesised(e);
  }
  return e;
}

bool CFamilyPrinter::uses_square(const std::vector<std::string>& coeffs) {
  int top = static_cast<int>(coeffs.size()) - 1;
  while (top >= 0 && coeffs[static_cast<size_t>(top)].empty()) --top;
  return top + 1 >= kMinSecondOrderTerms;
}

std::string CFamilyPrinter::horner2(const std::string& var, const std::string& var_sq,
                                    const std::vector<std::string>& coeffs) const {
  if (!uses_square(coeffs)) return horner(var, coeffs);
  std::vector<std::string> even, odd;
  for (size_t k = 0; k < coeffs.size(); ++k) (k % 2 ? odd : even).push_back(coeffs[k]);
  const bool has_odd =
      std::any_of(odd.begin(), odd.end(), [](const auto& c) { return !c.empty(); });
  const bool has_even =
      std::any_of(even.begin(), even.end(), [](const auto& c) { return !c.empty(); });
  const std::string o = var + "*" + parenthesised(horner(var_sq, odd));
  if (!has_even) return o;
  const std::string e = horner(var_sq, even);
  return has_odd ? e + " + " + o : e;
}

std::string CFamilyPrinter::bits_type() const {
  return fmt::format("{}uint{}_t", std_prefix(), precision_ == CodegenPrecision::kDouble ? 64 : 32);
}

std::string CFamilyPrinter::preamble() const {
  return is_c() ? "#include <math.h>\n#include <stdint.h>\n#include <string.h>\n"
                : "#include <cmath>\n#include <cstdint>\n#include <cstring>\n";
}

std::string CFamilyPrinter::open_scope() const {
  return is_c() ? "" : "namespace lyapkit::generated {\n";
}

std::string CFamilyPrinter::close_scope() const {
  return is_c() ? "" : "}  // namespace lyapkit::generated\n";
}

std::string CFamilyPrinter::real_constant(const std::string& name, double value) const {
  return fmt::format("{} {} {} = {};\n", is_c() ? "static const" : "inline constexpr", real(), name,
                     literal(value));
}

std::string CFamilyPrinter::int_constant(const std::string& name, int value) const {
  // C: an enumerator, a constant expression that no compiler reports as unused.
  if (is_c()) return fmt::format("enum {{ {} = {} }};\n", name, value);
  return fmt::format("inline constexpr int {} = {};\n", name, value);
}

std::string CFamilyPrinter::real_array_constant(const std::string& name,
                                                const std::vector<double>& values) const {
  std::string list;
  for (size_t k = 0; k < values.size(); ++k) list += (k ? ", " : "") + literal(values[k]);
  return fmt::format("{} {} {}[{}] = {{{}}};\n", is_c() ? "static const" : "inline constexpr",
                     real(), name, values.size(), list);
}

std::string CFamilyPrinter::function_head(const std::string& result, const std::string& name,
                                          const std::string& params) const {
  return fmt::format("{} {} {}({}){}", is_c() ? "static inline" : "inline", result, name, params,
                     is_c() ? "" : " noexcept");
}

const char* CFamilyPrinter::bool_type() const { return is_c() ? "int" : "bool"; }

std::string CFamilyPrinter::ceil_call(const std::string& arg) const {
  const char* ceil = !is_c()                                   ? "std::ceil"
                     : precision_ == CodegenPrecision::kDouble ? "ceil"
                                                               : "ceilf";
  return fmt::format("{}({})", ceil, arg);
}

const char* CFamilyPrinter::language_name() const { return is_c() ? "C99" : "C++17"; }

const char* CFamilyPrinter::std_prefix() const { return is_c() ? "" : "std::"; }

}  // namespace lyapkit

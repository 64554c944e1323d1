#include "lib/number_text.h"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "lib/error.h"

namespace lyapkit {
namespace {

bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// Advances `p` over digits; returns how many.
int skip_digits(const char*& p) {
  int n = 0;
  for (; is_digit(*p); ++p) ++n;
  return n;
}

// [+-]? (digits (. digits?)? | . digits) ([eE] [+-]? digits)?
bool is_decimal(const std::string& text) {
  const char* p = text.c_str();
  if (*p == '+' || *p == '-') ++p;
  int mantissa = skip_digits(p);
  if (*p == '.') {
    ++p;
    mantissa += skip_digits(p);
  }
  if (mantissa == 0) return false;
  if (*p == 'e' || *p == 'E') {
    ++p;
    if (*p == '+' || *p == '-') ++p;
    if (skip_digits(p) == 0) return false;
  }
  return *p == '\0';
}

// Whether the mantissa of a decimal text has a non-zero digit.
bool has_nonzero_digit(const std::string& text) {
  for (char c : text) {
    if (c == 'e' || c == 'E') break;
    if (c >= '1' && c <= '9') return true;
  }
  return false;
}

}  // namespace

double parse_decimal(const std::string& text, const std::string& what) {
  if (!is_decimal(text))
    throw Error(
        fmt::format("{}: expected a decimal number (like 0.36, -2 or 1e-3), got '{}'", what, text));
  const double value = std::strtod(text.c_str(), nullptr);
  if (!std::isfinite(value))
    throw Error(
        fmt::format("{}: '{}' is beyond the range of a double (|x| <= 1.8e308)", what, text));
  if (value == 0 && has_nonzero_digit(text))
    throw Error(fmt::format("{}: '{}' is too small for a double (it underflows to 0)", what, text));
  return value;
}

int parse_integer(const std::string& text, const std::string& what) {
  const char* p = text.c_str();
  if (*p == '+' || *p == '-') ++p;
  if (skip_digits(p) == 0 || *p != '\0')
    throw Error(fmt::format("{}: expected an integer, got '{}'", what, text));
  const char* begin = text.c_str() + (text[0] == '+' ? 1 : 0);
  int value = 0;
  if (std::from_chars(begin, text.c_str() + text.size(), value).ec != std::errc())
    throw Error(fmt::format("{}: '{}' is beyond the range of an integer", what, text));
  return value;
}

std::vector<std::string> split_items(const std::string& text, const std::string& what,
                                     char separator) {
  std::vector<std::string> items;
  std::string::size_type start = 0;
  for (;;) {
    const auto stop = text.find(separator, start);
    items.push_back(
        text.substr(start, stop == std::string::npos ? std::string::npos : stop - start));
    if (items.back().empty())
      throw Error(fmt::format("{}: empty item in '{}' (items are separated by '{}')", what, text,
                              separator));
    if (stop == std::string::npos) return items;
    start = stop + 1;
  }
}

}  // namespace lyapkit

#include "symbolic/model/expression_text_internal.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "lib/error.h"
#include "lib/model_spec.h"
#include "lib/number_text.h"

namespace lyapkit::internal {
namespace {

// The functions a formula may call, by arity: those the expression tape compiles, their
// derivatives too (symbolic/model/expression_tape.cpp), but abs.
const std::map<std::string, int>& functions() {
  static const std::map<std::string, int> table = {
      {"sin", 1},  {"cos", 1},  {"tan", 1},  {"exp", 1},  {"log", 1},  {"sqrt", 1}, {"sinh", 1},
      {"cosh", 1}, {"tanh", 1}, {"asin", 1}, {"acos", 1}, {"atan", 1}, {"atan2", 2}};
  return table;
}

constexpr const char* kFunctionList =
    "sin cos tan exp log sqrt sinh cosh tanh asin acos atan atan2";

struct Refused {
  std::string why;
  size_t at;  // 0-based character
};

// A recursive-descent reading of GiNaC's grammar (ginac/parser: precedence + - < * / < ^),
// computing the digit bound of each operand; its own recursion is bounded by
// kMaxExpressionDepth.
class Reader {
 public:
  explicit Reader(const std::string& text) : text_(text) {}

  void read() {
    expression(0);
    if (!at_end()) fail(fmt::format("unexpected '{}'", shown(peek())));
  }

 private:
  [[noreturn]] void fail(const std::string& why) const { throw Refused{why, pos_}; }

  static std::string shown(char c) {
    return std::isprint(static_cast<unsigned char>(c))
               ? std::string(1, c)
               : fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
  }

  // The next non-blank character ('\0' at the end, and for a NUL byte: at_end tells them apart).
  char peek() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    return pos_ < text_.size() ? text_[pos_] : '\0';
  }

  bool at_end() {
    peek();
    return pos_ >= text_.size();
  }

  void expect(char c) {
    if (peek() != c) fail(fmt::format("expected '{}'", c));
    ++pos_;
  }

  void enter(int depth) const {
    if (depth > kMaxExpressionDepth)
      fail(
          fmt::format("nested deeper than {} (parentheses, calls and signs)", kMaxExpressionDepth));
  }

  long checked(long digits) const {
    if (digits > kMaxExactDigits)
      fail(fmt::format("exact numbers of more than {} digits (GiNaC computes them exactly)",
                       kMaxExactDigits));
    return digits;
  }

  // After a binary operator GiNaC reads a sign as the sign of everything up to the closing
  // parenthesis.
  void no_sign_after(char op) {
    const char c = peek();
    if (c == '+' || c == '-')
      fail(
          fmt::format("a sign right after '{0}' (write x{0}(-y): GiNaC would read the rest of "
                      "the expression as its operand)",
                      op));
  }

  // expression := sign* term (('+' sign* | '-') term)*. A sign after '+' keeps the value
  // (x + (-y + z)), but GiNaC reads the rest of the expression one level deeper.
  long expression(int depth) {
    enter(depth);
    long digits = 0;
    for (bool first = true;; first = false) {
      for (char c = peek(); c == '+' || c == '-'; c = peek()) {
        ++pos_;
        enter(++depth);
      }
      const long t = term(depth);
      digits = first ? t : checked(std::max(digits, t) + 1);
      const char op = peek();
      if (op != '+' && op != '-') return digits;
      ++pos_;
      if (op == '-') no_sign_after('-');
    }
  }

  // term := power (('*' | '/') power)*
  long term(int depth) {
    long digits = power(depth);
    for (char c = peek(); c == '*' || c == '/'; c = peek()) {
      ++pos_;
      no_sign_after(c);
      digits = checked(digits + power(depth));
    }
    return digits;
  }

  // power := primary ('^' exponent)?
  long power(int depth) {
    long digits = primary(depth);
    if (peek() != '^') return digits;
    ++pos_;
    no_sign_after('^');
    digits = checked(digits * exponent());
    if (peek() == '^') fail("a^b^c (write (a^b)^c or a^(b*c))");
    return digits;
  }

  // exponent := number | name | '(' sign? number ('/' number)? ')'; returns the factor of the
  // digits of an exact base.
  long exponent() {
    const auto rule = [&] {
      fail(
          fmt::format("an exponent is a number, a name or a fraction (p/q) of numbers, each at "
                      "most {:g} in magnitude",
                      kMaxExponent));
    };
    const auto bounded = [&] {
      if (!std::isdigit(static_cast<unsigned char>(peek())) && peek() != '.') rule();
      const size_t start = pos_;
      const double p = std::abs(parse_decimal(number(), "exponent"));
      if (p > kMaxExponent) {
        pos_ = start;
        rule();
      }
      return std::max(1L, static_cast<long>(std::ceil(p)));
    };
    if (std::isalpha(static_cast<unsigned char>(peek()))) {
      identifier();
      if (peek() == '(') rule();
      return 1;  // a parameter: a double after substitution; a state: symbolic
    }
    if (peek() != '(') return bounded();
    ++pos_;
    if (peek() == '+' || peek() == '-') ++pos_;
    const long p = bounded();
    if (peek() == '/') {
      ++pos_;
      bounded();
    }
    if (peek() != ')') rule();
    ++pos_;
    return p;
  }

  // primary := number | name | name '(' arguments ')' | '(' expression ')'
  long primary(int depth) {
    const char c = peek();
    if (c == '(') {
      ++pos_;
      const long digits = expression(depth + 1);
      expect(')');
      return digits;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const std::string literal = number();
      // Digits only: an exact integer; with a point or exponent: a double-float.
      return literal.find_first_of(".eE") == std::string::npos ? static_cast<long>(literal.size())
                                                               : 0;
    }
    if (!std::isalpha(static_cast<unsigned char>(c)))
      fail(at_end() ? std::string("unexpected end") : fmt::format("unexpected '{}'", shown(c)));
    const size_t start = pos_;
    const std::string name = identifier();
    if (peek() != '(') return 0;
    const auto it = functions().find(name);
    if (it == functions().end()) {
      pos_ = start;
      fail(name == "abs" ? fmt::format("function 'abs' is not supported: it has no derivative "
                                       "and no Taylor series at 0 (use {})",
                                       kFunctionList)
                         : fmt::format("function '{}' is not supported (use + - * / ^ {})",
                                       message_text(name), kFunctionList));
    }
    ++pos_;
    long digits = 0;
    int arguments = 0;
    do {
      if (arguments > 0) ++pos_;  // the ','
      digits = std::max(digits, expression(depth + 1));
      ++arguments;
    } while (peek() == ',');
    expect(')');
    if (arguments != it->second)
      fail(fmt::format("{} takes {} argument{}, got {}", name, it->second,
                       it->second == 1 ? "" : "s", arguments));
    return digits;
  }

  // GiNaC's identifier: a letter, then letters, digits and '_'.
  std::string identifier() {
    const size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
      ++pos_;
    return text_.substr(start, pos_ - start);
  }

  // GiNaC's number token ([0-9.]+ ([eE] [+-]? [0-9]*)?), read by lib/number_text.h's grammar
  // and refused unless is_model_number: a huge exponent is refused here, before CLN reads it.
  std::string number() {
    if (!std::isdigit(static_cast<unsigned char>(peek())) && peek() != '.')
      fail("expected a number");
    const size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isdigit(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.'))
      ++pos_;
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      while (pos_ < text_.size() && std::isalnum(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }
    const std::string literal = text_.substr(start, pos_ - start);
    double value = NAN;
    try {
      value = parse_decimal(literal, "number");
    } catch (const Error& e) {  // "number: why"
      pos_ = start;
      const std::string why = e.what();
      fail(message_text(why.substr(why.find(": ") + 2), 120));
    }
    if (!is_model_number(value)) {
      pos_ = start;
      fail(fmt::format("the number {} must be {}", message_text(literal), kModelNumberRule));
    }
    return literal;
  }

  const std::string& text_;
  size_t pos_ = 0;
};

}  // namespace

std::string expression_text_problem(const std::string& text) {
  if (text.size() > kMaxExpressionChars)
    return fmt::format("'{}' has {} characters; a formula has at most {}", message_text(text),
                       text.size(), kMaxExpressionChars);
  try {
    Reader(text).read();
  } catch (const Refused& r) {
    return fmt::format("'{}' at character {}: {}", message_text(text), r.at + 1, r.why);
  }
  return "";
}

}  // namespace lyapkit::internal

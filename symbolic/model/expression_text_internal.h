// The text of a formula (a model file's expressions), checked before GiNaC's parser reads it.
// That parser and GiNaC's tree walks recurse once per nesting level (8000 nested parentheses or
// 10 000 unary minus signs overflow the stack), GiNaC computes exact numbers eagerly
// (10^(10^10) digit by digit until GMP runs out of memory) and CLN reads 1e1000000000 by
// computing 10^1000000000; and GiNaC reads a sign after an operator as the sign of the whole
// rest of the expression (x - -y + x is y, 2*-x+1 is 2 - 2x; after '+' that keeps the value).
// Internal to symbolic/.
#pragma once

#include <cstddef>
#include <string>

namespace lyapkit::internal {

// A formula is one line of a hand-written model (the shipped models' longest has 190
// characters); a bound on its size bounds the work of every symbolic step after it.
inline constexpr std::size_t kMaxExpressionChars = 10000;
// Parentheses, function calls and leading signs nested within one another (the shipped
// models nest 6 deep); each level is a few stack frames of GiNaC's recursion and tree walks.
inline constexpr int kMaxExpressionDepth = 100;
// |p| of x^p, and of each integer of x^(p/q): a model's powers are small, and x^p of an exact
// number x has p times its digits.
inline constexpr double kMaxExponent = 100;
// An upper bound of the digits of every exact number GiNaC may compute from the literals
// (a sum adds one digit, a product adds the factors' digits, x^p multiplies them by |p|). A
// model is evaluated in double, whose range ends at 309 digits.
inline constexpr long kMaxExactDigits = 1000;

// The first reason `text` is refused, quoting it ("'TEXT' at character N: why"), or "" when it
// may go to GiNaC's parser. Refused: more than kMaxExpressionChars characters; a character
// outside + - * / ^ ( ) , . _ letters, digits and blanks; a number outside lib/number_text.h's
// grammar or not lib/model_spec.h's is_model_number; a sign after an operator but '+' (write
// 2*(-x)); nesting deeper than kMaxExpressionDepth; an exponent that is not a number, a name
// or a fraction (p/q) of numbers with |p|, |q| <= kMaxExponent; a^b^c; exact numbers beyond
// kMaxExactDigits; a function other than sin cos tan exp log sqrt sinh cosh tanh asin acos
// atan (one argument) and atan2 (two): abs among them, whose derivative GiNaC writes with
// conjugate() and which has no Taylor series at 0.
std::string expression_text_problem(const std::string& text);

}  // namespace lyapkit::internal

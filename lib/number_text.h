// The one number grammar for everything a user types (--set, TOML values, list options such
// as --rf/--phi/--degrees): decimal digits with an optional sign, point and exponent
// ("0.36", "-2", "1e-3", ".5"). No hex, inf/nan, spaces, underscores or empty items.
#pragma once

#include <string>
#include <vector>

namespace lyapkit {

// The value of `text`. Throws Error("WHAT: ...") naming `what` and quoting the text for
// anything outside the grammar, a value beyond the range of double (|x| > 1.8e308) or one
// that underflows to 0 (e.g. 1e-400). Subnormal values are returned as they are; range
// checks belong to whoever uses the number.
double parse_decimal(const std::string& text, const std::string& what);
// An integer [+-]digits that fits in an int; throws Error naming `what` otherwise.
int parse_integer(const std::string& text, const std::string& what);
// `text` split at `separator`; throws Error naming `what` for an empty text or item.
std::vector<std::string> split_items(const std::string& text, const std::string& what,
                                     char separator);

}  // namespace lyapkit

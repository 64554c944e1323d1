// One shape for the text names of enums: a table of {value, name}, and the lookup and the parse
// over it. A concept writes its table once; its name and parse functions are one line each.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "lib/error.h"

namespace lyapkit {

template <class E, std::size_t N>
using EnumNames = std::array<std::pair<E, const char*>, N>;

// The name of `value` in `names`; "?" for a value the table does not list.
template <class E, std::size_t N>
constexpr const char* enum_name(const EnumNames<E, N>& names, E value) {
  for (const auto& [v, name] : names)
    if (v == value) return name;
  return "?";
}

// The value named `text`. Throws Error("WHERE must be a, b or c, got 'TEXT'") for any other text.
template <class E, std::size_t N>
E parse_enum(const EnumNames<E, N>& names, std::string_view text, std::string_view where) {
  std::string choices;
  for (std::size_t k = 0; k < N; ++k) {
    if (text == names[k].second) return names[k].first;
    if (k > 0) choices += k + 1 == N ? " or " : ", ";
    choices += names[k].second;
  }
  throw Error(std::string(where) + " must be " + choices + ", got '" + std::string(text) + "'");
}

}  // namespace lyapkit

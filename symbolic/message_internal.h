// Messages from GiNaC's and CLN's exceptions. Internal to symbolic/.
#pragma once

#include <string>

namespace lyapkit::internal {

// The first line of an exception's what(): GiNaC's messages can span several lines.
inline std::string first_line(const char* message) {
  const std::string text(message);
  return text.substr(0, text.find('\n'));
}

}  // namespace lyapkit::internal

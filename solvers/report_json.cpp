#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "solvers/report_json_internal.h"

namespace lyapkit::internal {

namespace {

template <class Json>
void require_finite(const Json& j, const std::string& path) {
  if (j.is_number_float() && !std::isfinite(j.template get<double>()))
    throw Error(
        fmt::format("result {} is not a finite number ({}); this input lies beyond what "
                    "lyapkit can compute",
                    path.empty() ? "/" : path, j.template get<double>()));
  if (j.is_object())
    for (const auto& [key, value] : j.items()) require_finite(value, path + "/" + key);
  if (j.is_array())
    for (std::size_t k = 0; k < j.size(); ++k) require_finite(j[k], path + "/" + std::to_string(k));
}

template <class Json>
std::string checked_text(const Json& j) {
  require_finite(j, "");
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

std::string json_text(const nlohmann::json& j) { return checked_text(j); }

std::string ordered_json_text(const nlohmann::ordered_json& j) { return checked_text(j); }

}  // namespace lyapkit::internal

// The one way a result's to_json() makes its text (solvers/*_report.cpp): every number finite,
// invalid UTF-8 replaced.
#pragma once

#include <fmt/format.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lyapkit::internal {

// `j` as compact JSON text. Throws Error naming the field (a JSON pointer) of the first number
// that is not finite: a result lyapkit cannot compute is an error, never a silent null.
std::string json_text(const nlohmann::json& j);
// The same, keys in the order they were inserted (a sweep record's, SPEC §9).
std::string ordered_json_text(const nlohmann::ordered_json& j);

// A number or JSON null.
inline nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// A vector's entries as a JSON array.
inline nlohmann::json vector_json(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// fmt `spec` applied to v, or "none": an optional number in a report's text.
inline std::string optional_text(const std::optional<double>& v, const char* spec) {
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string("none");
}

}  // namespace lyapkit::internal

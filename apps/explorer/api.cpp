#include "apps/explorer/api.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "apps/cli/common.h"
#include "apps/explorer/model_folder.h"
#include "apps/explorer/offered_options.h"
#include "lib/error.h"
#include "lib/number_text.h"
#include "lib/poly/polynomial.h"
#include "solvers/domain/coverage.h"
#include "solvers/gfl/ablm.h"
#include "solvers/level/critical_level.h"

namespace lyapkit::explorer {

namespace {

// `text` with every comma-separated item that is a number in lib/number_text.h's grammar
// written as its shortest round-trip decimal; other items (names, ranges like 4:20) as given.
std::string normalise_value(const std::string& text) {
  std::string out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    const std::string item = text.substr(begin, comma - begin);
    try {
      out += fmt::format("{}", parse_decimal(item, "value"));
    } catch (const Error&) {
      out += item;
    }
    if (comma == std::string::npos) break;
    out += ',';
    begin = comma + 1;
  }
  return out;
}

// The region's polyline in absolute coordinates: sep + x along the boundary of {V < level}
// (either sublevel_boundary of solvers/level/critical_level.h).
template <class Function>
nlohmann::json region_json(const Function& V, double level, double sep_delta) {
  nlohmann::json points = nlohmann::json::array();
  for (const Eigen::Vector2d& x : sublevel_boundary(V, level))
    points.push_back({sep_delta + x[0], x[1]});
  return points;
}

// V from the --json `coefficients` of the built-in model ([i, j, value]) or of a 2-state model
// file ([[i, j], value]); empty when the model has another number of states.
std::optional<Polynomial> polynomial_of(const nlohmann::json& coefficients) {
  std::vector<Polynomial::Term> terms;
  int degree = 0;
  for (const auto& t : coefficients) {
    if (t.size() == 3)
      terms.push_back({{t[0].get<int>(), t[1].get<int>()}, t[2].get<double>()});
    else if (t[0].size() == 2)
      terms.push_back({t[0].get<MultiIndex>(), t[1].get<double>()});
    else
      return std::nullopt;
    degree = std::max(degree, total_degree(terms.back().alpha));
  }
  Polynomial V(2, degree);
  for (const Polynomial::Term& t : terms) V.at(t.alpha) = t.value;
  return V;
}

// The built-in model's parameters for the request (Table VI, then each `set`), as the command
// that ran on them read them.
Params builtin_params(const CanonicalRequest& request) {
  cli::CommonOptions common;
  for (const auto& [name, value] : request.options)
    if (name == "set") common.sets.push_back(value);
  return cli::load_params(common);
}

// Adds `region` and `sep_delta` to a zubov or atrm answer (see compute()).
void add_polynomial_region(const CanonicalRequest& request, nlohmann::json& j) {
  const nlohmann::json* level = j.contains("c")       ? &j["c"]
                                : j.contains("level") ? &j["level"]
                                                      : nullptr;
  if (level == nullptr || !j.contains("coefficients")) return;
  const std::optional<Polynomial> V = polynomial_of(j["coefficients"]);
  if (!V) return;
  const double sep_delta =
      j.contains("sep") ? j["sep"][0].get<double>() : GflModel(builtin_params(request)).sep_delta();
  j["sep_delta"] = sep_delta;
  j["region"] =
      level->is_number() ? region_json(*V, level->get<double>(), sep_delta) : nlohmann::json();
}

// Adds `region` and `sep_delta` to an ablm answer: ABLM's V (solvers/gfl/ablm.h, not a
// polynomial) rebuilt for the same parameters and approximation, below its level c.
void add_ablm_region(const CanonicalRequest& request, nlohmann::json& j) {
  const GflModel model(builtin_params(request));
  const AblmFunction V(model.stage(Stage::kPostFault), model.sep_delta(),
                       ablm_approximation(j["approx"].get<std::string>(), "ablm", "approx"));
  j["sep_delta"] = model.sep_delta();
  j["region"] = region_json(std::function<double(const Eigen::Vector2d&)>(
                                [&V](const Eigen::Vector2d& x) { return V.value(x); }),
                            j["c"].get<double>(), model.sep_delta());
}

// The header `codegen` writes into the private folder `scratch`, read back.
Response codegen_header(const CanonicalRequest& request, const CommandRunner& run,
                        const std::filesystem::path& scratch) {
  const std::filesystem::path file = scratch / "header.h";
  std::vector<std::string> args = request.arguments();
  args.push_back("--out=" + file.string());
  const nlohmann::json j = run(args);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  Response r;
  r.content_type = "text/x-c; charset=utf-8";  // small: compressed when the browser accepts
  r.body = text.str();
  r.filename = j["name"].get<std::string>() + ".h";
  return r;
}

}  // namespace

Response error_response(const ApiError& error) {
  Response r;
  r.status = error.status;
  r.body = nlohmann::json{{"error", error.message}, {"status", error.status}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

std::string CanonicalRequest::key() const {
  std::string k = command;
  for (const auto& [name, value] : options)
    k += fmt::format(" {}:{}{}:{}", name.size(), name, value.size(), value);
  return k + fmt::format(" {}:{}", revision.size(), revision);
}

std::vector<std::string> CanonicalRequest::arguments() const {
  std::vector<std::string> args = {command, "--json"};
  for (const auto& [name, value] : options)
    args.push_back(value.empty() ? "--" + name : "--" + name + "=" + value);
  return args;
}

CanonicalRequest canonical_request(const std::string& command, const QueryParams& params,
                                   const std::filesystem::path& models_folder) {
  const auto& names = api_commands();
  if (std::find(names.begin(), names.end(), command) == names.end()) {
    throw ApiError{400, fmt::format("unknown API command '{}' (commands: {})", command,
                                    fmt::join(names, ", "))};
  }
  const std::vector<OfferedOption>& offered = offered_options(command);
  std::map<std::string, std::string> options, sets;
  std::string revision;
  for (const auto& [name, value] : params) {
    const auto option = std::find_if(offered.begin(), offered.end(),
                                     [&](const OfferedOption& o) { return o.name == name; });
    if (option == offered.end()) {
      std::vector<std::string> list;
      for (const OfferedOption& o : offered) list.push_back(o.name);
      throw ApiError{400,
                     fmt::format("{}: option '{}' is not offered by the API ({})", command, name,
                                 list.empty() ? "it takes no options"
                                              : fmt::format("options: {}", fmt::join(list, ", ")))};
    }
    if (option->flag && !value.empty())
      throw ApiError{400, fmt::format("{}: option '{}' is a flag and takes no value, got '{}'",
                                      command, name, value)};
    if (!option->flag && value.empty())
      throw ApiError{400,
                     fmt::format("{}: option '{}' needs a value ({}=VALUE)", command, name, name)};
    if (name == "set") {
      const std::size_t eq = value.find('=');
      if (eq == std::string::npos || eq == 0)
        throw ApiError{400, fmt::format("{}: set: expected KEY=VALUE, got '{}'", command, value)};
      sets[value.substr(0, eq)] = normalise_value(value.substr(eq + 1));
      continue;
    }
    std::string canonical = normalise_value(value);
    if (name == "model") {
      RequestedModel model = resolve_model(command, value, models_folder);
      canonical = std::move(model.argument);
      revision = std::move(model.revision);
    }
    if (!options.emplace(name, canonical).second)
      throw ApiError{400, fmt::format("{}: option '{}' is given twice", command, name)};
  }
  CanonicalRequest request{command, {options.begin(), options.end()}, revision};
  for (const auto& [key, v] : sets) request.options.emplace_back("set", key + "=" + v);
  std::stable_sort(request.options.begin(), request.options.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return request;
}

void record_answer(const CanonicalRequest& request, const Response& response) {
  if (request.command != "zubov" || response.status != 200) return;
  const nlohmann::json j = nlohmann::json::parse(response.body);
  if (!j.contains("trm_area")) return;  // a model file's answer
  if (j["trm_area"].is_number())
    return record_exact_domain_area(builtin_params(request), {j["trm_area"].get<double>(), ""});
  // No area: coverage() wrote down why, after this prefix (solvers/domain/coverage.cpp).
  const std::string prefix = "no coverage: ", note = j["coverage_note"].get<std::string>();
  if (note.rfind(prefix, 0) == 0)
    record_exact_domain_area(builtin_params(request), {std::nullopt, note.substr(prefix.size())});
}

Response compute(const CanonicalRequest& request, const CommandRunner& run,
                 const std::filesystem::path& scratch) {
  try {
    if (request.command == "codegen") return codegen_header(request, run, scratch);
    nlohmann::json j = run(request.arguments());
    if (request.command == "zubov" || request.command == "atrm") add_polynomial_region(request, j);
    if (request.command == "ablm") add_ablm_region(request, j);
    Response r;
    r.body = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return r;
  } catch (const Error& e) {
    throw ApiError{400, e.what()};
  }
}

}  // namespace lyapkit::explorer

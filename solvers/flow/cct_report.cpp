#include "solvers/flow/cct_report.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "lib/gfl/paper_reference.h"
#include "solvers/report_json_internal.h"

namespace lyapkit {

namespace {

nlohmann::json number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json result_json(const CctResult& r) {
  return {{"cct", number(r.cct)},
          {"bracket", {r.stable_tc, r.cct ? nlohmann::json(r.unstable_tc) : nlohmann::json()}},
          {"switching_jumps", r.switching_jumps},
          {"simulations", r.simulations},
          {"message", r.message},
          {"seconds", r.seconds}};
}

nlohmann::json case_json(const CctCase& c) {
  nlohmann::json j = result_json(c.result);
  j["rf_ohm"] = c.rf_ohm;
  if (c.paper_cct) j["paper_cct"] = *c.paper_cct;
  return j;
}

std::string table_row(const CctCase& c) {
  const CctResult& r = c.result;
  const std::string cct = r.cct ? fmt::format("{:.5f}", *r.cct) : std::string("none");
  const std::string bracket = r.cct ? fmt::format("[{:.6f}, {:.6f}]", r.stable_tc, r.unstable_tc)
                                    : fmt::format("stable to {:g}", r.stable_tc);
  std::string paper = "-", diff = "-";
  if (c.paper_cct && r.cct) {
    paper = fmt::format("{:.4f}", *c.paper_cct);
    diff = fmt::format("{:+.2f}", 100.0 * (*r.cct - *c.paper_cct) / *c.paper_cct);
  }
  return fmt::format("{:>8g} {:>10} {:>22} {:>8} {:>10} {:>8}\n", c.rf_ohm, cct, bracket,
                     r.simulations, paper, diff);
}

}  // namespace

std::string CctResult::to_json() const { return internal::json_text(result_json(*this)); }

std::string CctResult::report() const {
  if (cct)
    return fmt::format("CCT = {:.5f} s, bracket [{:.6f}, {:.6f}] s, {} simulations\n", *cct,
                       stable_tc, unstable_tc, simulations);
  return fmt::format("no CCT: {} ({} simulations)\n", message, simulations);
}

std::string CctReport::to_json() const {
  nlohmann::json j;
  if (model) {
    j = result_json(cases.at(0).result);
    j["model"] = model->name;
    j["source"] = model->source;
    j["states"] = model->states;
  } else if (cases.size() == 1) {
    j = case_json(cases[0]);
  } else {
    j = {{"results", nlohmann::json::array()}};
    for (const CctCase& c : cases) j["results"].push_back(case_json(c));
  }
  return internal::json_text(j);
}

std::string CctReport::report() const {
  if (model)
    return fmt::format("Real CCT by simulation of model {} ({} states), {}, bisection to {:g} s\n",
                       model->name, model->states,
                       model->has_jump
                           ? fmt::format("switching jumps {}", switching_jumps ? "on" : "OFF")
                           : std::string("no jump map (states continuous at the switches)"),
                       tolerance) +
           cases.at(0).result.report();
  std::string text = fmt::format(
      "Real CCT by simulation (SPEC §3), switching jumps {}, bisection to {:g} s\n"
      "{:>8} {:>10} {:>22} {:>8} {:>10} {:>8}\n{:>8} {:>10} {:>22} {:>8} {:>10} {:>8}\n",
      switching_jumps ? "on" : "OFF", tolerance, "R_f", "CCT", "bracket", "sims", "paper", "diff",
      "ohm", "s", "s", "", "s", "%");
  for (const CctCase& c : cases) text += table_row(c);
  return text;
}

CctCase gfl_cct_case(const Params& params, const CctOptions& options) {
  CctCase c;
  c.rf_ohm = params.Rf_ohm;
  const int k = paper::fault_index(params.Rf_ohm);
  if (k >= 0 && paper::is_table_vi(params) && options.switching_jumps)
    c.paper_cct = paper::kRealCct[static_cast<size_t>(k)];
  return c;
}

}  // namespace lyapkit

#include "solvers/methods/zubov_report.h"

#include <fmt/format.h>

#include <iterator>
#include <nlohmann/json.hpp>

#include "solvers/report_json_internal.h"
#include "solvers/state_fields.h"

namespace lyapkit {

namespace {

const char* form_text(ZubovForm form) { return form == ZubovForm::kW ? "w" : "v"; }
const char* arithmetic_text(Arithmetic a) { return a == Arithmetic::kDouble ? "double" : "exact"; }

// fmt `spec` applied to v, or "none".
std::string optional_text(const std::optional<double>& v, const char* spec) {
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string("none");
}

// The coverage line of a model file's figures.
std::string coverage_text(const ModelFile& model, const ZubovAssessmentN& a) {
  if (!a.coverage.value) return a.coverage.note;
  if (model.dimension() == 2)
    return fmt::format("{:.1f}% of the exact domain's area ({}; the region's {:.6g}{})",
                       100 * *a.coverage.value, a.reference_method, *a.area,
                       unit_suffix(volume_unit(model.stage(Stage::kPostFault))));
  return fmt::format("{:.1f}% of the settled reference points ({}; {} of {} settled)",
                     100 * *a.coverage.value, a.reference.method, a.reference.settled_count,
                     a.reference.count);
}

// eCCT of the figures at one level ("-" without them).
std::string ecct_text(const std::optional<ZubovAssessmentN>& a) {
  return a && a->ecct ? optional_text(a->ecct->ecct, "{:.5f} s") : std::string("-");
}

// The first line: the model, its states, φ, the form and the arithmetic.
std::string title(const ZubovLyapunovN& build, const ZubovLyapunovNOptions& options,
                  const ModelFile& model) {
  const auto& states = model.scenario().stage(Stage::kPostFault).states();
  const std::string state_text = state_list_text(states);
  std::string phi_text;
  for (double q : build.phi) phi_text += fmt::format("{}{:g}", phi_text.empty() ? "" : ", ", q);
  return fmt::format(
      "Zubov V^(M) of model {} ({} states: {}), phi = ({}), form {}, {} arithmetic\n", model.name(),
      states.size(), state_text, phi_text, form_text(options.form),
      arithmetic_text(options.arithmetic));
}

// The certified level's lines: c, coverage and, with a [fault] stage, eCCT against the real CCT.
void certified_lines(std::string& out, const ZubovAssessmentFile& a, const ModelFile& model) {
  const auto o = std::back_inserter(out);
  const std::optional<ZubovAssessmentN>& certified = a.certified;
  const bool fault = model.scenario().has_fault();
  fmt::format_to(o, "c             {}  (certified: {})\n",
                 a.certificate ? optional_text(a.certificate->c_certified, "{:.6f}") : "-",
                 a.certificate_message);
  fmt::format_to(o, "coverage      {}\n", certified ? coverage_text(model, *certified) : "-");
  if (fault) {
    fmt::format_to(o, "eCCT          {}\n", ecct_text(certified));
    fmt::format_to(o, "real CCT      {}\n",
                   a.sampled.ecct ? optional_text(a.sampled.ecct->cct, "{:.5f} s") : "-");
    const std::optional<EcctResult>& ce = certified ? certified->ecct : std::nullopt;
    fmt::format_to(o, "error         {} %\n",
                   ce && ce->error ? fmt::format("{:+.3f}", 100 * *ce->error) : "-");
  }
  fmt::format_to(o, "conservative  {}\n",
                 !fault             ? "- (the model has no [fault] stage: no CCT)"
                 : a.conservative() ? "yes"
                                    : "no" + (certified && certified->ecct
                                                  ? " (" + certified->ecct->message + ")"
                                                  : std::string(" (no certified level)")));
}

}  // namespace

std::string to_json(const ZubovLyapunovN& build, const ZubovLyapunovNOptions& options,
                    const ZubovAssessmentFile& a, const ModelFile& model) {
  nlohmann::json terms = nlohmann::json::array();
  for (const auto& t : build.zu.V.terms()) terms.push_back({t.alpha, t.value});
  const Eigen::VectorXd& sep = model.scenario().post_fault_equilibrium();
  nlohmann::json j = nlohmann::json::parse(to_json(a, model, build.level));
  j.update({{"model", model.name()},
            {"sep", std::vector<double>(sep.data(), sep.data() + sep.size())},
            {"degree", options.degree},
            {"phi", build.phi},
            {"form", form_text(options.form)},
            {"arithmetic", arithmetic_text(options.arithmetic)},
            {"zubov_status", build.zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned"},
            {"coefficients", terms}});
  add_state_fields(j, model.scenario().stage(Stage::kPostFault).states());
  return internal::json_text(j);
}

std::string report(const ZubovLyapunovN& build, const ZubovLyapunovNOptions& options,
                   const ZubovAssessmentFile& a, const ModelFile& model, double seconds) {
  std::string out = title(build, options, model);
  const auto o = std::back_inserter(out);
  const CriticalLevelResult& level = build.level;
  fmt::format_to(o, "degree        {}\n", options.degree);
  certified_lines(out, a, model);
  fmt::format_to(o, "sampled c     {}  ({}; checked on rays, not proved)\n",
                 optional_text(level.c, "{:.6f}"), critical_level_status_name(level.status));
  fmt::format_to(o, "              {}\n", level.message);
  fmt::format_to(o, "sampled cover {}\n", coverage_text(model, a.sampled));
  if (model.scenario().has_fault()) fmt::format_to(o, "sampled eCCT  {}\n", ecct_text(a.sampled));
  fmt::format_to(o, "seconds       {:.2f}\n", seconds);
  if (build.zu.status != ZubovStatus::kOk) fmt::format_to(o, "warning: {}\n", build.zu.message);
  return out;
}

}  // namespace lyapkit

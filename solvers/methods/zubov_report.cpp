#include "solvers/methods/zubov_report.h"

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>

#include "lib/gfl/paper_reference.h"
#include "lib/stopwatch.h"
#include "solvers/report_json_internal.h"
#include "solvers/state_fields.h"

namespace lyapkit {

namespace {

const char* form_text(ZubovForm form) { return form == ZubovForm::kW ? "w" : "v"; }
const char* arithmetic_text(Arithmetic a) { return a == Arithmetic::kDouble ? "double" : "exact"; }

using internal::optional_text;

// The coverage line of a model file's figures.
std::string coverage_text(const ModelFile& model, const ZubovAssessment& a,
                          const ZubovLevelFigures& f) {
  if (!f.coverage.value) return f.coverage.note;
  if (model.dimension() == 2)
    return fmt::format("{:.1f}% of the exact domain's area ({}; the region's {:.6g}{})",
                       100 * *f.coverage.value, *a.reference_method, *f.area,
                       unit_suffix(volume_unit(model.stage(Stage::kPostFault))));
  return fmt::format("{:.1f}% of the settled reference points ({}; {} of {} settled)",
                     100 * *f.coverage.value, a.sample.method, a.sample.settled_count,
                     a.sample.count);
}

// eCCT of the figures at one level ("-" without them).
std::string ecct_text(const std::optional<ZubovLevelFigures>& f) {
  return f && f->e ? optional_text(f->e->ecct, "{:.5f} s") : std::string("-");
}

// The first line: the model, its states, φ, the form and the arithmetic.
std::string title(const ZubovLyapunov& build, const ZubovLyapunovOptions& options,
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
void certified_lines(std::string& out, const ZubovAssessment& a, const ModelFile& model) {
  const auto o = std::back_inserter(out);
  const std::optional<ZubovLevelFigures>& certified = a.certified;
  const bool fault = model.scenario().has_fault();
  fmt::format_to(o, "c             {}  (certified: {})\n",
                 a.certificate ? optional_text(a.certificate->c_certified, "{:.6f}") : "-",
                 a.certificate_message);
  fmt::format_to(o, "coverage      {}\n", certified ? coverage_text(model, a, *certified) : "-");
  if (fault) {
    fmt::format_to(o, "eCCT          {}\n", ecct_text(certified));
    fmt::format_to(o, "real CCT      {}\n",
                   a.sampled.e ? optional_text(a.sampled.e->cct, "{:.5f} s") : "-");
    const std::optional<EcctResult>& ce = certified ? certified->e : std::nullopt;
    fmt::format_to(o, "error         {} %\n",
                   ce && ce->error ? fmt::format("{:+.3f}", 100 * *ce->error) : "-");
  }
  fmt::format_to(o, "conservative  {}\n",
                 !fault ? "- (the model has no [fault] stage: no CCT)"
                 : a.conservative()
                     ? "yes"
                     : "no" + (certified && certified->e ? " (" + certified->e->message + ")"
                                                         : std::string(" (no certified level)")));
}

// A level's eCCT figures; empty ones without.
const EcctResult& ecct_of(const ZubovLevelFigures& f) {
  static const EcctResult none;
  return f.e ? *f.e : none;
}

// One row's fields of the built-in's JSON; V's terms with `coefficients`.
nlohmann::json row_json(const ZubovRows& run, const ZubovRow& r, bool coefficients) {
  nlohmann::json j = nlohmann::json::parse(r.a.to_json());
  j.update({{"degree", r.degree},
            {"phi", r.phi},
            {"phi_terms", run.phi_terms},
            {"form", form_text(run.form)},
            {"arithmetic", arithmetic_text(run.arithmetic)},
            {"zubov_status", r.zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned"},
            {"seconds", r.seconds}});
  if (run.form == ZubovForm::kW && r.a.certified) j["c_v"] = 1.0 - std::exp(-*r.a.certified->c);
  if (coefficients) {
    nlohmann::json terms = nlohmann::json::array();
    for (const auto& t : r.zu.V.terms()) terms.push_back({t.alpha[0], t.alpha[1], t.value});
    j["coefficients"] = terms;
  }
  return j;
}

// The lines of one degree: both levels' figures, the paper's eCCT where it has one.
void row_lines(std::string& out, const ZubovRows& run, const ZubovRow& r) {
  const auto o = std::back_inserter(out);
  const ZubovLevelFigures cert = r.a.certified.value_or(ZubovLevelFigures{});
  const ZubovLevelFigures& sampled = r.a.sampled;
  const CriticalLevelResult& level = r.a.level;
  const EcctResult& ce = ecct_of(cert);
  const auto area_text = [&](const ZubovLevelFigures& f) {
    return fmt::format(
        "{} rad^2/s ({} of the exact domain's {} rad^2/s)", optional_text(f.area, "{:.4f}"),
        f.coverage.value ? fmt::format("{:.1f}%", 100 * *f.coverage.value) : f.coverage.note,
        optional_text(run.exact.area, "{:.4f}"));
  };
  fmt::format_to(o, "degree        {}\n", r.degree);
  fmt::format_to(o, "c             {}  (certified: {})\n", optional_text(cert.c, "{:.6f}"),
                 r.a.certificate_message);
  fmt::format_to(o, "area          {}\n", cert.c ? area_text(cert) : "-");
  fmt::format_to(o, "eCCT          {}\n", optional_text(ce.ecct, "{:.5f} s"));
  fmt::format_to(o, "real CCT      {}\n", optional_text(ecct_of(sampled).cct, "{:.5f} s"));
  fmt::format_to(o, "error         {} %\n",
                 ce.error ? fmt::format("{:+.3f}", 100 * *ce.error) : "-");
  fmt::format_to(o, "conservative  {}\n",
                 r.a.conservative() ? "yes"
                 : cert.c           ? "no (" + ce.message + ")"
                                    : "no (no certified level)");
  fmt::format_to(o, "sampled c     {}  ({}; checked on rays, not proved)\n",
                 optional_text(level.c, "{:.6f}"), critical_level_status_name(level.status));
  fmt::format_to(o, "              {}\n", level.message);
  fmt::format_to(o, "sampled area  {}\n", level.c ? area_text(sampled) : "-");
  fmt::format_to(o, "sampled eCCT  {}\n", optional_text(ecct_of(sampled).ecct, "{:.5f} s"));
  const int k = paper::fault_index(run.params.Rf_ohm);
  if (k >= 0 && paper::is_table_vi(run.params) && r.degree == 16)
    fmt::format_to(o, "paper eCCT    {:.4f} s (Table III)\n",
                   paper::kZubovCct[static_cast<size_t>(k)]);
  fmt::format_to(o, "seconds       {:.2f}\n", run.seconds);
  if (r.zu.status != ZubovStatus::kOk) fmt::format_to(o, "warning: {}\n", r.zu.message);
}

// The table of a degree sweep, one row each.
void table_lines(std::string& out, const std::vector<ZubovRow>& rows) {
  const auto o = std::back_inserter(out);
  fmt::format_to(o, "{:>6} {:>10} {:>10} {:>10} {:>8} {:>10} {:>10} {:>9} {:>6} {:>8}\n", "M",
                 "c certif.", "c sampled", "area", "cover", "eCCT", "CCT", "error", "cons", "time");
  fmt::format_to(o, "{:>6} {:>10} {:>10} {:>10} {:>8} {:>10} {:>10} {:>9} {:>6} {:>8}\n", "", "",
                 "", "rad^2/s", "%", "s", "s", "%", "", "s");
  for (const auto& r : rows) {
    const ZubovLevelFigures cert = r.a.certified.value_or(ZubovLevelFigures{});
    const EcctResult& ce = ecct_of(cert);
    fmt::format_to(o, "{:>6} {:>10} {:>10} {:>10} {:>8} {:>10} {:>10} {:>9} {:>6} {:>8.2f}\n",
                   r.degree, optional_text(cert.c, "{:.5f}"), optional_text(r.a.level.c, "{:.5f}"),
                   optional_text(cert.area, "{:.3f}"),
                   cert.coverage.value ? fmt::format("{:.1f}", 100 * *cert.coverage.value) : "-",
                   optional_text(ce.ecct, "{:.5f}"),
                   optional_text(ecct_of(r.a.sampled).cct, "{:.5f}"),
                   ce.error ? fmt::format("{:+.3f}", 100 * *ce.error) : "-",
                   r.a.conservative() ? "yes" : "no", r.seconds);
  }
  out +=
      "(c certif., area, cover, eCCT, error, cons: at the certified level; c sampled: "
      "checked on rays, not proved)\n";
}

}  // namespace

std::string ZubovModelRun::to_json() const {
  nlohmann::json terms = nlohmann::json::array();
  for (const auto& t : build.zu.V.terms()) terms.push_back({t.alpha, t.value});
  const Eigen::VectorXd& sep = model.scenario().post_fault_equilibrium();
  nlohmann::json j = nlohmann::json::parse(a.to_json());
  j.update({{"model", model.name()},
            {"sep", std::vector<double>(sep.data(), sep.data() + sep.size())},
            {"degree", options.degree},
            {"phi", build.phi},
            {"form", form_text(options.form)},
            {"arithmetic", arithmetic_text(options.arithmetic)},
            {"zubov_status", build.zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned"},
            {"coefficients", terms},
            {"seconds", seconds}});
  add_state_fields(j, model.scenario().stage(Stage::kPostFault).states());
  return internal::json_text(j);
}

std::string ZubovModelRun::report() const {
  std::string out = title(build, options, model);
  const auto o = std::back_inserter(out);
  const CriticalLevelResult& level = build.level;
  fmt::format_to(o, "degree        {}\n", options.degree);
  certified_lines(out, a, model);
  fmt::format_to(o, "sampled c     {}  ({}; checked on rays, not proved)\n",
                 optional_text(level.c, "{:.6f}"), critical_level_status_name(level.status));
  fmt::format_to(o, "              {}\n", level.message);
  fmt::format_to(o, "sampled cover {}\n", coverage_text(model, a, a.sampled));
  if (a.fault) fmt::format_to(o, "sampled eCCT  {}\n", ecct_text(a.sampled));
  fmt::format_to(o, "seconds       {:.2f}\n", seconds);
  if (build.zu.status != ZubovStatus::kOk) fmt::format_to(o, "warning: {}\n", build.zu.message);
  return out;
}

ZubovModelRun zubov_model_run(const ModelFile& model, const ZubovLyapunovOptions& options,
                              const ZubovAssessmentOptions& assessment,
                              const std::function<void(const std::string&)>& progress) {
  const Stopwatch clock;
  ZubovModelRun run{
      model, options, build_zubov_lyapunov(model.scenario(), options, "zubov", progress), {}, 0};
  if (progress) {
    progress(fmt::format("M = {}: c found, estimating the CCT and the coverage", options.degree));
    if (assessment.prove) progress("proving the region with interval arithmetic");
  }
  run.a = assess_zubov(model.scenario(), run.build, assessment);
  run.seconds = clock.seconds();
  return run;
}

std::string to_json(const ZubovRows& run) {
  const PhiTuningResult* t = run.tuned ? &*run.tuned : nullptr;
  const nlohmann::json tuning =
      t ? nlohmann::json{{"phi", t->q}, {"trials", t->evaluations}, {"message", t->message}}
        : nlohmann::json(nullptr);
  if (run.rows.size() == 1) {
    nlohmann::json j = row_json(run, run.rows[0], true);
    j["rf_ohm"] = run.params.Rf_ohm;
    j["trm_area"] = internal::optional_json(run.exact.area);
    j["tuned_phi"] = tuning;
    j["seconds"] = run.seconds;
    return internal::json_text(j);
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : run.rows) list.push_back(row_json(run, r, false));
  return internal::json_text({{"rf_ohm", run.params.Rf_ohm},
                              {"rows", list},
                              {"trm_area", internal::optional_json(run.exact.area)},
                              {"tuned_phi", tuning},
                              {"seconds", run.seconds}});
}

std::string report(const ZubovRows& run) {
  const std::array<double, 3>& phi = run.rows.front().phi;
  std::string out = fmt::format(
      "Zubov V^(M), phi = ({:g}, {:g}, {:g}){}, form {}, {} arithmetic, R_f = {:g} ohm\n", phi[0],
      phi[1], phi[2], run.tuned ? " (tuned: " + run.tuned->message + ")" : "", form_text(run.form),
      arithmetic_text(run.arithmetic), run.params.Rf_ohm);
  if (run.rows.size() == 1)
    row_lines(out, run, run.rows[0]);
  else
    table_lines(out, run.rows);
  return out;
}

}  // namespace lyapkit

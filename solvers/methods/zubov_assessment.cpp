#include "solvers/methods/zubov_assessment.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "lib/gfl/gfl_system.h"
#include "lib/lyapunov_region.h"
#include "lib/poly/two_variable_internal.h"

namespace lyapkit {

namespace {

// What a certificate with a certified level proved.
std::string proof_summary(const CertifyResult& r) {
  return fmt::format("Arb interval proof: {} level proofs, B = {} cells, {} boxes", r.proofs,
                     r.best.cells.count(), r.best.boxes);
}

ZubovLevelFigures figures_at(const GflModel& model, const Polynomial2& V, double c,
                             const CctResult& real, const ExactArea& exact,
                             const ZubovAssessmentOptions& options) {
  ZubovLevelFigures f;
  f.c = c;
  const ScalarField field = [&V](const Vec2& x) { return V.value(x[0], x[1]); };
  f.e = compare_with_real_cct(
      estimated_cct(gfl_scenario(model), EcctRegion::level_crossing(field, c), options.ecct), real,
      below_level(c), options.ecct);
  f.area = sublevel_area(graded(V), c, options.area);
  f.coverage = coverage(*f.area, exact);
  return f;
}

nlohmann::json number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json figures_json(const ZubovLevelFigures& f) {
  return {{"ecct", number(f.e.ecct)},
          {"error", number(f.e.error)},
          {"ecct_message", f.e.message},
          {"area", number(f.area)},
          {"coverage", number(f.coverage.value)},
          {"coverage_note", f.coverage.note}};
}

}  // namespace

ZubovAssessment assess_zubov(const GflModel& model, const ZubovLyapunov& build,
                             const ExactArea& exact, const ZubovAssessmentOptions& options) {
  ZubovAssessment a;
  a.proved = options.prove;
  a.certificate_message = options.prove ? "no sampled level to prove"
                                        : "not proved: the sampled figures were asked for";
  a.certified.e.message = a.certified.coverage.note = "no certified level";
  if (!build.level.c) return a;
  options.ecct.validate("zubov");
  const CctResult real = real_cct(gfl_scenario(model), options.ecct.cct);
  const Polynomial2 V = dense2(build.zu.V, "zubov");
  a.sampled = figures_at(model, V, *build.level.c, real, exact, options);
  if (!options.prove) return a;
  CertifyOptions co = options.certify;
  co.estimate_cct = false;  // the figures below hold it
  a.certificate = certify(gfl_scenario(model), build.zu.V, *build.level.c, co);
  const CertifyResult& r = *a.certificate;
  if (!r.c_certified) {
    a.certificate_message = r.message;
    return a;
  }
  a.certified = figures_at(model, V, *r.c_certified, real, exact, options);
  a.certificate_message = proof_summary(r);
  return a;
}

std::string to_json(const ZubovAssessment& a, const CriticalLevelResult& level) {
  nlohmann::json sampled = figures_json(a.sampled);
  sampled.update({{"c", number(level.c)},
                  {"x_star", {level.x_star[0], level.x_star[1]}},
                  {"check_passed", level.verified},
                  {"level_status", critical_level_status_name(level.status)},
                  {"level_message", level.message},
                  {"note", "checked on rays and samples, not proved"}});
  nlohmann::json j = figures_json(a.certified);
  j.update({{"decision", a.proved ? "certified" : "sampled"},
            {"certified", a.certified.c.has_value()},
            {"c", number(a.certified.c)},
            {"certificate_message", a.certificate_message},
            {"cct", number(a.sampled.e.cct)},
            {"conservative", a.conservative()},
            {"sampled", sampled},
            {"certify", a.certificate ? nlohmann::json::parse(to_json(*a.certificate))
                                      : nlohmann::json(nullptr)}});
  return j.dump();
}

}  // namespace lyapkit

namespace lyapkit {

namespace {

nlohmann::json figures_json(const ZubovAssessmentN& a, bool fault) {
  const std::optional<EcctResult>& e = a.ecct;
  return {{"ecct", e ? number(e->ecct) : nullptr},
          {"error", e ? number(e->error) : nullptr},
          {"ecct_message", e       ? e->message
                           : fault ? "no level"
                                   : "the model has no [fault] stage"},
          {"coverage", number(a.coverage.value)},
          {"coverage_note", a.coverage.note}};
}

// What a model's coverage is of: for 2 states the exact domain (TRM) and its area, for more the
// simulated sample.
nlohmann::json reference_json(const ZubovAssessmentN& a) {
  if (!a.reference.count)
    return {{"method", a.reference_method},
            {"area", number(a.exact.area)},
            {"region_area", number(a.area)}};
  return {{"method", a.reference.method},
          {"points", a.reference.count},
          {"settled", a.reference.settled_count}};
}

}  // namespace

ZubovAssessmentN assess_zubov(const ModelFile& model, const ZubovLyapunov& build,
                              const ZubovAssessmentNOptions& options,
                              const std::optional<EcctRegion>& ecct_region) {
  const FaultScenario& scenario = model.scenario();
  const System& post = scenario.stage(Stage::kPostFault);
  ZubovAssessmentN a;
  a.verdict = build.verdict();
  if (a.verdict.verified && scenario.has_fault()) {
    a.ecct = ecct(scenario,
                  ecct_region ? *ecct_region
                              : sampled_ecct_region(scenario, build.zu.V, *build.level.c,
                                                    options.region.radius),
                  options.ecct);
    a.verdict = build.verdict(a.ecct->conservative);
  }
  if (model.dimension() == 2) {
    a.exact = exact_domain_area(scenario);
    a.reference_method = a.exact.area
                             ? fmt::format(
                                   "exact domain by trajectory reversing (TRM): area {:.6g}"
                                   "{} in its default box",
                                   *a.exact.area, unit_suffix(volume_unit(post)))
                             : "exact domain by trajectory reversing (TRM): not resolved";
    if (!build.level.c) {
      a.coverage.note = "no critical level";
      return a;
    }
    a.area = sublevel_area(build.zu.V, *build.level.c, options.region);
    a.coverage = coverage(*a.area, a.exact);
    return a;
  }
  a.reference = sample_reference_domain(post, scenario.post_fault_equilibrium(), options.reference);
  a.reference_method = a.reference.method;
  if (!build.level.c) {
    a.coverage.note = "no critical level";
    return a;
  }
  // Not wrapped: the reference counts a point settling on the SEP shifted by a period as not
  // settled, so the region is the star-shaped part about the SEP itself.
  const LyapunovRegion region{build.zu.V,
                              *build.level.c,
                              scenario.post_fault_equilibrium(),
                              {},
                              level_domain(build.zu.V, kLevelRadius)};
  a.coverage =
      sample_coverage(a.reference, [&](const Eigen::VectorXd& x) { return region.contains(x); });
  return a;
}

ZubovAssessmentFile assess_zubov(const ModelFile& model, const ZubovLyapunov& build, bool prove,
                                 const ZubovAssessmentNOptions& options) {
  ZubovAssessmentFile a;
  a.sampled = assess_zubov(model, build, options);
  a.proved = prove && model.dimension() <= kMaxCertifyStates;
  if (!prove) {
    a.certificate_message = "not proved: the sampled figures were asked for";
    return a;
  }
  if (!a.proved) {
    a.certificate_message =
        fmt::format("not proved: the model has {} states; the interval proof covers n <= {}",
                    model.dimension(), kMaxCertifyStates);
    return a;
  }
  if (!build.level.c) {
    a.certificate_message = "no sampled level to prove";
    return a;
  }
  CertifyOptions co = decision_certify_options(model.dimension());
  co.estimate_cct = false;  // the assessment at the certified level holds it
  a.certificate = certify(model.scenario(), build.zu.V, *build.level.c, co);
  const CertifyResult& r = *a.certificate;
  if (!r.c_certified) {
    a.certificate_message = r.message;
    return a;
  }
  ZubovLyapunov at = build;  // the same V at the certified level, which passed its proof
  at.level.c = *r.c_certified;
  at.level.verified = true;
  a.certified =
      assess_zubov(model, at, options, certified_ecct_region(model.scenario(), build.zu.V, r));
  a.certificate_message = proof_summary(r);
  return a;
}

std::string to_json(const ZubovAssessmentFile& a, const ModelFile& model,
                    const CriticalLevelResult& level) {
  const bool fault = model.scenario().has_fault();
  nlohmann::json sampled = figures_json(a.sampled, fault);
  sampled.update({{"c", number(level.c)},
                  {"x_star", std::vector<double>(level.x_star.data(),
                                                 level.x_star.data() + level.x_star.size())},
                  {"check_passed", level.verified},
                  {"level_status", critical_level_status_name(level.status)},
                  {"level_message", level.message},
                  {"note", "checked on rays and samples, not proved"}});
  nlohmann::json j = a.certified ? figures_json(*a.certified, fault)
                                 : nlohmann::json{{"ecct", nullptr},
                                                  {"error", nullptr},
                                                  {"ecct_message", "no certified level"},
                                                  {"coverage", nullptr},
                                                  {"coverage_note", "no certified level"}};
  j.update({{"decision", a.proved ? "certified" : "sampled"},
            {"certified", a.certified.has_value()},
            {"c", a.certificate ? number(a.certificate->c_certified) : nullptr},
            {"certificate_message", a.certificate_message},
            {"cct", a.sampled.ecct ? number(a.sampled.ecct->cct) : nullptr},
            {"conservative", fault ? nlohmann::json(a.conservative()) : nullptr},
            {"sampled", sampled},
            {"reference", reference_json(a.sampled)},
            {"certify", a.certificate ? nlohmann::json::parse(to_json(*a.certificate))
                                      : nlohmann::json(nullptr)}});
  return j.dump();
}

}  // namespace lyapkit

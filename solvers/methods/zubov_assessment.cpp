#include "solvers/methods/zubov_assessment.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "lib/gfl/gfl_system.h"
#include "lib/lyapunov_region.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/certify/certified_evaluator.h"

namespace lyapkit {

namespace {

// What a certificate with a certified level proved.
std::string proof_summary(const CertifyResult& r) {
  return fmt::format("Arb interval proof: {} level proofs, B = {} cells, {} boxes", r.proofs,
                     r.best.cells.count(), r.best.boxes);
}

// The figures of one V at its levels, the reference made once.
class Figures {
 public:
  Figures(const FaultScenario& scenario, const ZubovLyapunov& build,
          const ZubovAssessmentOptions& options, ZubovAssessment& a)
      : scenario_(scenario),
        V_(build.zu.V),
        options_(options),
        area_(options.area.value_or(ZubovLyapunovOptions{}.level_search(scenario))),
        gfl_(dynamic_cast<const GflSystem*>(&scenario.stage(Stage::kPostFault)) != nullptr) {
    const System& post = scenario.stage(Stage::kPostFault);
    if (scenario.dimension() == 2) {
      a.exact = options.exact ? *options.exact : exact_domain_area(scenario);
      if (!gfl_)
        a.reference_method = a.exact.area
                                 ? fmt::format(
                                       "exact domain by trajectory reversing (TRM): area {:.6g}"
                                       "{} in its default box",
                                       *a.exact.area, unit_suffix(volume_unit(post)))
                                 : "exact domain by trajectory reversing (TRM): not resolved";
    } else {
      a.sample =
          sample_reference_domain(post, scenario.post_fault_equilibrium(), options.reference);
      a.reference_method = a.sample.method;
    }
    if (gfl_ && build.level.c) {  // the built-in's eCCT: a level crossing of its dense V
      V2_ = dense2(V_, "zubov");
      real_ = real_cct(scenario, options.ecct.cct);
    }
  }

  // The figures at c; `proof`: c is its certified level. A model file's eCCT needs a level that
  // passed its check (`verified`).
  ZubovLevelFigures at(const ZubovAssessment& a, double c, bool verified,
                       const CertifyResult* proof) const {
    ZubovLevelFigures f;
    f.c = c;
    if (gfl_) {
      const Polynomial2& V2 = V2_;
      const ScalarField field = [&V2](const Vec2& x) { return V2.value(x[0], x[1]); };
      f.e = compare_with_real_cct(
          estimated_cct(scenario_, EcctRegion::level_crossing(field, c), options_.ecct), real_,
          below_level(c), options_.ecct);
    } else if (verified && scenario_.has_fault()) {
      f.e = ecct(scenario_,
                 proof ? certified_ecct_region(scenario_, V_, *proof)
                       : sampled_ecct_region(scenario_, V_, c, area_.radius),
                 options_.ecct);
    }
    if (scenario_.dimension() == 2) {
      f.area = sublevel_area(V_, c, area_);
      f.coverage = coverage(*f.area, a.exact);
      return f;
    }
    // Not wrapped: the reference counts a point settling on the SEP shifted by a period as not
    // settled, so the region is the star-shaped part about the SEP itself.
    const LyapunovRegion region{
        V_, c, scenario_.post_fault_equilibrium(), {}, level_domain(V_, kLevelRadius)};
    f.coverage =
        sample_coverage(a.sample, [&](const Eigen::VectorXd& x) { return region.contains(x); });
    return f;
  }

 private:
  const FaultScenario& scenario_;
  const Polynomial& V_;
  const ZubovAssessmentOptions& options_;
  CriticalLevelOptions area_;
  bool gfl_;
  Polynomial2 V2_;
  CctResult real_;
};

nlohmann::json number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// A level's figures; `none`: why there is no eCCT when e is empty. The built-in's have the area.
nlohmann::json figures_json(const ZubovAssessment& a, const ZubovLevelFigures& f,
                            const std::string& none) {
  nlohmann::json j = {{"ecct", f.e ? number(f.e->ecct) : nullptr},
                      {"error", f.e ? number(f.e->error) : nullptr},
                      {"ecct_message", f.e ? f.e->message : none},
                      {"coverage", number(f.coverage.value)},
                      {"coverage_note", f.coverage.note}};
  if (!a.reference_method) j["area"] = number(f.area);
  return j;
}

// What a model's coverage is of: for 2 states the exact domain (TRM) and its area, for more the
// simulated sample.
nlohmann::json reference_json(const ZubovAssessment& a) {
  if (!a.sample.count)
    return {{"method", *a.reference_method},
            {"area", number(a.exact.area)},
            {"region_area", number(a.sampled.area)}};
  return {
      {"method", a.sample.method}, {"points", a.sample.count}, {"settled", a.sample.settled_count}};
}

}  // namespace

ZubovAssessment assess_zubov(const FaultScenario& scenario, const ZubovLyapunov& build,
                             const ZubovAssessmentOptions& options) {
  const int n = scenario.dimension();
  options.ecct.validate("zubov");
  ZubovAssessment a;
  a.level = build.level;
  a.fault = scenario.has_fault();
  a.proved = options.prove && n <= kMaxCertifyStates;
  a.certificate_message =
      !options.prove ? "not proved: the sampled figures were asked for"
      : !a.proved
          ? fmt::format("not proved: the model has {} states; the interval proof covers n <= {}", n,
                        kMaxCertifyStates)
          : "no sampled level to prove";
  const Figures figures(scenario, build, options, a);
  if (!build.level.c) {
    a.sampled.coverage.note = "no critical level";
    return a;
  }
  a.sampled = figures.at(a, *build.level.c, build.verdict().verified, nullptr);
  if (!a.proved) return a;
  CertifyOptions co = decision_certify_options(n);
  co.estimate_cct = false;  // the figures below hold it
  a.certificate = certify(scenario, build.zu.V, *build.level.c, co);
  const CertifyResult& r = *a.certificate;
  if (!r.c_certified) {
    a.certificate_message = r.message;
    return a;
  }
  a.certified = figures.at(a, *r.c_certified, true, &r);
  a.certificate_message = proof_summary(r);
  return a;
}

std::string ZubovAssessment::to_json() const {
  const char* none = fault ? "no level" : "the model has no [fault] stage";
  nlohmann::json s = figures_json(*this, sampled, none);
  s.update({{"c", number(level.c)},
            {"x_star",
             std::vector<double>(level.x_star.data(), level.x_star.data() + level.x_star.size())},
            {"check_passed", level.verified},
            {"level_status", critical_level_status_name(level.status)},
            {"level_message", level.message},
            {"note", "checked on rays and samples, not proved"}});
  ZubovLevelFigures absent;
  absent.coverage.note = "no certified level";
  nlohmann::json j = certified ? figures_json(*this, *certified, none)
                               : figures_json(*this, absent, "no certified level");
  j.update({{"decision", proved ? "certified" : "sampled"},
            {"certified", certified.has_value()},
            {"c", certified ? number(certified->c) : nullptr},
            {"certificate_message", certificate_message},
            {"cct", sampled.e ? number(sampled.e->cct) : nullptr},
            {"conservative", fault ? nlohmann::json(conservative()) : nullptr},
            {"sampled", s},
            {"certify", certificate ? nlohmann::json::parse(lyapkit::to_json(*certificate))
                                    : nlohmann::json(nullptr)}});
  if (reference_method) j["reference"] = reference_json(*this);
  return j.dump();
}

}  // namespace lyapkit

#include "solvers/gfl/ablm_report.h"

#include <fmt/format.h>

#include <iterator>
#include <nlohmann/json.hpp>

#include "lib/gfl/gfl_system.h"
#include "lib/gfl/paper_reference.h"
#include "lib/stopwatch.h"
#include "solvers/level/critical_level.h"
#include "solvers/report_json_internal.h"

namespace lyapkit {

using internal::optional_json;
using nlohmann::json;

namespace {

constexpr const char* kAblmWarning =
    "ABLM is radical (not conservative) per the paper: its estimate may exceed the real CCT";
constexpr const char* kEnergyWarning =
    "the energy function without its damping term is not a Lyapunov function here: "
    "V' = -D cos(delta - theta1) omega^2 > 0 where the damping is negative";

// The paper's eCCT of this approximation at this system, if it is one of Table II's rows.
std::optional<double> paper_ecct(const Params& params, AblmApproximation approximation) {
  const int k = paper::fault_index(params.Rf_ohm);
  if (k < 0 || !paper::is_table_vi(params) || approximation == AblmApproximation::kNone)
    return std::nullopt;
  return (approximation == AblmApproximation::kRay ? paper::kRayCct
                                                   : paper::kTrapezoidCct)[static_cast<size_t>(k)];
}

}  // namespace

const char* AblmResult::warning() const {
  return approximation == AblmApproximation::kNone ? kEnergyWarning : kAblmWarning;
}

AblmResult ablm(const GflModel& model, AblmApproximation approximation,
                const EcctOptions& options) {
  Stopwatch clock;
  const AblmFunction V(model.stage(Stage::kPostFault), model.sep_delta(), approximation);
  AblmResult r;
  r.approximation = approximation;
  r.rf_ohm = model.params().Rf_ohm;
  r.c = V.critical_level();
  r.closest_uep = V.closest_uep();
  const ScalarField value = [&V](const Vec2& x) { return V.value(x); };
  r.ecct = ecct(gfl_scenario(model), EcctRegion::level_crossing(value, r.c), options);
  r.violation = worst_lyapunov_violation(value, r.c, post_fault_field(model));
  r.paper_ecct = paper_ecct(model.params(), approximation);
  r.seconds = clock.seconds();
  return r;
}

std::string to_json(const AblmResult& r) {
  const EcctResult& e = r.ecct;
  const auto& v = r.violation;
  json j = {
      {"approx", ablm_approximation_name(r.approximation)},
      {"rf_ohm", r.rf_ohm},
      {"c", r.c},
      {"closest_uep", r.closest_uep},
      {"ecct", optional_json(e.ecct)},
      {"cct", optional_json(e.cct)},
      {"error", optional_json(e.error)},
      {"ecct_message", e.message},
      {"conservative", false},
      {"estimate_below_real", e.ecct && e.cct && *e.ecct <= *e.cct},
      {"warning", r.warning()},
      {"lyapunov_violation",
       v ? json{{"x", {v->x[0], v->x[1]}}, {"vdot", v->vdot}, {"value", v->value}} : json(nullptr)},
      {"seconds", r.seconds}};
  if (r.paper_ecct) j["paper_ecct"] = *r.paper_ecct;
  return internal::json_text(j);
}

std::string report(const AblmResult& r) {
  const EcctResult& e = r.ecct;
  std::string out = fmt::format("ABLM ({} approximation), R_f = {:g} ohm\n",
                                ablm_approximation_name(r.approximation), r.rf_ohm);
  auto to = std::back_inserter(out);
  fmt::format_to(to, "c (closest UEP, delta_u = {:.6f} rad)  {:.6f} rad^2/s^2\n", r.closest_uep,
                 r.c);
  fmt::format_to(to, "eCCT          {}\n", e.ecct ? fmt::format("{:.5f} s", *e.ecct) : "none");
  fmt::format_to(to, "real CCT      {}\n", e.cct ? fmt::format("{:.5f} s", *e.cct) : "none");
  fmt::format_to(to, "error         {}\n",
                 e.error ? fmt::format("{:+.3f} %", 100 * *e.error) : "-");
  fmt::format_to(to, "              {}\n", e.message);
  if (r.paper_ecct) fmt::format_to(to, "paper eCCT    {:.4f} s (Table II)\n", *r.paper_ecct);
  if (const auto& v = r.violation)
    fmt::format_to(to,
                   "V' > 0 inside {{V < c}}: {:.4g} rad^2/s^3 at (delta - delta_s, omega) = "
                   "({:.4f} rad, {:.4f} rad/s)\n",
                   v->vdot, v->x[0], v->x[1]);
  fmt::format_to(to, "conservative  NO\nwarning: {}\n", r.warning());
  fmt::format_to(to, "seconds       {:.2f}\n", r.seconds);
  return out;
}

}  // namespace lyapkit

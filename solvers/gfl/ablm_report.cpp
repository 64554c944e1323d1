#include "solvers/gfl/ablm_report.h"

#include <fmt/format.h>

#include <iterator>
#include <nlohmann/json.hpp>

#include "solvers/report_json_internal.h"

namespace lyapkit {

using internal::optional_json;
using nlohmann::json;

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

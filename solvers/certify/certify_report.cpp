#include "solvers/certify/certify_report.h"

#include <fmt/format.h>

#include <iterator>

namespace lyapkit {

namespace {

// fmt `spec` applied to v, or "none".
std::string optional_text(const std::optional<double>& v, const char* spec) {
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string("none");
}

// "v0 u0, v1 u1, .." with each number in `spec`.
std::string with_units(const std::vector<double>& v, const std::vector<std::string>& units,
                       const char* spec, const char* separator = ", ") {
  std::string out;
  for (size_t d = 0; d < v.size(); ++d)
    out += fmt::format("{}{}{}", d ? separator : "", fmt::format(fmt::runtime(spec), v[d]),
                       units[d].empty() ? "" : " " + units[d]);
  return out;
}

}  // namespace

std::string report(const CertifyResult& r, const FaultScenario& scenario) {
  const System& post = scenario.stage(Stage::kPostFault);
  std::vector<std::string> units;
  for (const auto& s : post.states()) units.push_back(s.unit);
  std::string out;
  const auto o = std::back_inserter(out);
  const CertifyProof& shown = r.c_certified ? r.best : r.proof;
  const EcctResult e = r.ecct.value_or(EcctResult{});
  const std::optional<double> ecct = e.ecct, cct = e.cct, error = e.error;
  fmt::format_to(o, "level         {:.6f}\n", r.level);
  fmt::format_to(o, "decision      {}  ({})\n", decision_name(r.decision), r.proof.message);
  for (const CertifyBox& b : r.proof.failing)
    fmt::format_to(o, "  failing {:>8}: centre ({}), width ({}), {} in [{:.4g}, {:.4g}]: {}\n",
                   b.kind, with_units(b.centre, units, "{:.6g}"),
                   with_units(b.width, units, "{:.3g}"), b.kind == "vdot" ? "V'" : "V", b.lo, b.hi,
                   b.why);
  if (r.proof.failing_count > static_cast<long>(r.proof.failing.size()))
    fmt::format_to(o, "  ... {} failing boxes in all\n", r.proof.failing_count);
  fmt::format_to(o, "c_sampled     {:.6f}  (the ray level: sampled, not proved)\n", r.c_verified);
  fmt::format_to(o, "c_certified   {}  ({} proofs; {})\n", optional_text(r.c_certified, "{:.6f}"),
                 r.proofs, r.message);
  if (r.c_not_decided)
    fmt::format_to(o, "c_not_decided {:.6f}  ({})\n", *r.c_not_decided, r.not_decided);
  if (r.c_refuted && r.counterexample)
    fmt::format_to(o,
                   "c_refuted     {:.6f}  (counterexample x = ({}): V in [{:.6g}, {:.6g}], V' in "
                   "[{:.3g}, {:.3g}], Arb)\n",
                   *r.c_refuted, with_units(r.counterexample->point, units, "{:.9g}"),
                   r.counterexample->v_lo, r.counterexample->v_hi, r.counterexample->vdot_lo,
                   r.counterexample->vdot_hi);
  fmt::format_to(o, "B             {} cells of {}\n", shown.cells.count(),
                 with_units(shown.cells.h, units, "{:.4g}", " x "));
  std::string box;
  for (size_t d = 0; d < shown.box.size(); ++d)
    box += fmt::format("{}x{} in [{:.5f}, {:.5f}]{}", d ? ", " : "", d + 1, shown.box[d][0],
                       shown.box[d][1], units[d].empty() ? "" : " " + units[d]);
  fmt::format_to(o, "bounding box  {}\n", box);
  fmt::format_to(o, "boxes         {} (depth {}; {} proved V' < 0, {} V > c, {} in N)\n",
                 shown.boxes, shown.depth, shown.proved, shown.discarded, shown.local);
  std::string n;
  for (size_t d = 0; d < r.local.n.size(); ++d)
    n += fmt::format("{}|x{}| <= {:.3g}{}", d ? ", " : "", d + 1, r.local.n[d],
                     units[d].empty() ? "" : " " + units[d]);
  fmt::format_to(o, "local         N = {} inside {{x'Px <= {:.3g}}}\n", n, r.local.w0);
  // The 2-D prover shifts P_m (certify.h); the n-state prover shifts F by F(SEP).
  if (post.swing_form())
    fmt::format_to(o, "P_m defect    {:.3g} rad/s^2\n", r.pm_defect);
  else
    fmt::format_to(o,
                   "SEP defect    |F(SEP)| <= {:.3g} (per second, in the states' units; F shifted "
                   "by it so the SEP is exact)\n",
                   r.pm_defect);
  fmt::format_to(o, "eCCT          {} at c_certified\n", optional_text(ecct, "{:.5f} s"));
  fmt::format_to(o, "real CCT      {}\n", optional_text(cct, "{:.5f} s"));
  fmt::format_to(o, "error         {} %\n", error ? fmt::format("{:+.3f}", 100 * *error) : "-");
  if (r.ecct) fmt::format_to(o, "              {}\n", r.ecct->message);
  fmt::format_to(o, "seconds       {:.2f}\n", r.seconds);
  return out;
}

}  // namespace lyapkit

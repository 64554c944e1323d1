#include "apps/cli/certify_output.h"

#include <fmt/format.h>

#include "apps/cli/common.h"

namespace lyapkit::cli {

namespace {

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

nlohmann::json certify_json(const CertifyResult& r) { return nlohmann::json::parse(to_json(r)); }
nlohmann::json certify_json(const CertifyResultN& r) { return nlohmann::json::parse(to_json(r)); }

void print_certify(const CertifyResult& r) {
  print_certify(as_n(r), {"rad", "rad/s"},
                fmt::format("P_m defect    {:.3g} rad/s^2", r.pm_defect));
}

void print_certify(const CertifyResultN& r, const ModelFile& model) {
  std::vector<std::string> units;
  for (const auto& s : model.stage(Stage::kPostFault).states()) units.push_back(s.unit);
  print_certify(r, units,
                fmt::format("SEP defect    |F(SEP)| <= {:.3g} (per second, in the states' units; "
                            "F shifted by it so the SEP is exact)",
                            r.pm_defect));
}

void print_certify(const CertifyResultN& r, const std::vector<std::string>& units,
                   const std::string& defect_line) {
  const CertifyProofN& shown = r.c_certified ? r.best : r.proof;
  const EcctResult e = r.ecct.value_or(EcctResult{});
  const std::optional<double> ecct = e.ecct, cct = e.cct, error = e.error;
  fmt::print("level         {:.6f}\n", r.level);
  fmt::print("decision      {}  ({})\n", decision_name(r.decision), r.proof.message);
  for (const CertifyBoxN& b : r.proof.failing)
    fmt::print("  failing {:>8}: centre ({}), width ({}), {} in [{:.4g}, {:.4g}]: {}\n", b.kind,
               with_units(b.centre, units, "{:.6g}"), with_units(b.width, units, "{:.3g}"),
               b.kind == "vdot" ? "V'" : "V", b.lo, b.hi, b.why);
  if (r.proof.failing_count > static_cast<long>(r.proof.failing.size()))
    fmt::print("  ... {} failing boxes in all\n", r.proof.failing_count);
  fmt::print("c_sampled     {:.6f}  (the ray level: sampled, not proved)\n", r.c_verified);
  fmt::print("c_certified   {}  ({} proofs; {})\n", optional_text(r.c_certified, "{:.6f}"),
             r.proofs, r.message);
  if (r.c_not_decided) fmt::print("c_not_decided {:.6f}  ({})\n", *r.c_not_decided, r.not_decided);
  if (r.c_refuted && r.counterexample)
    fmt::print(
        "c_refuted     {:.6f}  (counterexample x = ({}): V in [{:.6g}, {:.6g}], V' in "
        "[{:.3g}, {:.3g}], Arb)\n",
        *r.c_refuted, with_units(r.counterexample->point, units, "{:.9g}"), r.counterexample->v_lo,
        r.counterexample->v_hi, r.counterexample->vdot_lo, r.counterexample->vdot_hi);
  fmt::print("B             {} cells of {}\n", shown.cells.count(),
             with_units(shown.cells.h, units, "{:.4g}", " x "));
  std::string box;
  for (size_t d = 0; d < shown.box.size(); ++d)
    box += fmt::format("{}x{} in [{:.5f}, {:.5f}]{}", d ? ", " : "", d + 1, shown.box[d][0],
                       shown.box[d][1], units[d].empty() ? "" : " " + units[d]);
  fmt::print("bounding box  {}\n", box);
  fmt::print("boxes         {} (depth {}; {} proved V' < 0, {} V > c, {} in N)\n", shown.boxes,
             shown.depth, shown.proved, shown.discarded, shown.local);
  std::string n;
  for (size_t d = 0; d < r.local.n.size(); ++d)
    n += fmt::format("{}|x{}| <= {:.3g}{}", d ? ", " : "", d + 1, r.local.n[d],
                     units[d].empty() ? "" : " " + units[d]);
  fmt::print("local         N = {} inside {{x'Px <= {:.3g}}}\n", n, r.local.w0);
  fmt::print("{}\n", defect_line);
  fmt::print("eCCT          {} at c_certified\n", optional_text(ecct, "{:.5f} s"));
  fmt::print("real CCT      {}\n", optional_text(cct, "{:.5f} s"));
  fmt::print("error         {} %\n", error ? fmt::format("{:+.3f}", 100 * *error) : "-");
  if (r.ecct) fmt::print("              {}\n", r.ecct->message);
  fmt::print("seconds       {:.2f}\n", r.seconds);
}

}  // namespace lyapkit::cli

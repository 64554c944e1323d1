#include "apps/cli/certify_output.h"

#include <fmt/format.h>

#include "apps/cli/common.h"

namespace lyapkit::cli {

nlohmann::json certify_json(const CertifyResult& r) { return nlohmann::json::parse(to_json(r)); }

void print_certify(const CertifyResult& r) {
  const CertifyProof& shown = r.c_certified ? r.best : r.proof;
  const EcctResult e = r.ecct.value_or(EcctResult{});
  const std::optional<double> ecct = e.ecct, cct = e.cct, error = e.error;
  fmt::print("level         {:.6f}\n", r.level);
  fmt::print("certified     {}  ({})\n", r.certified ? "yes" : "no", r.proof.message);
  for (const CertifyBox& b : r.proof.failing)
    fmt::print(
        "  failing {:>8}: centre ({:.6f} rad, {:.6f} rad/s), width ({:.3g} rad, {:.3g} "
        "rad/s), {} in [{:.4g}, {:.4g}]\n",
        b.kind, b.centre[0], b.centre[1], b.width[0], b.width[1], b.kind == "vdot" ? "V'" : "V",
        b.lo, b.hi);
  if (r.proof.failing_count > static_cast<long>(r.proof.failing.size()))
    fmt::print("  ... {} failing boxes in all\n", r.proof.failing_count);
  fmt::print("c_verified    {:.6f}\n", r.c_verified);
  fmt::print("c_certified   {}  ({} proofs; {})\n", optional_text(r.c_certified, "{:.6f}"),
             r.proofs, r.message);
  fmt::print("B             {} cells of {:.4g} rad x {:.4g} rad/s\n", shown.cells.count(),
             shown.cells.h1, shown.cells.h2);
  fmt::print("bounding box  x1 in [{:.5f}, {:.5f}] rad, x2 in [{:.5f}, {:.5f}] rad/s\n",
             shown.box[0], shown.box[1], shown.box[2], shown.box[3]);
  fmt::print("boxes         {} (depth {}; {} proved V' < 0, {} V > c, {} in N)\n", shown.boxes,
             shown.depth, shown.proved, shown.discarded, shown.local);
  fmt::print(
      "local         N = |x1| <= {:.3g} rad, |x2| <= {:.3g} rad/s inside {{x'Px <= {:.3g}}}\n",
      r.local.n1, r.local.n2, r.local.w0);
  fmt::print("P_m defect    {:.3g} rad/s^2\n", r.pm_defect);
  fmt::print("eCCT          {} at c_certified\n", optional_text(ecct, "{:.5f} s"));
  fmt::print("real CCT      {}\n", optional_text(cct, "{:.5f} s"));
  fmt::print("error         {} %\n", error ? fmt::format("{:+.3f}", 100 * *error) : "-");
  fmt::print("seconds       {:.2f}\n", r.seconds);
}

}  // namespace lyapkit::cli

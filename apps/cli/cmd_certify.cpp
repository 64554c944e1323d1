// `lyapkit certify --method zubov|atrm [--degree M] [--phi q0,q1,q2] [--v0 a,b,c --k0 K]
// [--degrees N1,..] [--level C] [--require-certified]`: an interval proof (Arb) that the
// region {x ∈ B : V ≤ c} is safe (solvers/certify.h), the largest certified level and its eCCT.
#include <fmt/format.h>

#include <iostream>

#include "apps/cli/common.h"
#include "lib/error.h"
#include "solvers/certify_method.h"

namespace lyapkit::cli {

namespace {

struct CertifyCommand {
  CommonOptions common;
  std::string method = "zubov";
  int degree = 16;
  std::vector<double> phi = {1.0, 0.0, 0.05};
  std::vector<double> v0;
  std::optional<double> k0;
  std::vector<int> degrees;
  std::optional<double> level;
  std::optional<double> rf_ohm;
  bool no_search = false;
  bool require_certified = false;
};

nlohmann::json box_json(const std::array<double, 4>& b) {
  return {{"x1", {b[0], b[1]}}, {"x2", {b[2], b[3]}}};
}

nlohmann::json failing_json(const CertifyProof& p) {
  nlohmann::json list = nlohmann::json::array();
  for (const CertifyBox& b : p.failing)
    list.push_back({{"centre", {b.centre[0], b.centre[1]}},
                    {"width", {b.width[0], b.width[1]}},
                    {b.kind == "vdot" ? "vdot" : "v", {b.lo, b.hi}},
                    {"kind", b.kind}});
  return list;
}

void run(const CertifyCommand& cmd) {
  Params params = load_params(cmd.common, cmd.rf_ohm, "certify");
  if (cmd.method != "zubov" && cmd.method != "atrm")
    throw Error(fmt::format("certify: --method must be zubov or atrm, got '{}'", cmd.method));
  CertifyOptions o;
  o.level = cmd.level;
  o.search = !cmd.no_search;
  o.validate();
  const GflModel model(params);
  CertifiedCandidate c;
  if (cmd.method == "zubov") {
    if (cmd.phi.size() != 3) throw Error("certify: --phi takes three numbers q0,q1,q2");
    ZubovLyapunovOptions zo;
    zo.degree = cmd.degree;
    zo.phi = {cmd.phi[0], cmd.phi[1], cmd.phi[2]};
    c = certify_zubov(model, zo, o);
  } else {
    AtrmOptions ao;
    if (!cmd.v0.empty() && cmd.v0.size() != 3)
      throw Error("certify: --v0 takes three numbers a,b,c");
    if (!cmd.v0.empty()) ao.v0 = std::array<double, 3>{cmd.v0[0], cmd.v0[1], cmd.v0[2]};
    ao.k0 = cmd.k0;
    if (!cmd.degrees.empty()) ao.degrees = cmd.degrees;
    ao.validate();
    c = certify_atrm(model, ao, o);
  }
  const CertifyResult& r = c.result;
  const CertifyProof& shown = r.c_certified ? r.best : r.proof;
  const std::optional<double> ecct = r.ecct ? r.ecct->ecct : std::nullopt;
  const std::optional<double> cct = r.ecct ? r.ecct->cct : std::nullopt;
  const std::optional<double> error = r.ecct ? r.ecct->error : std::nullopt;
  if (cmd.common.json) {
    print_json({{"method", c.method},
                {"candidate", c.note},
                {"rf_ohm", params.Rf_ohm},
                {"level", r.level},
                {"c_verified", r.c_verified},
                {"certified", r.certified},
                {"c_certified", optional_json(r.c_certified)},
                {"c_refuted", optional_json(r.c_refuted)},
                {"box", box_json(shown.box)},
                {"boxes", shown.boxes},
                {"depth", shown.depth},
                {"proved", shown.proved},
                {"discarded", shown.discarded},
                {"local", shown.local},
                {"failing_count", r.proof.failing_count},
                {"failing", failing_json(r.proof)},
                {"proof_message", r.proof.message},
                {"local_certificate",
                 {{"P", {r.local.P(0, 0), r.local.P(0, 1), r.local.P(1, 1)}},
                  {"w0", r.local.w0},
                  {"n", {r.local.n1, r.local.n2}},
                  {"rho", r.local.rho}}},
                {"pm_defect", r.pm_defect},
                {"arithmetic", "Arb balls, 64-bit midpoints"},
                {"proofs", r.proofs},
                {"ecct", optional_json(ecct)},
                {"cct", optional_json(cct)},
                {"error", optional_json(error)},
                {"conservative", r.ecct && r.ecct->conservative},
                {"message", r.message},
                {"seconds", r.seconds}});
  } else {
    fmt::print("certify {}: {}, R_f = {:g} ohm\n", c.method, c.note, params.Rf_ohm);
    fmt::print("level         {:.6f} ({})\n", r.level, cmd.level ? "--level" : "c_verified");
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
    fmt::print("box B         x1 in [{:.5f}, {:.5f}] rad, x2 in [{:.5f}, {:.5f}] rad/s\n",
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
  if (cmd.require_certified && !r.certified) {
    std::cerr << fmt::format(
        "lyapkit: certify: not certified at c = {:.6g} (--require-certified)\n", r.level);
    throw ExitCode{3};
  }
}

}  // namespace

void register_certify(CLI::App& app) {
  auto* command = app.add_subcommand(
      "certify", "Interval (Arb) proof that {x in B : V <= c} is safe; largest certified level");
  auto cmd = std::make_shared<CertifyCommand>();
  add_common_options(*command, cmd->common);
  command->add_option("--method", cmd->method, "zubov or atrm")->capture_default_str();
  add_integer_option(*command, "--degree", cmd->degree, "Zubov truncation degree M (2..40)");
  add_number_list_option(*command, "--phi", cmd->phi,
                         "Zubov phi = q0 x1^2 + q1 x1 x2 + q2 x2^2, as q0,q1,q2");
  add_number_list_option(*command, "--v0", cmd->v0,
                         "ATRM start V0 = a x1^2 + b x1 x2 + c x2^2, as a,b,c");
  add_number_option(*command, "--k0", cmd->k0, "ATRM level of the start region {V0 <= k0}");
  add_integer_list_option(*command, "--degrees", cmd->degrees,
                          "ATRM expansion degrees N1,N2,.. (default 6,10,14,18,22)");
  add_number_option(*command, "--level", cmd->level,
                    "Level c to prove (default: the verified critical level)");
  add_number_option(*command, "--rf", cmd->rf_ohm, "Fault resistance, ohm (default: Rf_ohm)");
  command->add_flag("--no-search", cmd->no_search,
                    "Prove the level only; no search for the largest certified level");
  command->add_flag("--require-certified", cmd->require_certified,
                    "Exit 3 when the level is not certified");
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli

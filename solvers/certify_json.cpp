// The JSON object of a certificate (solvers/certify.h: to_json).
#include <nlohmann/json.hpp>

#include "solvers/certify.h"

namespace lyapkit {

namespace {

nlohmann::json box_json(const std::array<double, 4>& b) {
  return {{"x1", {b[0], b[1]}}, {"x2", {b[2], b[3]}}};
}

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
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

}  // namespace

std::string to_json(const CertifyResult& r) {
  const CertifyProof& shown = r.c_certified ? r.best : r.proof;
  const EcctResult e = r.ecct.value_or(EcctResult{});
  const std::optional<double> ecct = e.ecct, cct = e.cct, error = e.error;
  const nlohmann::json j = {{"level", r.level},
                            {"c_verified", r.c_verified},
                            {"certified", r.certified},
                            {"c_certified", optional_json(r.c_certified)},
                            {"c_refuted", optional_json(r.c_refuted)},
                            {"box", box_json(shown.box)},
                            {"cells", shown.cells.count()},
                            {"grid",
                             {{"x1_min", shown.cells.x1_min},
                              {"x2_min", shown.cells.x2_min},
                              {"h", {shown.cells.h1, shown.cells.h2}},
                              {"n", {shown.cells.n1, shown.cells.n2}}}},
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
                            {"seconds", r.seconds}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace lyapkit

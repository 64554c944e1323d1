// The JSON object of a certificate (solvers/certify/certify.h: to_json), whichever prover made it.
#include <nlohmann/json.hpp>

#include "solvers/certify/certify.h"

namespace lyapkit {

namespace {

std::string axis(size_t d) { return "x" + std::to_string(d + 1); }

nlohmann::json box_json(const std::vector<std::array<double, 2>>& b) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t d = 0; d < b.size(); ++d) j[axis(d)] = {b[d][0], b[d][1]};
  return j;
}

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
}

nlohmann::json failing_json(const CertifyProof& p) {
  nlohmann::json list = nlohmann::json::array();
  for (const CertifyBox& b : p.failing)
    list.push_back({{"centre", b.centre},
                    {"width", b.width},
                    {b.kind == "vdot" ? "vdot" : "v", {b.lo, b.hi}},
                    {"kind", b.kind},
                    {"why", b.why}});
  return list;
}

nlohmann::json counterexample_json(const std::optional<CertifyCounterexample>& x) {
  if (!x) return nullptr;
  return {{"level", x->level},
          {"point", x->point},
          {"v", {x->v_lo, x->v_hi}},
          {"vdot", {x->vdot_lo, x->vdot_hi}},
          {"arithmetic", "Arb balls at the exact point; vdot with the model's own P_m"}};
}

nlohmann::json grid_json(const CellGrid& g) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t d = 0; d < g.min.size(); ++d) j[axis(d) + "_min"] = g.min[d];
  j["h"] = g.h;
  j["n"] = g.n;
  return j;
}

// P's upper triangle, row by row (P11, P12, P22 for 2 states).
std::vector<double> upper_triangle(const Eigen::MatrixXd& P) {
  std::vector<double> out;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = i; j < P.cols(); ++j) out.push_back(P(i, j));
  return out;
}

}  // namespace

std::string to_json(const CertifyResult& r) {
  const CertifyProof& shown = r.c_certified ? r.best : r.proof;
  const EcctResult e = r.ecct.value_or(EcctResult{});
  const std::optional<double> ecct = e.ecct, cct = e.cct, error = e.error;
  const nlohmann::json j = {
      {"level", r.level},
      {"c_verified", r.c_verified},
      {"c_sampled", r.c_verified},
      {"certified", r.certified},
      {"decision", decision_name(r.decision)},
      {"c_certified", optional_json(r.c_certified)},
      {"c_refuted", optional_json(r.c_refuted)},
      {"counterexample", counterexample_json(r.counterexample)},
      {"c_not_decided", optional_json(r.c_not_decided)},
      {"not_decided", r.c_not_decided ? nlohmann::json(r.not_decided) : nlohmann::json()},
      {"box", box_json(shown.box)},
      {"cells", shown.cells.count()},
      {"grid", grid_json(shown.cells)},
      {"boxes", shown.boxes},
      {"depth", shown.depth},
      {"proved", shown.proved},
      {"discarded", shown.discarded},
      {"local", shown.local},
      {"failing_count", r.proof.failing_count},
      {"failing", failing_json(r.proof)},
      {"proof_message", r.proof.message},
      {"local_certificate",
       {{"P", upper_triangle(r.local.P)},
        {"w0", r.local.w0},
        {"n", r.local.n},
        {"rho", r.local.rho}}},
      {"pm_defect", r.pm_defect},
      {"arithmetic", "Arb balls, 64-bit midpoints"},
      {"proofs", r.proofs},
      {"ecct", optional_json(ecct)},
      {"cct", optional_json(cct)},
      {"error", optional_json(error)},
      {"conservative", r.ecct && r.ecct->conservative},
      {"ecct_message", r.ecct ? nlohmann::json(r.ecct->message) : nlohmann::json(nullptr)},
      {"message", r.message},
      {"seconds", r.seconds}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace lyapkit

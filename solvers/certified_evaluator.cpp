#include "solvers/certified_evaluator.h"

#include <fmt/format.h>

#include <string>

#include "lib/error.h"

namespace lyapkit {

void add_certified_region(EvaluatorSpec& spec, const CertifyResultN& r) {
  if (!r.c_certified) throw Error("codegen: no certified region for the header: " + r.message);
  const CertifyProofN& p = r.best;
  const CellGridN& g = p.cells;
  if (g.min.size() != 2 || g.h.size() != 2 || g.n.size() != 2)
    throw Error(
        fmt::format("codegen: the certified region of the 2-state header from a {}-state "
                    "certificate",
                    g.n.size()));
  spec.certified =
      CertifiedRegionSpec{*r.c_certified, g.min[0], g.min[1], g.h[0], g.h[1], g.n[0], g.n[1], g.in};
  // " rad", or the model's unit of state i ("" when it has none).
  const auto unit = [&](size_t i) {
    if (!spec.model) return std::string(i == 0 ? " rad" : " rad/s");
    const std::string& u = spec.model->states[i].unit;
    return u.empty() ? u : " " + u;
  };
  spec.inputs.emplace_back("certified level", fmt::format("{:.9g}", *r.c_certified));
  spec.inputs.emplace_back(
      "certificate",
      fmt::format("B = {} cells of {:.4g}{} x {:.4g}{}; {} boxes, depth {}; Arb "
                  "balls (64-bit); {} level proofs",
                  g.count(), g.h[0], unit(0), g.h[1], unit(1), p.boxes, p.depth, r.proofs));
}

namespace {

// The header never needs the certificate's eCCT.
CertifyOptions without_ecct(CertifyOptions options) {
  options.estimate_cct = false;
  return options;
}

}  // namespace

CertifiedEvaluator certified_evaluator(const GflModel& model, EvaluatorSpec spec,
                                       CertifyOptions options) {
  CertifiedEvaluator out{std::move(spec), {}};
  out.certificate = as_n(certify(model, out.spec.V, out.spec.level, without_ecct(options)));
  add_certified_region(out.spec, out.certificate);
  return out;
}

void require_certified_header_states(const ModelFile& model) {
  if (model.dimension() != 2)
    throw Error(
        fmt::format("codegen: a certified header covers 2-state models; model {} has {} states",
                    model.name(), model.dimension()));
}

CertifiedEvaluator certified_evaluator(const ModelFile& model, const EvaluatorSpecN& spec,
                                       CertifyOptions options) {
  require_certified_header_states(model);
  CertifiedEvaluator out{spec.two_state(), {}};
  out.certificate = certify(model, spec.V, spec.level, without_ecct(options));
  add_certified_region(out.spec, out.certificate);
  return out;
}

}  // namespace lyapkit

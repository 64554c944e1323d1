#include "solvers/certify/certified_evaluator.h"

#include <fmt/format.h>

#include <string>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"

namespace lyapkit {

namespace {

// certify_evaluator on the model's scenario.
CertifyResult certify_region(const FaultScenario& scenario, EvaluatorSpec& spec) {
  CertifyOptions options = decision_certify_options(scenario.dimension());
  options.estimate_cct = false;  // the header never needs the certificate's eCCT
  CertifyResult r = certify(scenario, spec.V, spec.level, options);
  add_certified_region(spec, r);
  return r;
}

}  // namespace

CertifyOptions decision_certify_options(int states) {
  CertifyOptions o;
  if (states <= 2) o.max_boxes = kDecisionBoxes;
  return o;
}

void add_certified_region(EvaluatorSpec& spec, const CertifyResult& r) {
  if (!r.c_certified) throw Error("codegen: no certified region for the header: " + r.message);
  const CertifyProof& p = r.best;
  const CellGrid& g = p.cells;
  const size_t states = spec.states.size();
  if (g.n.size() != states || g.min.size() != states || g.h.size() != states)
    throw Error(
        fmt::format("codegen: a certificate of {} states for a header of {}", g.n.size(), states));
  spec.certified = CertifiedRegionSpec{*r.c_certified, g.min, g.h, g.n, g.in};
  std::string size;
  for (size_t d = 0; d < states; ++d) {
    const std::string& unit = spec.states[d].unit;
    size += fmt::format("{}{:.4g}{}", d ? " x " : "", g.h[d], unit.empty() ? "" : " " + unit);
  }
  spec.inputs.emplace_back("certified level", fmt::format("{:.9g}", *r.c_certified));
  spec.inputs.emplace_back(
      "certificate", fmt::format("B = {} cells of {}; {} boxes, depth {}; Arb balls (64-bit); {} "
                                 "level proofs",
                                 g.count(), size, p.boxes, p.depth, r.proofs));
}

CertifyResult certify_evaluator(const GflModel& model, EvaluatorSpec& spec) {
  return certify_region(gfl_scenario(model), spec);
}

CertifyResult certify_evaluator(const ModelFile& model, EvaluatorSpec& spec) {
  return certify_region(model.scenario(), spec);
}

}  // namespace lyapkit

#include "solvers/certify/certified_evaluator.h"

#include <fmt/format.h>

#include <string>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/poly/two_variable_internal.h"

namespace lyapkit {

namespace {

// spec.certified and the banner rows of r, for a spec whose states have `units` ("" for none).
void add_region(EvaluatorSpec& spec, const CertifyResult& r,
                const std::vector<std::string>& units) {
  if (!r.c_certified) throw Error("codegen: no certified region for the header: " + r.message);
  const CertifyProof& p = r.best;
  const CellGrid& g = p.cells;
  if (g.n.size() != units.size() || g.min.size() != units.size() || g.h.size() != units.size())
    throw Error(fmt::format("codegen: a certificate of {} states for a header of {}", g.n.size(),
                            units.size()));
  spec.certified = CertifiedRegionSpec{*r.c_certified, g.min, g.h, g.n, g.in};
  std::string size;
  for (size_t d = 0; d < units.size(); ++d)
    size +=
        fmt::format("{}{:.4g}{}", d ? " x " : "", g.h[d], units[d].empty() ? "" : " " + units[d]);
  spec.inputs.emplace_back("certified level", fmt::format("{:.9g}", *r.c_certified));
  spec.inputs.emplace_back(
      "certificate", fmt::format("B = {} cells of {}; {} boxes, depth {}; Arb balls (64-bit); {} "
                                 "level proofs",
                                 g.count(), size, p.boxes, p.depth, r.proofs));
}

std::vector<std::string> units_of(const std::vector<StateInfo>& states) {
  std::vector<std::string> units;
  for (const auto& s : states) units.push_back(s.unit);
  return units;
}

// The header never needs the certificate's eCCT.
CertifyOptions without_ecct(CertifyOptions options) {
  options.estimate_cct = false;
  return options;
}

}  // namespace

CertifyOptions decision_certify_options(int states) {
  CertifyOptions o;
  if (states <= 2) o.max_boxes = kDecisionBoxes;
  return o;
}

void add_certified_region(EvaluatorSpec& spec, const CertifyResult& r) {
  add_region(spec, r, units_of(spec.states));
}

CertifyResult certify_evaluator(const GflModel& model, EvaluatorSpec& spec,
                                 CertifyOptions options) {
  CertifyResult r =
      certify(gfl_scenario(model), spec.V, spec.level, without_ecct(options));
  add_certified_region(spec, r);
  return r;
}

CertifyResult certify_evaluator(const ModelFile& model, EvaluatorSpec& spec) {
  return certify_evaluator(model, spec, decision_certify_options(model.dimension()));
}

CertifyResult certify_evaluator(const ModelFile& model, EvaluatorSpec& spec,
                                 CertifyOptions options) {
  CertifyResult r = certify(model.scenario(), spec.V, spec.level, without_ecct(options));
  add_certified_region(spec, r);
  return r;
}

}  // namespace lyapkit

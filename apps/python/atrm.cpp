// lyapkit.atrm (`lyapkit atrm`): the built-in GFL's ATRM expansions, t_s, eCCT and the interval
// proof of the reported region. The GIL is released while computing.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/stopwatch.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/atrm_report.h"

namespace lyapkit::python {

namespace {

// `lyapkit atrm`: the library's fields (solvers/methods/atrm_report.h), each expansion with its V
// and region, coefficients as a table, V and the SEP.
Result atrm_command(const std::optional<std::vector<double>>& v0, const std::optional<double>& k0,
                    const std::optional<std::vector<int>>& degrees, const std::optional<double>& rf,
                    const OptionalParams& params, const std::optional<double>& margin,
                    const std::optional<double>& t_max) {
  Stopwatch clock;
  const Params p = with_rf(params, rf, "atrm");
  AtrmOptions o;
  o.v0 = v0;
  o.k0 = k0;
  o.margin = margin;
  // An empty list is a bad value here, not the library's "the model's default" (degrees=None).
  if (degrees && degrees->empty()) throw Error("atrm: degrees needs at least one degree");
  if (degrees) o.degrees = *degrees;
  o.ecct = ecct_options(t_max, "atrm");
  const GflModel model(p);
  const FaultScenario scenario = gfl_scenario(model);
  std::optional<AtrmReport> report;  // the run's time before the JSON, as the CLI's
  std::string json;
  {
    py::gil_scoped_release release;
    report.emplace(AtrmReport{scenario, "gfl", atrm(scenario, o), clock.seconds()});
    json = report->to_json();
  }
  const AtrmResult& r = report->result;
  py::dict d = json_dict(json);
  py::list rows = d["expansions"];
  for (size_t k = 0; k < r.expansions.size(); ++k) {
    const AtrmExpansion& x = r.expansions[k];
    py::dict row = rows[k];
    row["V"] = py::cast(x.V);
    row["region"] = region_table(x.V, x.level, model.sep_delta(), CriticalLevelOptions{}.rays);
  }
  const Polynomial& V = r.reported().V;
  d["coefficients"] = coefficient_table(V);
  d["V"] = py::cast(V);
  d["sep_delta"] = model.sep_delta();
  d["seconds"] = clock.seconds();
  return Result("Atrm", d);
}

}  // namespace

void bind_atrm(py::module_& m) {
  m.def("atrm", &atrm_command, py::kw_only(), none("v0"), none("k0"), none("degrees"), none("rf"),
        none("params"), none("margin"), none("t_max"),
        "ATRM expansions, t_s and eCCT (`lyapkit atrm`; t_max as zubov's); sound default start "
        "without v0. "
        "sampled: an expansion passes the level check on rays (not proved); certified: the "
        "interval proof of the reported region {V <= k0}, decision 'certified', 'refuted' or "
        "'not decided', certify: its certificate.");
}

}  // namespace lyapkit::python

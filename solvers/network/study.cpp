#include "solvers/network/study.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/enum_names.h"
#include "lib/error.h"
#include "lib/units.h"

namespace lyapkit {

namespace {

constexpr EnumNames<ExtraImpedance, 4> kExtraImpedanceNames{
    {{ExtraImpedance::kSeries, "series"},
     {ExtraImpedance::kSeriesConverterBase, "series-converter-base"},
     {ExtraImpedance::kParallel, "parallel"},
     {ExtraImpedance::kNone, "none"}}};

}  // namespace

const char* extra_impedance_name(ExtraImpedance reading) {
  return enum_name(kExtraImpedanceNames, reading);
}

ExtraImpedance parse_extra_impedance(const std::string& text) {
  return parse_enum(kExtraImpedanceNames, text, "network: extra impedance");
}

void StudyOptions::validate(const char* where) const {
  auto need = [where](bool ok, const std::string& what) {
    if (!ok) throw Error(fmt::format("{}: {}", where, what));
  };
  const ConverterOptions& c = converter;
  need(c.rating_mva > 0 && std::isfinite(c.rating_mva),
       fmt::format("converter.rating_mva must be > 0 MVA, got {}", c.rating_mva));
  need(std::isfinite(c.q_mvar),
       fmt::format("converter.q_mvar must be finite Mvar, got {}", c.q_mvar));
  need(c.kp > 0 && std::isfinite(c.kp), fmt::format("converter.kp must be > 0, got {}", c.kp));
  need(c.ki > 0 && std::isfinite(c.ki), fmt::format("converter.ki must be > 0, got {}", c.ki));
  need(c.limiter.f_max_hz > 50.0 && c.limiter.f_min_hz < 50.0 && c.limiter.f_max_hz < 100 &&
           c.limiter.f_min_hz > 0,
       fmt::format("converter.limiter must satisfy 0 < f_min_hz < 50 Hz < f_max_hz < 100, got {} "
                   "and {}",
                   c.limiter.f_min_hz, c.limiter.f_max_hz));
  if (c.lvrt.enabled) {
    need(c.lvrt.u_threshold > 0 && c.lvrt.u_threshold < 2,
         fmt::format("converter.lvrt.u_threshold must be in (0, 2) p.u., got {}",
                     c.lvrt.u_threshold));
    need(c.lvrt.k_q >= 0 && std::isfinite(c.lvrt.k_q),
         fmt::format("converter.lvrt.k_q must be >= 0 p.u./p.u., got {}", c.lvrt.k_q));
    need(c.lvrt.i_max > 0 && std::isfinite(c.lvrt.i_max),
         fmt::format("converter.lvrt.i_max must be > 0 p.u., got {}", c.lvrt.i_max));
    need(c.lvrt.id_ramp > 0 && std::isfinite(c.lvrt.id_ramp),
         fmt::format("converter.lvrt.id_ramp must be > 0 p.u./s, got {}", c.lvrt.id_ramp));
  }
  // The measured-voltage filter runs with LVRT off too.
  need(c.lvrt.t_measure > 0 && c.lvrt.t_measure < 1,
       fmt::format("converter.lvrt.t_measure must be in (0, 1) s, got {}", c.lvrt.t_measure));
  const MachineOptions& m = machines;
  need(m.inertia_s > 0 && std::isfinite(m.inertia_s),
       fmt::format("machines.inertia_s must be > 0 s, got {}", m.inertia_s));
  need(m.rating_mva > 0 && std::isfinite(m.rating_mva),
       fmt::format("machines.rating_mva must be > 0 MVA, got {}", m.rating_mva));
  need(m.droop >= 0 && std::isfinite(m.droop),
       fmt::format("machines.droop must be >= 0 p.u./p.u., got {}", m.droop));
  need(m.governor_lag_s > 0 && std::isfinite(m.governor_lag_s),
       fmt::format("machines.governor_lag_s must be > 0 s, got {}", m.governor_lag_s));
  for (const auto& [bus, xd] : m.xd_prime)
    need(xd > 0 && std::isfinite(xd),
         fmt::format("machines.xd_prime at bus {} must be > 0 p.u., got {}", bus, xd));
  need(std::isfinite(extra_z.real()) && std::isfinite(extra_z.imag()) && extra_z.real() >= 0 &&
           std::abs(extra_z) > 0,
       fmt::format("extra_z must be a non-zero impedance with R >= 0 p.u., got {}{:+}j",
                   extra_z.real(), extra_z.imag()));
  load_flow.validate("load flow");
}

namespace {

// The single branch at the converter bus (its step-up transformer), for the readings that
// add the extra impedance next to it.
int converter_branch(const Grid& grid, int node, ExtraImpedance reading) {
  int found = -1, count = 0;
  for (size_t b = 0; b < grid.branches.size(); ++b)
    if (grid.branches[b].from == node || grid.branches[b].to == node) found = int(b), ++count;
  if (count != 1)
    throw Error(fmt::format(
        "network: extra impedance '{}' needs exactly one branch at converter bus {}, found {}",
        extra_impedance_name(reading), grid.nodes[node].id, count));
  return found;
}

void add_extra_impedance(const StudyOptions& o, int node, int new_id, NetworkStudy* study) {
  Grid& grid = study->grid;
  if (o.extra == ExtraImpedance::kNone) return;
  GridBranch& br = grid.branches[converter_branch(grid, node, o.extra)];
  const int far = br.from == node ? br.to : br.from;
  Complex z = o.extra_z;
  if (o.extra == ExtraImpedance::kSeriesConverterBase) z *= grid.base_mva / o.converter.rating_mva;
  GridBranch extra;
  extra.y_series = 1.0 / z;
  extra.from = node;
  if (o.extra == ExtraImpedance::kParallel) {
    extra.to = far;
  } else {
    GridNode mid;
    mid.id = new_id;
    mid.base_kv = grid.nodes[node].base_kv;
    grid.nodes.push_back(mid);
    const int mid_index = static_cast<int>(grid.nodes.size()) - 1;
    (br.from == node ? br.from : br.to) = mid_index;
    extra.to = mid_index;
    study->extra_node_id = new_id;
  }
  grid.branches.push_back(extra);
}

}  // namespace

NetworkStudy prepare_study(const PowerCase& pc, const StudyOptions& o) {
  o.validate("network");
  NetworkStudy s;
  s.options = o;
  s.grid = make_grid(pc);
  Grid& grid = s.grid;
  const int node = grid.index(o.converter.bus);
  if (node < 0)
    throw Error(
        fmt::format("network: converter bus {} is not a bus of {}", o.converter.bus, pc.source));
  const int gen = pc.gen_index(o.converter.bus);
  if (gen < 0)
    throw Error(fmt::format("network: converter bus {} of {} has no generator to replace",
                            o.converter.bus, pc.source));
  if (grid.nodes[node].type == BusType::kSlack)
    throw Error(
        fmt::format("network: converter bus {} is the slack bus of {}; the converter "
                    "needs a grid to follow",
                    o.converter.bus, pc.source));
  // The converter delivers the generator's P and the given Q: a PQ bus.
  grid.nodes[node].type = BusType::kPQ;
  grid.nodes[node].s_gen = Complex(pc.gens[gen].pg, o.converter.q_mvar) / grid.base_mva;

  const int first_internal = grid.next_id();
  const int machine_count = static_cast<int>(pc.gens.size()) - 1;
  add_extra_impedance(o, node, first_internal + machine_count, &s);
  s.load_flow = solve_load_flow(grid, o.load_flow);
  const Eigen::VectorXcd& v = s.load_flow.v;

  s.load_admittance = Eigen::VectorXcd::Zero(grid.nodes.size());
  for (size_t i = 0; i < grid.nodes.size(); ++i)
    s.load_admittance[i] = std::conj(grid.nodes[i].load) / std::norm(v[i]);

  const double base = grid.base_mva;
  for (const CaseGen& g : pc.gens) {
    if (g.bus == o.converter.bus) continue;
    const auto xd = o.machines.xd_prime.find(g.bus);
    if (xd == o.machines.xd_prime.end())
      throw Error(fmt::format("network: machines.xd_prime has no value for the generator at bus {}",
                              g.bus));
    Machine m;
    m.node = grid.index(g.bus);
    m.internal_id = first_internal + static_cast<int>(s.machines.size());
    m.xd = xd->second;
    const Complex sg = s.load_flow.generation[m.node];
    const Complex e = v[m.node] + Complex(0, m.xd) * std::conj(sg / v[m.node]);
    m.emf = std::abs(e);
    m.delta0 = std::arg(e);
    m.pm0 = sg.real();
    m.two_h = 2.0 * o.machines.inertia_s * o.machines.rating_mva / base;
    m.droop_gain = o.machines.droop * o.machines.rating_mva / base;
    m.lag = o.machines.governor_lag_s;
    s.machines.push_back(m);
  }

  ConverterPoint& c = s.converter;
  c.node = node;
  c.scale = o.converter.rating_mva / base;
  c.s0 = s.load_flow.generation[node];
  c.delta0 = std::arg(v[node]);
  const Complex i_pll = std::conj(c.s0 / v[node]) * std::polar(1.0, -c.delta0) / c.scale;
  c.i_c = std::abs(i_pll);
  c.phi_i = std::arg(i_pll);
  c.i_d0 = i_pll.real();
  c.i_q0 = -i_pll.imag();
  return s;
}

Eigen::SparseMatrix<Complex> dynamic_admittance(const NetworkStudy& study,
                                                std::optional<int> fault_node,
                                                Complex fault_admittance) {
  Eigen::SparseMatrix<Complex> y = admittance_matrix(study.grid);
  for (Eigen::Index i = 0; i < study.load_admittance.size(); ++i)
    y.coeffRef(i, i) += study.load_admittance[i];
  for (const Machine& m : study.machines) y.coeffRef(m.node, m.node) += 1.0 / Complex(0, m.xd);
  if (fault_node) y.coeffRef(*fault_node, *fault_node) += fault_admittance;
  y.makeCompressed();
  return y;
}

}  // namespace lyapkit

// The paper's multi-machine study (§V.C, Table VII, SPEC §6) set up on any MATPOWER case: the
// generator at the converter bus is replaced by a GFL converter delivering its P and a given
// Q, an extra impedance weakens the converter's connection, the other generators become
// classical machines (EMF behind x'd, swing equation, droop governor with a first-order lag),
// and the loads become impedances at their load-flow voltage.
#pragma once

#include <Eigen/Sparse>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "solvers/gfl/simulation.h"
#include "solvers/network/grid.h"
#include "solvers/network/load_flow.h"

namespace lyapkit {

// Where the extra impedance 0.03 + j0.3 p.u. "between bus 2 and bus 7" goes (the paper does not
// say): in series with the converter's branch (a new node between them) on the system base or
// on the converter's rating, in parallel with that branch, or not at all.
enum class ExtraImpedance { kSeries, kSeriesConverterBase, kParallel, kNone };
const char* extra_impedance_name(ExtraImpedance reading);
// "series" | "series-converter-base" | "parallel" | "none"; throws Error otherwise.
ExtraImpedance parse_extra_impedance(const std::string& text);

// `simulate`'s LVRT rule with the reactive-current gain k_q = 1 instead of 1.5. On the WSCC
// case with the series-converter-base reading, k_q ≤ 1 (with i_max 1.1 or 1.2 p.u.) reproduces
// the three outcomes of Fig. 13, while with k_q = 1.5 (GB/T 19964-2012's minimum) the converter
// keeps synchronism even without a reset; README "Multi-machine case" lists the scan.
inline LvrtOptions network_lvrt_defaults() {
  LvrtOptions lvrt;
  lvrt.k_q = 1.0;
  return lvrt;
}

struct ConverterOptions {
  int bus = 2;               // replaces the generator at this bus
  double rating_mva = 200;   // S_c, the base of its currents (Table VII)
  double q_mvar = 20;        // reactive power delivered at the operating point (Table VII)
  double kp = 20, ki = 500;  // PLL gains (Table VII)
  PllLimiterOptions limiter;
  LvrtOptions lvrt = network_lvrt_defaults();  // currents in p.u. of rating_mva
};

// Classical synchronous machines for every other in-service generator.
struct MachineOptions {
  double inertia_s = 4;         // H on rating_mva (Table VII "J_g")
  double rating_mva = 300;      // S_g (Table VII)
  double droop = 20;            // governor gain, p.u. power per p.u. frequency on rating_mva
  double governor_lag_s = 0.5;  // first-order lag of governor and turbine, s
  // Transient reactance x'd by generator bus, p.u. on the case's base MVA (Anderson & Fouad
  // Table 2.1 for the WSCC 9-bus machines).
  std::map<int, double> xd_prime = {{1, 0.0608}, {2, 0.1198}, {3, 0.1813}};
};

struct StudyOptions {
  ConverterOptions converter;
  MachineOptions machines;
  ExtraImpedance extra = ExtraImpedance::kSeriesConverterBase;
  Complex extra_z = {0.03, 0.3};  // p.u. (Table VII "Z_7")
  LoadFlowOptions load_flow;
  // Throws Error naming the field (with units) for a non-physical value.
  void validate(const char* where) const;
};

struct Machine {
  int node = 0;           // terminal node index
  int internal_id = 0;    // number of its internal EMF node (after the case's bus numbers)
  double xd = 0;          // p.u. on the base MVA
  double emf = 0;         // |E'|, p.u.
  double delta0 = 0;      // rotor angle at the operating point, rad
  double pm0 = 0;         // mechanical power = electrical power there, p.u.
  double two_h = 0;       // 2H on the base MVA, s
  double droop_gain = 0;  // governor gain on the base MVA, p.u. power per p.u. frequency
  double lag = 0;         // governor and turbine time constant, s
};

struct ConverterPoint {
  int node = 0;
  double scale = 0;           // rating / base MVA: converter p.u. current → system p.u.
  double i_c = 0;             // |I|, p.u. on the rating
  double phi_i = 0;           // angle of the current to the PLL d-axis (SPEC §1 φ_I), rad
  double i_d0 = 0, i_q0 = 0;  // p.u. on the rating (i_q0 > 0: delivers reactive power)
  double delta0 = 0;          // PLL angle = angle of the bus voltage, rad
  Complex s0;                 // P + jQ delivered, p.u. on the base MVA
};

struct NetworkStudy {
  StudyOptions options;  // validated; the simulation uses its converter and machine data
  Grid grid;             // the modified network; the converter bus is a PQ bus
  LoadFlowResult load_flow;
  std::vector<Machine> machines;
  ConverterPoint converter;
  std::optional<int> extra_node_id;  // the node the series readings add
  Eigen::VectorXcd load_admittance;  // per node, p.u.
};

// Builds the study from a case: checks the converter bus exists and has a generator,
// modifies the network, solves its load flow (Error if there is no operating point) and
// initialises machines and converter at it.
NetworkStudy prepare_study(const PowerCase& power_case, const StudyOptions& options);

// The admittance matrix of the dynamic network: branches, shunts, impedance loads and the
// machines' x'd to ground (their EMFs enter as Norton currents), plus a fault shunt of
// `fault_admittance` p.u. at node `fault_node` if given.
Eigen::SparseMatrix<Complex> dynamic_admittance(const NetworkStudy& study,
                                                std::optional<int> fault_node = std::nullopt,
                                                Complex fault_admittance = 0);

}  // namespace lyapkit

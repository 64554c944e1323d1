// A power network in per unit on its base MVA, as the load flow and the phasor simulation use
// it: nodes (the case's buses, plus any node a study adds) and π-model branches.
#pragma once

#include <Eigen/Sparse>
#include <complex>
#include <string>
#include <vector>

#include "solvers/network/case_file.h"

namespace lyapkit {

using Complex = std::complex<double>;

struct GridNode {
  int id = 0;  // the bus number shown to users
  BusType type = BusType::kPQ;
  Complex load;      // constant-power load P + jQ, p.u.
  Complex y_shunt;   // fixed shunt admittance G + jB, p.u. (B > 0 capacitive)
  Complex s_gen;     // specified generation: P for PV buses, P + jQ for PQ buses, p.u.
  double v_set = 1;  // voltage magnitude of slack and PV buses, p.u.
  double base_kv = 0;
};

// MATPOWER's branch model: series admittance y, total charging b split at both ends, and an
// ideal transformer of complex ratio tap = ratio·e^{j shift} at the from end.
struct GridBranch {
  int from = 0, to = 0;  // node indices
  Complex y_series;
  double b = 0;
  Complex tap = 1.0;
};

struct Grid {
  std::string source;
  double base_mva = 100;
  std::vector<GridNode> nodes;
  std::vector<GridBranch> branches;

  // Index of node `id`, or −1.
  int index(int id) const;
  // One past the largest node id: the number a study gives the next node it adds.
  int next_id() const;
};

// The case in per unit: loads and shunts from mpc.bus, generation and set points from mpc.gen
// (a PV or slack bus without an in-service generator is an Error).
Grid make_grid(const PowerCase& power_case);

// The bus admittance matrix of the branches and fixed shunts (not the loads).
Eigen::SparseMatrix<Complex> admittance_matrix(const Grid& grid);

}  // namespace lyapkit

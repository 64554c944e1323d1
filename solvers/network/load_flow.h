// Newton–Raphson load flow in polar coordinates (sparse Jacobian, Eigen SparseLU): slack,
// PV and PQ buses, constant-power loads; generator reactive limits are not enforced.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "solvers/network/grid.h"

namespace lyapkit {

struct LoadFlowOptions {
  int max_iterations = 30;
  double tolerance = 1e-10;  // largest P or Q mismatch, p.u.
  // Throws Error naming the field unless 1 ≤ max_iterations ≤ 1000 and 0 < tolerance < 1.
  void validate(const char* where) const;
};

struct LoadFlowResult {
  Eigen::VectorXcd v;               // node voltages, p.u., in grid.nodes order
  std::vector<Complex> generation;  // S_gen = S_injected + load per node, p.u.
  int iterations = 0;
  double mismatch = 0;  // largest P or Q mismatch at the solution, p.u.
};

// Solves the load flow of `grid`, starting from the set points (flat angles). Throws Error
// ("network: load flow did not converge ...", naming the largest mismatch and its bus) when
// Newton's method does not converge: usually no operating point exists.
LoadFlowResult solve_load_flow(const Grid& grid, const LoadFlowOptions& options = {});

}  // namespace lyapkit

#include "solvers/network/load_flow.h"

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <cmath>

#include "lib/error.h"

namespace lyapkit {

void LoadFlowOptions::validate(const char* where) const {
  if (max_iterations < 1 || max_iterations > 1000)
    throw Error(fmt::format("{}: max_iterations must be 1..1000, got {}", where, max_iterations));
  if (!(tolerance > 0 && tolerance < 1))
    throw Error(fmt::format("{}: tolerance must be in (0, 1) p.u., got {}", where, tolerance));
}

namespace {

// Unknown numbering: θ of every non-slack node, then |V| of every PQ node (−1: not unknown).
struct Unknowns {
  std::vector<int> theta, vm;
  int count = 0;
};

Unknowns number_unknowns(const Grid& grid) {
  const int n = static_cast<int>(grid.nodes.size());
  Unknowns u{std::vector<int>(n, -1), std::vector<int>(n, -1), 0};
  for (int i = 0; i < n; ++i)
    if (grid.nodes[i].type != BusType::kSlack) u.theta[i] = u.count++;
  for (int i = 0; i < n; ++i)
    if (grid.nodes[i].type == BusType::kPQ) u.vm[i] = u.count++;
  return u;
}

}  // namespace

LoadFlowResult solve_load_flow(const Grid& grid, const LoadFlowOptions& options) {
  options.validate("load flow");
  const int n = static_cast<int>(grid.nodes.size());
  const Eigen::SparseMatrix<Complex> y = admittance_matrix(grid);
  const Unknowns u = number_unknowns(grid);
  Eigen::VectorXcd v(n);
  Eigen::VectorXcd s_spec(n);
  for (int i = 0; i < n; ++i) {
    const GridNode& node = grid.nodes[i];
    v[i] = node.type == BusType::kPQ ? 1.0 : node.v_set;
    s_spec[i] = node.s_gen - node.load;
  }

  // Mismatch S_spec − V conj(Y V) on the unknowns' equations (P rows for θ, Q rows for |V|).
  auto mismatch = [&](const Eigen::VectorXcd& volts, Eigen::VectorXd* f, int* worst) {
    const Eigen::VectorXcd current = y * volts;
    f->resize(u.count);
    double largest = -1;
    for (int i = 0; i < n; ++i) {
      const Complex d = s_spec[i] - volts[i] * std::conj(current[i]);
      if (u.theta[i] >= 0) (*f)[u.theta[i]] = d.real();
      if (u.vm[i] >= 0) (*f)[u.vm[i]] = d.imag();
      const double size = std::max(u.theta[i] >= 0 ? std::abs(d.real()) : 0.0,
                                   u.vm[i] >= 0 ? std::abs(d.imag()) : 0.0);
      if (!(size <= largest)) largest = size, *worst = i;
    }
    return largest;
  };

  LoadFlowResult r;
  Eigen::VectorXd f;
  int worst = 0;
  r.mismatch = mismatch(v, &f, &worst);
  while (!(r.mismatch < options.tolerance)) {
    if (r.iterations == options.max_iterations || !std::isfinite(r.mismatch) || r.mismatch > 1e6)
      throw Error(fmt::format(
          "network: {}: load flow did not converge in {} iterations (largest mismatch {:.3g} "
          "p.u. at bus {}): there may be no operating point",
          grid.source, r.iterations, r.mismatch, grid.nodes[worst].id));
    // dS_i/dθ_k and dS_i/d|V_k| (MATPOWER's dSbus_dV) from the non-zeros of Y.
    const Eigen::VectorXcd current = y * v;
    std::vector<Eigen::Triplet<double>> jac;
    const Complex j(0, 1);
    for (int k = 0; k < y.outerSize(); ++k)
      for (Eigen::SparseMatrix<Complex>::InnerIterator it(y, k); it; ++it) {
        const int i = static_cast<int>(it.row());
        const Complex unit = v[k] / std::abs(v[k]);
        Complex ds_dtheta = -j * v[i] * std::conj(it.value() * v[k]);
        Complex ds_dvm = v[i] * std::conj(it.value() * unit);
        if (i == k) {
          ds_dtheta += j * v[i] * std::conj(current[i]);
          ds_dvm += std::conj(current[i]) * unit;
        }
        // Rows: the mismatch is S_spec − S, so J = dS/dx and the step is +J⁻¹ f.
        for (const auto& [column, d] :
             {std::pair{u.theta[k], ds_dtheta}, std::pair{u.vm[k], ds_dvm}}) {
          if (column < 0) continue;
          if (u.theta[i] >= 0) jac.emplace_back(u.theta[i], column, d.real());
          if (u.vm[i] >= 0) jac.emplace_back(u.vm[i], column, d.imag());
        }
      }
    Eigen::SparseMatrix<double> jm(u.count, u.count);
    jm.setFromTriplets(jac.begin(), jac.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(jm);
    if (lu.info() != Eigen::Success)
      throw Error(fmt::format("network: {}: load flow Jacobian is singular at iteration {}",
                              grid.source, r.iterations));
    const Eigen::VectorXd step = lu.solve(f);
    for (int i = 0; i < n; ++i) {
      double angle = std::arg(v[i]), magnitude = std::abs(v[i]);
      if (u.theta[i] >= 0) angle += step[u.theta[i]];
      if (u.vm[i] >= 0) magnitude += step[u.vm[i]];
      if (!(magnitude > 0)) magnitude = 1e-3;  // a wild step: the next mismatch says so
      v[i] = std::polar(magnitude, angle);
    }
    ++r.iterations;
    r.mismatch = mismatch(v, &f, &worst);
  }
  r.v = v;
  const Eigen::VectorXcd current = y * v;
  for (int i = 0; i < n; ++i)
    r.generation.push_back(v[i] * std::conj(current[i]) + grid.nodes[i].load);
  return r;
}

}  // namespace lyapkit

#include "solvers/network/grid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "lib/error.h"
#include "lib/units.h"

namespace lyapkit {

int Grid::index(int id) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id == id) return static_cast<int>(i);
  return -1;
}

int Grid::next_id() const {
  int top = 0;
  for (const GridNode& n : nodes) top = std::max(top, n.id);
  return top + 1;
}

Grid make_grid(const PowerCase& pc) {
  Grid grid;
  grid.source = pc.source;
  grid.base_mva = pc.base_mva;
  for (const CaseBus& b : pc.buses) {
    GridNode n;
    n.id = b.id;
    n.type = b.type;
    n.load = Complex(b.pd, b.qd) / pc.base_mva;
    n.y_shunt = Complex(b.gs, b.bs) / pc.base_mva;
    n.v_set = b.vm;
    n.base_kv = b.base_kv;
    const int g = pc.gen_index(b.id);
    if (g >= 0) {
      n.s_gen = Complex(pc.gens[g].pg, pc.gens[g].qg) / pc.base_mva;
      n.v_set = pc.gens[g].vg;
    } else if (b.type != BusType::kPQ) {
      throw Error(fmt::format("network: {}: bus {} is a {} bus without an in-service generator",
                              pc.source, b.id, b.type == BusType::kPV ? "PV" : "slack"));
    }
    grid.nodes.push_back(n);
  }
  for (const CaseBranch& br : pc.branches) {
    GridBranch g;
    g.from = grid.index(br.from);
    g.to = grid.index(br.to);
    g.y_series = 1.0 / Complex(br.r, br.x);
    g.b = br.b;
    g.tap = std::polar(br.ratio == 0 ? 1.0 : br.ratio, br.shift_deg * kPi / 180.0);
    grid.branches.push_back(g);
  }
  return grid;
}

Eigen::SparseMatrix<Complex> admittance_matrix(const Grid& grid) {
  const int n = static_cast<int>(grid.nodes.size());
  std::vector<Eigen::Triplet<Complex>> entries;
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, grid.nodes[i].y_shunt);
  for (const GridBranch& br : grid.branches) {
    const Complex ys = br.y_series, half = Complex(0, br.b / 2), t = br.tap;
    entries.emplace_back(br.from, br.from, (ys + half) / std::norm(t));
    entries.emplace_back(br.to, br.to, ys + half);
    entries.emplace_back(br.from, br.to, -ys / std::conj(t));
    entries.emplace_back(br.to, br.from, -ys / t);
  }
  Eigen::SparseMatrix<Complex> y(n, n);
  y.setFromTriplets(entries.begin(), entries.end());
  return y;
}

}  // namespace lyapkit

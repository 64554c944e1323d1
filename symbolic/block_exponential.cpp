#include "symbolic/block_exponential.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <map>

#include "lib/error.h"

namespace lyapkit {
namespace {

using Complex = std::complex<double>;

// Exponents closer than this (relative) are one exponent: a resonance, handled with t^n.
constexpr double kResonanceTolerance = 1e-10;
// Eigenvalues of one block closer than this (relative) make it numerically non-diagonalisable.
constexpr double kDistinctTolerance = 1e-8;

}  // namespace

BlockExponential::BlockExponential(const Eigen::MatrixXd& B, const std::vector<int>& blocks,
                                   const Eigen::VectorXd& scale, const Eigen::VectorXd& p0) {
  const int n = static_cast<int>(p0.size());
  unscale_ = scale.cwiseInverse();
  const Eigen::MatrixXd Bq = scale.asDiagonal() * B * unscale_.asDiagonal();
  const Eigen::VectorXd q0 = scale.cwiseProduct(p0);
  std::vector<int> offsets(blocks.size() + 1, 0);
  for (size_t b = 0; b < blocks.size(); ++b) offsets[b + 1] = offsets[b] + blocks[b];

  auto exponent_id = [&](Complex mu) {
    for (size_t e = 0; e < exponents_.size(); ++e) {
      const double gap = std::abs(mu - exponents_[e]) / std::max(1.0, std::abs(mu));
      if (gap <= kResonanceTolerance) return static_cast<int>(e);
      min_gap_ = std::min(min_gap_, gap);
    }
    exponents_.push_back(mu);
    return static_cast<int>(exponents_.size()) - 1;
  };

  // Per block: its solution as a map (exponent, power) → coefficient vector of the block's size.
  using Key = std::pair<int, int>;
  std::vector<std::map<Key, Eigen::VectorXcd>> solved(blocks.size());
  for (size_t m = 0; m < blocks.size(); ++m) {
    const int off = offsets[m], size = blocks[m];
    const Eigen::MatrixXd L = Bq.block(off, off, size, size);
    const Eigen::EigenSolver<Eigen::MatrixXd> es(L);
    if (es.info() != Eigen::Success)
      throw Error(fmt::format("atrm: eigen-decomposition of L_{} failed", m + 2));
    const Eigen::VectorXcd lambda = es.eigenvalues();
    const Eigen::MatrixXcd W = es.eigenvectors();
    for (int a = 0; a < size; ++a)
      for (int b = a + 1; b < size; ++b)
        if (std::abs(lambda[a] - lambda[b]) <=
            kDistinctTolerance * std::max(1.0, std::abs(lambda[a])))
          throw Error(fmt::format(
              "atrm: L_{} has a repeated eigenvalue {:.6g}{:+.6g}i (A has a repeated eigenvalue, "
              "or two monomials x^α of degree {} share α·λ for A's eigenvalues λ); the block "
              "closed form needs distinct eigenvalues",
              m + 2, lambda[a].real(), lambda[a].imag(), m + 2));
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(W);
    std::vector<int> ids(size);
    for (int r = 0; r < size; ++r) ids[r] = exponent_id(lambda[r]);

    // Forcing g(t) = Σ_{j<m} B_mj q_j(t), in L_m's eigen-coordinates.
    std::map<Key, Eigen::VectorXcd> forcing;
    for (size_t j = 0; j < m; ++j) {
      const Eigen::MatrixXcd Bmj = Bq.block(off, offsets[j], size, blocks[j]).cast<Complex>();
      if (Bmj.cwiseAbs().maxCoeff() == 0.0) continue;
      for (const auto& [key, c] : solved[j]) {
        auto it = forcing.find(key);
        const Eigen::VectorXcd g = Bmj * c;
        if (it == forcing.end())
          forcing.emplace(key, g);
        else
          it->second += g;
      }
    }
    std::map<Key, Eigen::VectorXcd> mine;
    auto add = [&](Key key, int r, Complex value) {
      auto it = mine.find(key);
      if (it == mine.end()) it = mine.emplace(key, Eigen::VectorXcd::Zero(size)).first;
      it->second += value * W.col(r);
    };
    Eigen::VectorXcd u0 = lu.solve(q0.segment(off, size).cast<Complex>());
    for (const auto& [key, g_block] : forcing) {
      const Eigen::VectorXcd g = lu.solve(g_block);
      const int e = key.first, power = key.second;
      for (int r = 0; r < size; ++r) {
        if (g[r] == Complex(0)) continue;
        if (e == ids[r]) {
          // Resonance: u' = μu + g t^n e^{μt} → particular g t^(n+1)/(n+1) e^{μt}, zero at 0.
          add({e, power + 1}, r, g[r] / static_cast<double>(power + 1));
          ++resonances_;
        } else {
          // (d/dt − μ)(e^{νt} Σ a_l t^l) = g t^n e^{νt}: a_n = g/(ν−μ), a_l = −(l+1)a_{l+1}/(ν−μ).
          const Complex d = exponents_[e] - lambda[r];
          Complex a = g[r] / d;
          for (int l = power; l >= 0; --l) {
            add({e, l}, r, a);
            if (l == 0) u0[r] -= a;  // the particular solution's value at t = 0
            a = -static_cast<double>(l) * a / d;
          }
        }
      }
    }
    for (int r = 0; r < size; ++r)
      if (u0[r] != Complex(0)) add({ids[r], 0}, r, u0[r]);
    solved[m] = std::move(mine);
  }
  // Gather the blocks into full-length terms.
  std::map<Key, Eigen::VectorXcd> all;
  for (size_t m = 0; m < blocks.size(); ++m)
    for (const auto& [key, c] : solved[m]) {
      auto it = all.find(key);
      if (it == all.end()) it = all.emplace(key, Eigen::VectorXcd::Zero(n)).first;
      it->second.segment(offsets[m], blocks[m]) += c;
    }
  for (auto& [key, c] : all) terms_.push_back({key.first, key.second, std::move(c)});
}

Eigen::VectorXd BlockExponential::at(double t) const {
  Eigen::VectorXcd q = Eigen::VectorXcd::Zero(unscale_.size());
  for (const auto& term : terms_) {
    Complex w = std::exp(exponents_[term.exponent] * t);
    if (term.power > 0) w *= std::pow(t, term.power);
    q += w * term.c;
  }
  return unscale_.cwiseProduct(q.real());
}

}  // namespace lyapkit

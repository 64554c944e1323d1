#include "lib/poly/multi_index.h"

#include <fmt/format.h>

#include <map>
#include <mutex>
#include <numeric>
#include <utility>

#include "lib/error.h"
#include "lib/poly/shared_order_internal.h"

namespace lyapkit {
namespace {

constexpr int kMaxMonomialDegree = 60;

// All exponent vectors of total degree d in n variables, descending lexicographic order.
void enumerate(int n, int d, MultiIndex& prefix, std::vector<MultiIndex>& out) {
  const int used = static_cast<int>(prefix.size());
  if (used == n - 1) {
    prefix.push_back(d);
    out.push_back(prefix);
    prefix.pop_back();
    return;
  }
  for (int v = d; v >= 0; --v) {
    prefix.push_back(v);
    enumerate(n, d - v, prefix, out);
    prefix.pop_back();
  }
}

}  // namespace

int total_degree(const MultiIndex& alpha) { return std::accumulate(alpha.begin(), alpha.end(), 0); }

MonomialOrder::MonomialOrder(int n, int max_degree) : n_(n), max_degree_(max_degree) {
  if (n < 1 || n > kMaxStates)
    throw Error(
        fmt::format("MonomialOrder: number of states must be 1..{}, got {}", kMaxStates, n));
  if (max_degree < 0 || max_degree > kMaxMonomialDegree)
    throw Error(
        fmt::format("MonomialOrder: degree must be 0..{}, got {}", kMaxMonomialDegree, max_degree));
  // stars_(m, e) = C(m + e, e) for m = 0..n, e = 0..max_degree (Pascal's rule).
  const int w = max_degree + 1;
  stars_.assign((n + 1) * w, 1);
  for (int m = 1; m <= n; ++m)
    for (int e = 1; e <= max_degree; ++e)
      stars_[m * w + e] = stars_[(m - 1) * w + e] + stars_[m * w + e - 1];
  for (int d = 0; d <= max_degree; ++d) {
    MultiIndex prefix;
    monomials_.emplace_back();
    enumerate(n, d, prefix, monomials_.back());
    LYAPKIT_ASSERT(static_cast<int>(monomials_.back().size()) == size(d));
  }
}

int MonomialOrder::size(int d) const { return d == 0 ? 1 : static_cast<int>(stars(n_ - 1, d)); }

int MonomialOrder::index(const int* alpha) const {
  int remaining = 0;
  for (int i = 0; i < n_; ++i) remaining += alpha[i];
  LYAPKIT_ASSERT(remaining <= max_degree_);
  // Monomials before α: for each position i, those agreeing on α_1..α_(i−1) with a larger
  // exponent at i; Σ_{v > α_i} C(m − 1 + r − v, r − v) = C(m + E, E), E = r − α_i − 1, m = n − i
  // − 1.
  std::int64_t rank = 0;
  for (int i = 0; i + 1 < n_; ++i) {
    LYAPKIT_ASSERT(alpha[i] >= 0);
    const int e = remaining - alpha[i] - 1;
    if (e >= 0) rank += stars(n_ - i - 1, e);
    remaining -= alpha[i];
  }
  return static_cast<int>(rank);
}

std::shared_ptr<const MonomialOrder> internal::shared_monomial_order(int n, int max_degree) {
  static std::mutex mutex;
  static std::map<std::pair<int, int>, std::shared_ptr<const MonomialOrder>> orders;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto found = orders.find({n, max_degree});
  if (found != orders.end()) return found->second;
  auto order = std::make_shared<const MonomialOrder>(n, max_degree);  // throws for bad sizes
  orders.emplace(std::make_pair(n, max_degree), order);
  return order;
}

}  // namespace lyapkit

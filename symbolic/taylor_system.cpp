#include "symbolic/taylor_system.h"

#include "lib/error.h"
#include "symbolic/rational_internal.h"
#include "symbolic/taylor_system_internal.h"

namespace lyapkit {

TaylorSystem::TaylorSystem(std::shared_ptr<const TaylorSystemData> data) : data_(std::move(data)) {
  LYAPKIT_ASSERT(data_ && data_->rhs);
  for (int n = 0; n < 2; ++n) {
    const auto& exact = data_->parts[n];
    LYAPKIT_ASSERT(exact.size() == data_->parts[0].size() && exact.size() >= 2);
    for (int k = 1; k < static_cast<int>(exact.size()); ++k) {
      LYAPKIT_ASSERT(static_cast<int>(exact[k].size()) == k + 1);
      Polynomial2 p(k);
      for (int i = 0; i <= k; ++i) p.at(i, k - i) = internal::to_double(exact[k][i]);
      parts_[n].push_back(std::move(p));
    }
  }
}

int TaylorSystem::order() const { return static_cast<int>(parts_[0].size()); }

Eigen::Matrix2d TaylorSystem::linear_part() const {
  Eigen::Matrix2d a;
  for (int n = 0; n < 2; ++n) {
    a(n, 0) = parts_[n][0].at(1, 0);
    a(n, 1) = parts_[n][0].at(0, 1);
  }
  return a;
}

const Polynomial2& TaylorSystem::part(int component, int k) const {
  LYAPKIT_ASSERT(component >= 0 && component < 2 && k >= 1 && k <= order());
  return parts_[component][k - 1];
}

Polynomial2 TaylorSystem::truncated(int component) const {
  Polynomial2 sum(order());
  for (int k = 1; k <= order(); ++k)
    for (int i = 0; i <= k; ++i) sum.at(i, k - i) = part(component, k).at(i, k - i);
  return sum;
}

std::vector<RationalTerm> TaylorSystem::exact_terms(int component) const {
  LYAPKIT_ASSERT(component >= 0 && component < 2);
  std::vector<RationalTerm> out;
  const auto& exact = data_->parts[component];
  for (int k = 1; k <= order(); ++k)
    for (int i = k; i >= 0; --i)
      if (!cln::zerop(exact[k][i])) out.push_back({i, k - i, internal::to_string(exact[k][i])});
  return out;
}

Eigen::Vector2d TaylorSystem::rhs(const Eigen::Vector2d& x) const { return data_->rhs(x); }

const std::string& TaylorSystem::description() const { return data_->description; }

}  // namespace lyapkit

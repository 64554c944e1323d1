// ẋ = f(x) of a 2-state system in shifted coordinates (x1 = δ − δ_s, x2 = ω), the dynamics that
// the level search and the Lyapunov checks evaluate: point by point, and for many points at once
// where the field has a vectorised form (the GFL post-fault field does).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <type_traits>
#include <utility>

namespace lyapkit {

class VectorField {
 public:
  using Point = std::function<Eigen::Vector2d(const Eigen::Vector2d&)>;
  // (f1[k], f2[k]) = f(x1[k], x2[k]) for k < n.
  using Batch =
      std::function<void(int n, const double* x1, const double* x2, double* f1, double* f2)>;

  VectorField() = default;
  // Any callable Eigen::Vector2d(const Eigen::Vector2d&); its batch form calls it point by point.
  template <class F, class = std::enable_if_t<
                         !std::is_same_v<std::decay_t<F>, VectorField> &&
                         std::is_invocable_r_v<Eigen::Vector2d, const F&, const Eigen::Vector2d&>>>
  VectorField(F point) : point_(std::move(point)) {}  // implicit, as std::function
  // `batch` must agree with `point` to rounding.
  VectorField(Point point, Batch batch) : point_(std::move(point)), batch_(std::move(batch)) {}

  explicit operator bool() const { return static_cast<bool>(point_); }
  Eigen::Vector2d operator()(const Eigen::Vector2d& x) const { return point_(x); }
  void operator()(int n, const double* x1, const double* x2, double* f1, double* f2) const {
    if (batch_) return batch_(n, x1, x2, f1, f2);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d fx = point_(Eigen::Vector2d(x1[k], x2[k]));
      f1[k] = fx[0];
      f2[k] = fx[1];
    }
  }

 private:
  Point point_;
  Batch batch_;
};

}  // namespace lyapkit

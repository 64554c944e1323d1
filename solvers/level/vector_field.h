// ẋ = f(x) of an n-state system in shifted coordinates (the equilibrium at the origin), the
// dynamics that the level search and the Lyapunov checks evaluate: point by point, and for many
// points at once where the field has a vectorised form (the GFL post-fault field does).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <type_traits>
#include <utility>

namespace lyapkit {

class VectorField {
 public:
  using Point = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;
  // dx[i·count + k] = f_i(point k), with x[j·count + k] state j of point k, for k < count.
  using Batch = std::function<void(int count, const double* x, double* dx)>;

  VectorField() = default;
  // Any callable taking the state (Eigen::VectorXd, or Eigen::Vector2d for 2 states) and
  // returning f; its batch form calls it point by point.
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, VectorField> &&
                                              std::is_constructible_v<Point, F>>>
  VectorField(F point) : point_(std::move(point)) {}  // implicit, as std::function
  // `batch` must agree with `point` to rounding.
  VectorField(Point point, Batch batch) : point_(std::move(point)), batch_(std::move(batch)) {}

  explicit operator bool() const { return static_cast<bool>(point_); }
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const { return point_(x); }
  // `dimension` states per point.
  void operator()(int dimension, int count, const double* x, double* dx) const {
    if (batch_) return batch_(count, x, dx);
    Eigen::VectorXd xk(dimension);
    for (int k = 0; k < count; ++k) {
      for (int j = 0; j < dimension; ++j) xk[j] = x[j * count + k];
      const Eigen::VectorXd fk = point_(xk);
      for (int j = 0; j < dimension; ++j) dx[j * count + k] = fk[j];
    }
  }

 private:
  Point point_;
  Batch batch_;
};

}  // namespace lyapkit

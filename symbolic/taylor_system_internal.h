// The exact side of TaylorSystem. Internal: includes CLN, so only symbolic/*.cpp may include it.
#pragma once

#include <cln/rational.h>

#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "symbolic/taylor_system.h"

namespace lyapkit {

// A homogeneous polynomial of degree size() − 1: c[i] multiplies x1^i x2^(degree − i).
template <class Scalar>
using HomogeneousForm = std::vector<Scalar>;

struct TaylorSystemData {
  // parts[n][k] = F_k of component n, k = 0..order; parts[n][0] is the constant, always 0.
  std::array<std::vector<HomogeneousForm<cln::cl_RA>>, 2> parts;
  std::function<Eigen::Vector2d(const Eigen::Vector2d&)> rhs;
  std::string description;
};

}  // namespace lyapkit

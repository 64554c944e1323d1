// One MonomialOrder per (n, max_degree), shared by the polynomials and Taylor data that use it:
// an order is immutable, and making one per polynomial (its monomial lists) cost more than the
// 2-state Zubov solve it served. Internal to lib/poly and symbolic.
#pragma once

#include <memory>

#include "lib/poly/multi_index.h"

namespace lyapkit::internal {

// Thread-safe. Throws Error as MonomialOrder (nothing is kept for bad sizes).
std::shared_ptr<const MonomialOrder> shared_monomial_order(int n, int max_degree);

}  // namespace lyapkit::internal

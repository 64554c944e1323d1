#include "solvers/methods/phi_tuning.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <vector>

#include "lib/error.h"

namespace lyapkit {

namespace {

// φ positive definite with q0 = 1 ⇔ q2 > q1²/4: search over (q1, s), q2 = q1²/4 + e^s.
std::array<double, 3> phi_of(const std::vector<double>& u) {
  return {1.0, u[0], 0.25 * u[0] * u[0] + std::exp(u[1])};
}

struct Search {
  const TaylorSystem& system;
  const VectorField& f;
  const PhiTuningOptions& options;
  const std::function<void(const PhiTuningResult&)>& progress;
  PhiTuningResult best;
  int evaluations = 0;

  double area(const std::array<double, 3>& q, double* c) {
    ZubovOptions zo;
    zo.degree = options.degree;
    zo.q = {q.begin(), q.end()};
    zo.arithmetic = Arithmetic::kDouble;
    const Polynomial V = zubov(system, zo).V;
    const CriticalLevelResult level = critical_level(V, f, options.level);
    if (!level.verified || !level.c) return 0.0;
    *c = *level.c;
    return sublevel_area(V, *level.c, options.level);
  }

  double operator()(const std::vector<double>& u) {
    const auto q = phi_of(u);
    double c = 0;
    const double a = area(q, &c);
    ++evaluations;
    if (a > best.area) {
      best.q = q;
      best.area = a;
      best.c = c;
    }
    best.evaluations = evaluations;
    if (progress) progress(best);
    return a;
  }
};

}  // namespace

void PhiTuningOptions::validate(const char* where) const {
  if (max_evaluations < 4 || max_evaluations > kMaxPhiTuningEvaluations)
    throw Error(fmt::format("{}: max_evaluations must be 4..{}, got {}", where,
                            kMaxPhiTuningEvaluations, max_evaluations));
  if (degree < kMinZubovDegree || degree > kMaxZubovDegree)
    throw Error(fmt::format("{}: degree must be {}..{}, got {}", where, kMinZubovDegree,
                            kMaxZubovDegree, degree));
  level.validate(fmt::format("{}: level", where).c_str());
}

PhiTuningResult tune_phi(const TaylorSystem& system, const VectorField& f,
                         const std::array<double, 3>& q_start, const PhiTuningOptions& options,
                         const std::function<void(const PhiTuningResult&)>& progress) {
  if (!phi_positive_definite({q_start.begin(), q_start.end()}, 2))
    throw Error("tune-phi: the starting phi must be positive definite");
  options.validate("tune-phi");
  const double q1 = q_start[1] / q_start[0], q2 = q_start[2] / q_start[0];
  std::vector<double> u = {q1, std::log(q2 - 0.25 * q1 * q1)};
  Search search{system, f, options, progress, {}, 0};
  search.best.q = phi_of(u);
  try {
    nlopt::opt opt(nlopt::LN_BOBYQA, 2);
    opt.set_lower_bounds({u[0] - 2.0, std::log(1e-4)});
    opt.set_upper_bounds({u[0] + 2.0, std::log(1e2)});
    u[1] = std::clamp(u[1], std::log(1e-4), std::log(1e2));
    opt.set_initial_step({0.2, 0.7});
    opt.set_max_objective([](const std::vector<double>& x, std::vector<double>&,
                             void* data) { return (*static_cast<Search*>(data))(x); },
                          &search);
    opt.set_maxeval(options.max_evaluations);
    opt.set_xtol_rel(1e-4);
    double value = 0;
    try {
      opt.optimize(u, value);
    } catch (const nlopt::roundoff_limited&) {
      // the best trial is kept in search.best
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(fmt::format("tune-phi: NLopt failed: {}", e.what()));
  }
  PhiTuningResult result = search.best;
  result.message =
      result.area > 0
          ? fmt::format("best verified region {:.4g} rad^2/s after {} trials", result.area,
                        result.evaluations)
          : fmt::format("no trial gave a verified region in {} trials", result.evaluations);
  return result;
}

}  // namespace lyapkit

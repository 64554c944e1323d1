#include "solvers/classify.h"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "lib/error.h"
#include "lib/units.h"

namespace lyapkit {

void ClassifyOptions::validate(const char* where) const {
  if (!(t_max > 0 && t_max <= kMaxClassifyTime))
    throw Error(fmt::format("{}: classify.t_max must be in (0, {:g}] s, got {:g}", where,
                            kMaxClassifyTime, t_max));
  if (max_revolutions < 1 || max_revolutions > kMaxRevolutions)
    throw Error(fmt::format("{}: classify.max_revolutions must be in [1, {}], got {}", where,
                            kMaxRevolutions, max_revolutions));
  if (!(capture_radius > 0 && std::isfinite(capture_radius)))
    throw Error(fmt::format("{}: classify.capture_radius must be a finite number > 0, got {:g}",
                            where, capture_radius));
  ode.validate(where);
}

Outcome classify(const StageModel& stage, double sep_delta, const Vec2& x0,
                 const ClassifyOptions& options) {
  options.validate("classify");
  if (!(std::isfinite(sep_delta) && x0.allFinite()))
    throw Error(fmt::format("classify: sep_delta and x0 must be finite, got {:g} and ({:g}, {:g})",
                            sep_delta, x0[0], x0[1]));
  const double omega_n = std::sqrt(-stage.jacobian({sep_delta, 0.0})(1, 0));
  const double slip_limit = 2.0 * kPi * options.max_revolutions;
  Outcome out;
  std::vector<Vec2> path;
  if (options.record_path) path.push_back(x0);
  double last_delta = x0[0];
  auto observe = [&](double t, const Vec2& x) {
    last_delta = x[0];
    if (options.record_path) path.push_back(x);
    const double k = std::round((x[0] - sep_delta) / (2.0 * kPi));
    if (std::abs(x[0] - sep_delta - 2.0 * kPi * k) < options.capture_radius &&
        std::abs(x[1]) < options.capture_radius * omega_n) {
      out = {true, static_cast<int>(k), t, fmt::format("settled on SEP {:+d}", int(k))};
      return false;
    }
    if (std::abs(x[0] - sep_delta) > slip_limit) {
      out = {false, 0, t,
             fmt::format("loss of synchronism: delta more than {} turns from the SEP",
                         options.max_revolutions)};
      return false;
    }
    return true;
  };
  const auto end = integrate([&stage](const Vec2& x) { return stage.rhs(x); }, x0, 0.0,
                             options.t_max, options.ode, {}, observe);
  if (!end.observer_stop)
    out = {false, 0, end.t,
           fmt::format("loss of synchronism: not settled within {} s", options.t_max)};
  out.slips = static_cast<int>(std::trunc((last_delta - x0[0]) / (2.0 * kPi)));
  out.path = std::move(path);
  return out;
}

}  // namespace lyapkit

#include "solvers/domain/omega_cr.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "lib/error.h"
#include "lib/units.h"

namespace lyapkit {

void OmegaCrOptions::validate(const char* where) const {
  if (!(std::isfinite(step) && step >= 1e-3))
    throw Error(
        fmt::format("{}: step must be a finite number >= 0.001 rad/s, got {:g}", where, step));
  if (omega_top && !std::isfinite(*omega_top))
    throw Error(
        fmt::format("{}: omega_top must be a finite number (rad/s), got {:g}", where, *omega_top));
  if (!(los_tolerance > 0 && los_tolerance < 1))
    throw Error(fmt::format("{}: los_tolerance must be in (0, 1), got {:g}", where, los_tolerance));
  if (!(std::isfinite(zero_gap) && zero_gap >= 0 && zero_gap < 1e-2))
    throw Error(fmt::format("{}: zero_gap must be in [0, 0.01) rad, got {:g}", where, zero_gap));
  if (!(std::isfinite(refine_tol) && refine_tol >= 1e-9))
    throw Error(fmt::format("{}: refine_tol must be a finite number >= 1e-9 rad/s, got {:g}", where,
                            refine_tol));
}

void OmegaCrOptions::check_scan_lines(const char* where, double omega_lo, double omega_hi) const {
  const double top = omega_top.value_or(omega_hi - 0.5 * step);
  const double lines = std::floor((top - omega_lo) / step);
  if (lines > kMaxScanLines)
    throw Error(
        fmt::format("{}: step {:g} rad/s gives {:.0f} scanned lines over omega in [{:g}, "
                    "{:g}] rad/s; at most "
                    "{} are allowed (raise step or narrow the box)",
                    where, step, lines, omega_lo, top, kMaxScanLines));
}

namespace {

void require_periodic(const StabilityDomain& domain, const char* where) {
  if (!domain.period())
    throw Error(fmt::format(
        "{}: the LOS/omega_cr analysis needs a periodic first state (a PLL or machine angle); "
        "this domain's first state is not periodic",
        where));
}

}  // namespace

LineLos line_los(const StabilityDomain& domain, double omega, double zero_gap) {
  if (!std::isfinite(omega))
    throw Error(fmt::format("line_los: omega must be a finite number (rad/s), got {:g}", omega));
  if (!(std::isfinite(zero_gap) && zero_gap >= 0 && zero_gap < 1e-2))
    throw Error(fmt::format("line_los: zero_gap must be in [0, 0.01) rad, got {:g}", zero_gap));
  require_periodic(domain, "line_los");
  const DomainLine line = domain.line(omega);
  LineLos out;
  out.omega = omega;
  out.simulations = line.simulations;
  if (line.widest_los < 0) return out;  // no LOS arc (the widest one's centre is simulated)
  double los = 0;
  int simulated = 0;  // thin arcs' centres simulated here
  for (size_t k = 0; k < line.arcs.size(); ++k) {
    const Arc& a = line.arcs[k];
    if (!a.fate.los) continue;
    if (a.hi - a.lo < zero_gap) {
      ThinLosArc thin{a.lo, a.hi, std::nullopt};
      if (static_cast<int>(k) == line.widest_los) {
        thin.centre = line.widest_los_outcome;
      } else if (simulated < kMaxThinArcSimulations) {
        thin.centre = domain.simulate({0.5 * (a.lo + a.hi), omega});
        ++simulated;
      }
      out.thin_arcs.push_back(thin);
      if (!thin.counted()) continue;
    }
    los += a.hi - a.lo;
  }
  out.simulations += simulated;
  const Arc& widest = line.arcs[static_cast<size_t>(line.widest_los)];
  out.fraction = los / *domain.period();
  out.widest_gap = widest.hi - widest.lo;
  out.gap_center = 0.5 * (widest.lo + widest.hi);
  out.witness = line.widest_los_outcome;
  return out;
}

namespace {

// Bisects [ok, bad] in ω on `good(line)` to tol; returns the final bracket.
std::pair<double, double> refine(const std::function<bool(double)>& good, double ok, double bad,
                                 double tol) {
  while (bad - ok > tol) {
    const double mid = 0.5 * (ok + bad);
    (good(mid) ? ok : bad) = mid;
  }
  return {ok, bad};
}

}  // namespace

OmegaCrResult omega_cr(const StabilityDomain& domain, const OmegaCrOptions& options) {
  options.validate("omega_cr");
  options.check_scan_lines("omega_cr", domain.box().omega_lo, domain.box().omega_hi);
  require_periodic(domain, "omega_cr");
  OmegaCrResult result;
  const double bottom = domain.box().omega_lo + options.step;
  const double top = options.omega_top.value_or(domain.box().omega_hi - 0.5 * options.step);
  const long n = static_cast<long>(std::floor((top - bottom) / options.step + 1e-9)) + 1;
  for (long i = 0; i < n; ++i) {
    result.lines.push_back(line_los(domain, bottom + options.step * i, options.zero_gap));
    result.simulations += result.lines.back().simulations;
  }

  auto fraction_at = [&](double w) {
    const LineLos l = line_los(domain, w, options.zero_gap);
    result.simulations += l.simulations;
    return l.fraction;
  };
  auto strict_ok = [&](double w) { return fraction_at(w) == 0.0; };
  auto practical_ok = [&](double w) { return fraction_at(w) < options.los_tolerance; };

  // Scan upward; the first failing line closes the bracket.
  auto find = [&](const std::function<bool(const LineLos&)>& line_ok,
                  const std::function<bool(double)>& ok, std::optional<double>& value,
                  std::optional<double>(&bracket)[2]) {
    std::optional<double> last_ok;
    for (const auto& line : result.lines) {
      if (line_ok(line)) {
        last_ok = line.omega;
        continue;
      }
      if (last_ok) {
        const auto [a, b] = refine(ok, *last_ok, line.omega, options.refine_tol);
        value = a;
        bracket[0] = a;
        bracket[1] = b;
      } else {
        bracket[1] = line.omega;
      }
      return;
    }
    value = last_ok;  // no failing line up to omega_top
    bracket[0] = last_ok;
  };
  find([](const LineLos& l) { return l.fraction == 0.0; }, strict_ok, result.strict,
       result.strict_bracket);
  find([&](const LineLos& l) { return l.fraction < options.los_tolerance; }, practical_ok,
       result.practical, result.practical_bracket);
  return result;
}

std::string omega_cr_note(const OmegaCrResult& cr, const OmegaCrOptions& options) {
  if (cr.lines.empty() || (cr.strict && cr.practical)) return "";
  const LineLos& first = cr.lines.front();
  std::vector<std::string> notes;
  if (!cr.strict)
    notes.push_back(
        fmt::format("no strict omega_cr: the lowest scanned line, omega = {:g} rad/s, has LOS "
                    "(fraction {:.3g})",
                    first.omega, first.fraction));
  if (!cr.practical)
    notes.push_back(fmt::format(
        "no practical omega_cr: the LOS fraction {:.3g} of the lowest scanned line is not below "
        "los_tolerance = {:g}",
        first.fraction, options.los_tolerance));
  return fmt::format("{}", fmt::join(notes, "; "));
}

std::string thin_los_note(const OmegaCrOptions& options) {
  return fmt::format(
      "an LOS arc narrower than {:g} rad counts for omega_cr unless its centre, simulated, "
      "settles (then it is tracing error and excluded)",
      options.zero_gap);
}

std::string thin_los_json(const OmegaCrResult& cr, const OmegaCrOptions& options) {
  nlohmann::json thin = nlohmann::json::array();
  for (const LineLos& l : cr.lines)
    for (const ThinLosArc& a : l.thin_arcs) {
      nlohmann::json arc = {{"omega", l.omega},
                            {"lo", a.lo},
                            {"hi", a.hi},
                            {"width", a.hi - a.lo},
                            {"delta", 0.5 * (a.lo + a.hi)},
                            {"simulated", a.centre.has_value()},
                            {"counted", a.counted()}};
      if (a.centre)
        arc.update({{"settled", a.centre->settled},
                    {"slips", a.centre->slips},
                    {"fate", a.centre->reason}});
      thin.push_back(arc);
    }
  const std::string note = omega_cr_note(cr, options);
  const nlohmann::json j = {
      {"omega_cr_note", note.empty() ? nlohmann::json() : nlohmann::json(note)},
      {"thin_los_arcs", thin},
      {"thin_los_width", options.zero_gap},
      {"thin_los_note", thin_los_note(options)}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace lyapkit

#include "solvers/domain/domain_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iterator>
#include <nlohmann/json.hpp>

#include "solvers/report_json_internal.h"

namespace lyapkit {

using internal::json_text;
using internal::optional_json;
using nlohmann::json;

namespace {

std::string fate_text(const Fate& f) {
  return f.los ? "loss of synchronism" : fmt::format("SEP {:+d}", f.sep);
}

// The closed orbits about the SEP: part of ∂A (the stable manifolds are the rest).
std::vector<const PeriodicOrbit*> closed_orbits(const StabilityDomain& domain) {
  std::vector<const PeriodicOrbit*> out;
  for (const PeriodicOrbit& o : domain.orbits())
    if (o.sign == 0) out.push_back(&o);
  return out;
}

json points_json(const std::vector<Vec2>& points) {
  json line = json::array();
  for (const Vec2& x : points) line.push_back({x[0], x[1]});
  return line;
}

// The model file's keys of `sd --json` (empty for the built-in).
json model_json(const std::optional<DomainModel>& m, const char* reference) {
  if (!m) return json::object();
  return {{"model", m->name},
          {"source", m->source},
          {"states", m->states},
          {"units", m->units},
          {"reference", reference}};
}

json boundary_json(const StabilityDomain& domain) {
  json boundary = json::array(), curves = json::array();
  for (const ManifoldBranch& b : domain.boundary()) {
    boundary.push_back(points_json(b.points));
    curves.push_back({{"uep", {b.points.front()[0], b.points.front()[1]}},
                      {"side", b.side},
                      {"end", branch_end_name(b.end)},
                      {"points", b.points.size()},
                      {"left", fate_text(b.left)},
                      {"right", fate_text(b.right)}});
  }
  for (const PeriodicOrbit* o : closed_orbits(domain)) {
    boundary.push_back(points_json(o->points));
    curves.push_back({{"closed_orbit", true},
                      {"points", o->points.size()},
                      {"inside", "SEP +0"},
                      {"outside", "does not settle on the SEP"}});
  }
  return {{"boundary", boundary}, {"boundary_curves", curves}};
}

json omega_cr_json(const std::optional<OmegaCrResult>& cr, const OmegaCrOptions& omega) {
  if (!cr)
    return {{"omega_cr", nullptr},
            {"omega_cr_bracket", {nullptr, nullptr}},
            {"omega_cr_practical", nullptr},
            {"omega_cr_practical_bracket", {nullptr, nullptr}},
            {"omega_cr_note", "no LOS/omega_cr analysis: the model's first state is not periodic"},
            {"los_fraction", json::array()}};
  json los = json::array(), witnesses = json::array();
  for (const LineLos& l : cr->lines) {
    los.push_back({l.omega, l.fraction});
    if (l.witness)
      witnesses.push_back({{"delta", l.gap_center},
                           {"omega", l.omega},
                           {"width", l.widest_gap},
                           {"settled", l.witness->settled},
                           {"slips", l.witness->slips},
                           {"fate", l.witness->reason}});
  }
  json j = {{"omega_cr", optional_json(cr->strict)},
            {"omega_cr_bracket",
             {optional_json(cr->strict_bracket[0]), optional_json(cr->strict_bracket[1])}},
            {"omega_cr_practical", optional_json(cr->practical)},
            {"omega_cr_practical_bracket",
             {optional_json(cr->practical_bracket[0]), optional_json(cr->practical_bracket[1])}},
            {"los_tolerance", omega.los_tolerance},
            {"los_fraction", los},
            {"los_witnesses", witnesses},
            {"simulations", cr->simulations}};
  j.update(json::parse(thin_los_json(*cr, omega)));
  return j;
}

// How a domain's two states are named in its text: the GFL's δ (rad) and ω (rad/s), or a
// model file's states.
struct DomainLabels {
  std::string title;  // "the SEP" or "the SEP of model NAME (2 states)"
  std::string name[2], unit[2];
  std::string area_unit, period;  // "rad^2/s", "2pi"
};

DomainLabels labels_of(const std::optional<DomainModel>& m) {
  if (!m) return {"the SEP", {"delta", "omega"}, {"rad", "rad/s"}, "rad^2/s", "2pi"};
  return {fmt::format("the SEP of model {} (2 states)", m->name),
          {m->states[0], m->states[1]},
          {m->units[0], m->units[1]},
          m->volume_unit,
          m->period ? fmt::format("{:g} {}", *m->period, m->units[0]) : ""};
}

// The box, the boundary's curves and the area.
void add_boundary(std::string& out, const TracedDomain& d, const DomainLabels& labels) {
  auto to = std::back_inserter(out);
  const Box& box = d.domain.box();
  const Vec2& sep = d.domain.sep();
  const auto& [n0, n1] = labels.name;
  const auto& [u0, u1] = labels.unit;
  fmt::format_to(to,
                 "Stability domain of {} ({:.6f} {}, {:g} {}) by trajectory reversing (SPEC §2)\n",
                 labels.title, sep[0], u0, sep[1], u1);
  fmt::format_to(to, "Box: {} in [{:.4f}, {:.4f}] {}, {} in [{:g}, {:g}] {}\n", n0, box.delta_lo,
                 box.delta_hi, u0, n1, box.omega_lo, box.omega_hi, u1);
  std::vector<std::string> ueps;
  for (const ManifoldBranch& b : d.domain.boundary())
    if (b.side == 1) ueps.push_back(fmt::format("{:.6f} {}", b.points.front()[0], u0));
  std::reverse(ueps.begin(), ueps.end());  // the shift-0 copy of each UEP first
  if (!ueps.empty()) {
    const std::string last = ueps.back();
    ueps.pop_back();
    fmt::format_to(to, "Boundary: stable manifolds of the UEPs {}{}{}\n", fmt::join(ueps, ", "),
                   ueps.empty() ? "" : " and ", last);
  }
  for (const ManifoldBranch& b : d.domain.boundary())
    fmt::format_to(
        to, "  UEP {:9.5f} {}, branch {:+d}: {:5d} points, ends at ({:.4f} {}, {:.4f} {}) [{}]\n",
        b.points.front()[0], u0, b.side, b.points.size(), b.points.back()[0], u0,
        b.points.back()[1], u1, branch_end_name(b.end));
  for (const PeriodicOrbit* o : closed_orbits(d.domain))
    fmt::format_to(to, "Boundary: the closed orbit about the SEP ({} points; A is its inside)\n",
                   o->points.size());
  fmt::format_to(to, "Area of the domain inside the box: {:.4f}{}\n", d.area,
                 unit_suffix(labels.area_unit));
}

// The thin LOS arcs of the scanned lines: how many count, and the first few with their fates.
void add_thin_arcs(std::string& out, const OmegaCrResult& cr, const OmegaCrOptions& omega,
                   const std::string& u0, const std::string& u1) {
  constexpr int kShown = 10;
  int total = 0, counted = 0, unsimulated = 0;
  for (const LineLos& l : cr.lines)
    for (const ThinLosArc& a : l.thin_arcs) {
      ++total;
      counted += a.counted();
      unsimulated += !a.centre;
    }
  if (total == 0) return;
  auto to = std::back_inserter(out);
  fmt::format_to(to,
                 "\nThin LOS arcs on the scanned lines: {} ({} counted, {} of them unsimulated; {} "
                 "excluded);\n{}\n",
                 total, counted, unsimulated, total - counted, thin_los_note(omega));
  fmt::format_to(to, "{:>12} {:>15} {:>11} {:>6}  {}\n", u1, "centre " + u0, "width " + u0,
                 "counts", "simulated fate of the centre");
  int shown = 0;
  for (const LineLos& l : cr.lines)
    for (const ThinLosArc& a : l.thin_arcs)
      if (shown++ < kShown)
        fmt::format_to(to, "{:12.3f} {:15.9f} {:11.3e} {:>6}  {}\n", l.omega, 0.5 * (a.lo + a.hi),
                       a.hi - a.lo, a.counted() ? "yes" : "no",
                       a.centre ? a.centre->reason : std::string("not simulated"));
  if (total > kShown) fmt::format_to(to, "  ... and {} more (all in --json)\n", total - kShown);
}

// ω_cr with its brackets, the thin arcs and the LOS fraction of every 20th line.
void add_omega_cr(std::string& out, const OmegaCrResult& cr, const OmegaCrOptions& omega,
                  const DomainLabels& labels) {
  auto to = std::back_inserter(out);
  const auto& [n0, n1] = labels.name;
  const auto& [u0, u1] = labels.unit;
  auto show = [&](const std::string& name, const std::optional<double>& v,
                  const std::optional<double>(&br)[2]) {
    const std::string lo = br[0] ? fmt::format("{:.4f}", *br[0]) : "none";
    const std::string hi = br[1] ? fmt::format("{:.4f}", *br[1]) : "none";
    fmt::format_to(to, "{:<19} {:>12}   bracket [{} , {}] {}\n", name,
                   v ? fmt::format("{:.4f} {}", *v, u1) : std::string("none"), lo, hi, u1);
  };
  fmt::format_to(to, "\nCritical PLL frequency (states with {} below it settle on some SEP):\n",
                 n1);
  show("omega_cr (strict)", cr.strict, cr.strict_bracket);
  show(fmt::format("omega_cr (LOS<{:g}%)", 100 * omega.los_tolerance), cr.practical,
       cr.practical_bracket);
  if (const std::string note = omega_cr_note(cr, omega); !note.empty())
    fmt::format_to(to, "({})\n", note);
  add_thin_arcs(out, cr, omega, u0, u1);
  fmt::format_to(to,
                 "\nLOS fraction per line (share of one {} period of {} that loses synchronism):\n",
                 labels.period, n0);
  fmt::format_to(to, "{:>12} {:>12} {:>14} {:>14}  {}\n{:>12} {:>12} {:>14} {:>14}\n", n1, "LOS",
                 "widest gap", "gap centre", "simulated fate of the gap centre", u1, "%", u0, u0);
  const size_t every = std::max<size_t>(1, cr.lines.size() / 20);
  for (size_t k = 0; k < cr.lines.size(); k += every) {
    const LineLos& l = cr.lines[k];
    fmt::format_to(
        to, "{:12.3f} {:>12} {:14.3e} {:14.5f}  {}\n", l.omega,
        fmt::format(l.fraction > 0 && l.fraction < 5e-7 ? "{:.2e}" : "{:.4f}", 100 * l.fraction),
        l.widest_gap, l.gap_center, l.witness ? l.witness->reason : std::string());
  }
}

}  // namespace

std::string boundary_csv(const StabilityDomain& domain) {
  std::string out = "curve,uep_delta_rad,side,delta_rad,omega_rad_s\n";
  int curve = 0;
  for (const ManifoldBranch& b : domain.boundary()) {
    const double uep = b.points.front()[0];
    for (const Vec2& x : b.points)
      fmt::format_to(std::back_inserter(out), "{},{:.10g},{:+d},{:.10g},{:.10g}\n", curve, uep,
                     b.side, x[0], x[1]);
    ++curve;
  }
  return out;
}

std::string to_json(const TracedDomain& d) {
  const Box& box = d.domain.box();
  const Vec2& sep = d.domain.sep();
  json j = model_json(d.model, "trajectory reversing (TRM)");
  if (d.model) {
    json ueps = json::array();
    for (const Vec2& u : d.domain.ueps()) ueps.push_back({u[0], u[1]});
    j.update({{"period", optional_json(d.model->period)},
              {"ueps", ueps},
              {"area_unit", d.model->volume_unit}});
  }
  j.update(
      {{"sep", {sep[0], sep[1]}},
       {"box", {{"delta", {box.delta_lo, box.delta_hi}}, {"omega", {box.omega_lo, box.omega_hi}}}},
       {"area", d.area},
       {"trm_seconds", d.trm_seconds},
       {"seconds", d.seconds}});
  j.update(boundary_json(d.domain));
  j.update(omega_cr_json(d.omega_cr, d.omega));
  return json_text(j);
}

std::string report(const TracedDomain& d) {
  const DomainLabels labels = labels_of(d.model);
  std::string out;
  add_boundary(out, d, labels);
  auto to = std::back_inserter(out);
  if (!d.omega_cr) {
    fmt::format_to(to, "No LOS/omega_cr analysis: the first state ({}) is not periodic\n",
                   labels.name[0]);
    fmt::format_to(to, "\nTRM {:.2f} ms, total {:.2f} ms\n", 1e3 * d.trm_seconds, 1e3 * d.seconds);
    return out;
  }
  add_omega_cr(out, *d.omega_cr, d.omega, labels);
  fmt::format_to(to, "\nTRM {:.2f} ms, total {:.2f} ms ({} trajectories simulated to check arcs)\n",
                 1e3 * d.trm_seconds, 1e3 * d.seconds, d.omega_cr->simulations);
  return out;
}

std::string to_json(const SampledDomain& d) {
  const DomainSample& s = d.sample;
  json j = model_json(d.model, "simulation on a deterministic sample (Halton points)");
  j.update({{"method", s.method},
            {"sep", internal::vector_json(d.sep)},
            {"box",
             {{"center", internal::vector_json(s.center)},
              {"half_widths", internal::vector_json(s.half_widths)}}},
            {"samples", s.count},
            {"settled", s.settled_count},
            {"settled_share", s.settled_share()},
            {"box_volume", s.box_volume()},
            {"domain_volume", s.settled_share() * s.box_volume()},
            {"volume_unit", d.model.volume_unit},
            {"seconds", d.seconds}});
  return json_text(j);
}

std::string report(const SampledDomain& d) {
  const DomainSample& s = d.sample;
  const std::string unit = unit_suffix(d.model.volume_unit);
  return fmt::format(
      "Stability domain of model {} ({} states): no trajectory reversing for more than 2 "
      "states;\n{}\n"
      "Settled on the SEP: {} of {} sample points ({:.2f}%); box volume {:.6g}{}, "
      "domain volume in the box about {:.6g}{}\n",
      d.model.name, d.model.states.size(), s.method, s.settled_count, s.count,
      100.0 * s.settled_share(), s.box_volume(), unit, s.settled_share() * s.box_volume(), unit);
}

}  // namespace lyapkit

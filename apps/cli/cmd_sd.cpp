// `lyapkit sd`: exact stability domain by trajectory reversing, ω_cr and area (SPEC §2), of the
// built-in GFL converter or, with `--model NAME|FILE.toml`, of a 2-state model file (ω_cr where
// its first state is periodic); for a model of more than 2 states, a reference domain by
// simulation on a deterministic sample (solvers/reference_domain_n.h).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "apps/cli/common.h"
#include "apps/cli/figures.h"
#include "apps/cli/model_option.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/units.h"
#include "solvers/omega_cr.h"
#include "solvers/reference_domain_n.h"
#include "solvers/trm.h"

namespace lyapkit::cli {

namespace {

struct SdCommand {
  CommonOptions common;
  std::optional<std::string> model;
  DomainSampleOptions sample;  // --model with more than 2 states only
  TrmOptions trm;
  OmegaCrOptions omega;
  std::string csv;
  std::vector<const CLI::Option*> sample_flags, trm_flags;  // to refuse those that do not apply
};

// How a domain's two states are named in its report: the GFL's δ (rad) and ω (rad/s), or a
// model file's states.
struct DomainLabels {
  std::string title;  // "the SEP" or "the SEP of model NAME (2 states)"
  std::string name[2], unit[2];
  std::string area_unit, period;  // "rad^2/s", "2pi"
};

void write_csv(const StabilityDomain& domain, const std::string& path) {
  std::string out = "curve,uep_delta_rad,side,delta_rad,omega_rad_s\n";
  int curve = 0;
  for (const ManifoldBranch& b : domain.boundary()) {
    const double uep = b.points.front()[0];
    for (const Vec2& x : b.points)
      out += fmt::format("{},{:.10g},{:+d},{:.10g},{:.10g}\n", curve, uep, b.side, x[0], x[1]);
    ++curve;
  }
  write_file_atomically(path, out, "--csv");
}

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

// The thin LOS arcs of the scanned lines: how many count, and the first few with their fates.
void print_thin_arcs(const OmegaCrResult& cr, const OmegaCrOptions& omega, const std::string& u0,
                     const std::string& u1) {
  constexpr int kShown = 10;
  int total = 0, counted = 0, unsimulated = 0;
  for (const LineLos& l : cr.lines)
    for (const ThinLosArc& a : l.thin_arcs) {
      ++total;
      counted += a.counted();
      unsimulated += !a.centre;
    }
  if (total == 0) return;
  fmt::print(
      "\nThin LOS arcs on the scanned lines: {} ({} counted, {} of them unsimulated; {} "
      "excluded);\n{}\n",
      total, counted, unsimulated, total - counted, thin_los_note(omega));
  fmt::print("{:>12} {:>15} {:>11} {:>6}  {}\n", u1, "centre " + u0, "width " + u0, "counts",
             "simulated fate of the centre");
  int shown = 0;
  for (const LineLos& l : cr.lines)
    for (const ThinLosArc& a : l.thin_arcs)
      if (shown++ < kShown)
        fmt::print("{:12.3f} {:15.9f} {:11.3e} {:>6}  {}\n", l.omega, 0.5 * (a.lo + a.hi),
                   a.hi - a.lo, a.counted() ? "yes" : "no",
                   a.centre ? a.centre->reason : std::string("not simulated"));
  if (total > kShown) fmt::print("  ... and {} more (all in --json)\n", total - kShown);
}

// Prints a traced domain (json or table); `cr` is empty when the first state is not periodic,
// `extra` holds the model file's keys.
void print_domain(const SdCommand& cmd, const StabilityDomain& domain, const DomainLabels& labels,
                  double area, const std::optional<OmegaCrResult>& cr, double trm_seconds,
                  double seconds, const nlohmann::json& extra) {
  const Box& box = domain.box();
  const Vec2& sep = domain.sep();
  const OmegaCrOptions& omega = cmd.omega;
  if (cmd.common.json) {
    nlohmann::json boundary = nlohmann::json::array(), curves = nlohmann::json::array();
    for (const ManifoldBranch& b : domain.boundary()) {
      nlohmann::json line = nlohmann::json::array();
      for (const Vec2& x : b.points) line.push_back({x[0], x[1]});
      boundary.push_back(line);
      curves.push_back({{"uep", {b.points.front()[0], b.points.front()[1]}},
                        {"side", b.side},
                        {"end", branch_end_name(b.end)},
                        {"points", b.points.size()},
                        {"left", fate_text(b.left)},
                        {"right", fate_text(b.right)}});
    }
    for (const PeriodicOrbit* o : closed_orbits(domain)) {
      nlohmann::json line = nlohmann::json::array();
      for (const Vec2& x : o->points) line.push_back({x[0], x[1]});
      boundary.push_back(line);
      curves.push_back({{"closed_orbit", true},
                        {"points", o->points.size()},
                        {"inside", "SEP +0"},
                        {"outside", "does not settle on the SEP"}});
    }
    nlohmann::json j = extra;
    j.update({{"sep", {sep[0], sep[1]}},
              {"box",
               {{"delta", {box.delta_lo, box.delta_hi}}, {"omega", {box.omega_lo, box.omega_hi}}}},
              {"boundary", boundary},
              {"boundary_curves", curves},
              {"area", area},
              {"trm_seconds", trm_seconds},
              {"seconds", seconds}});
    if (cr) {
      nlohmann::json los = nlohmann::json::array(), witnesses = nlohmann::json::array();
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
      j.update(
          {{"omega_cr", optional_json(cr->strict)},
           {"omega_cr_bracket",
            {optional_json(cr->strict_bracket[0]), optional_json(cr->strict_bracket[1])}},
           {"omega_cr_practical", optional_json(cr->practical)},
           {"omega_cr_practical_bracket",
            {optional_json(cr->practical_bracket[0]), optional_json(cr->practical_bracket[1])}},
           {"los_tolerance", omega.los_tolerance},
           {"los_fraction", los},
           {"los_witnesses", witnesses},
           {"simulations", cr->simulations}});
      j.update(nlohmann::json::parse(thin_los_json(*cr, omega)));
    } else {
      j.update(
          {{"omega_cr", nullptr},
           {"omega_cr_bracket", {nullptr, nullptr}},
           {"omega_cr_practical", nullptr},
           {"omega_cr_practical_bracket", {nullptr, nullptr}},
           {"omega_cr_note", "no LOS/omega_cr analysis: the model's first state is not periodic"},
           {"los_fraction", nlohmann::json::array()}});
    }
    print_json(j);
    return;
  }
  const auto& [n0, n1] = labels.name;
  const auto& [u0, u1] = labels.unit;
  fmt::print("Stability domain of {} ({:.6f} {}, {:g} {}) by trajectory reversing (SPEC §2)\n",
             labels.title, sep[0], u0, sep[1], u1);
  fmt::print("Box: {} in [{:.4f}, {:.4f}] {}, {} in [{:g}, {:g}] {}\n", n0, box.delta_lo,
             box.delta_hi, u0, n1, box.omega_lo, box.omega_hi, u1);
  std::vector<std::string> ueps;
  for (const ManifoldBranch& b : domain.boundary())
    if (b.side == 1) ueps.push_back(fmt::format("{:.6f} {}", b.points.front()[0], u0));
  std::reverse(ueps.begin(), ueps.end());  // the shift-0 copy of each UEP first
  if (!ueps.empty()) {
    const std::string last = ueps.back();
    ueps.pop_back();
    fmt::print("Boundary: stable manifolds of the UEPs {}{}{}\n", fmt::join(ueps, ", "),
               ueps.empty() ? "" : " and ", last);
  }
  for (const ManifoldBranch& b : domain.boundary())
    fmt::print(
        "  UEP {:9.5f} {}, branch {:+d}: {:5d} points, ends at ({:.4f} {}, {:.4f} {}) [{}]\n",
        b.points.front()[0], u0, b.side, b.points.size(), b.points.back()[0], u0,
        b.points.back()[1], u1, branch_end_name(b.end));
  for (const PeriodicOrbit* o : closed_orbits(domain))
    fmt::print("Boundary: the closed orbit about the SEP ({} points; A is its inside)\n",
               o->points.size());
  fmt::print("Area of the domain inside the box: {:.4f}{}\n", area, unit_suffix(labels.area_unit));
  if (!cr) {
    fmt::print("No LOS/omega_cr analysis: the first state ({}) is not periodic\n", n0);
    fmt::print("\nTRM {:.2f} ms, total {:.2f} ms\n", 1e3 * trm_seconds, 1e3 * seconds);
    return;
  }
  auto show = [&u1](const char* name, const std::optional<double>& v,
                    const std::optional<double>(&br)[2]) {
    const std::string lo = br[0] ? fmt::format("{:.4f}", *br[0]) : "none";
    const std::string hi = br[1] ? fmt::format("{:.4f}", *br[1]) : "none";
    fmt::print("{:<19} {:>12}   bracket [{} , {}] {}\n", name,
               v ? fmt::format("{:.4f} {}", *v, u1) : std::string("none"), lo, hi, u1);
  };
  fmt::print("\nCritical PLL frequency (states with {} below it settle on some SEP):\n", n1);
  show("omega_cr (strict)", cr->strict, cr->strict_bracket);
  show(fmt::format("omega_cr (LOS<{:g}%)", 100 * omega.los_tolerance).c_str(), cr->practical,
       cr->practical_bracket);
  if (const std::string note = omega_cr_note(*cr, omega); !note.empty()) fmt::print("({})\n", note);
  print_thin_arcs(*cr, omega, u0, u1);
  fmt::print("\nLOS fraction per line (share of one {} period of {} that loses synchronism):\n",
             labels.period, n0);
  fmt::print("{:>12} {:>12} {:>14} {:>14}  {}\n{:>12} {:>12} {:>14} {:>14}\n", n1, "LOS",
             "widest gap", "gap centre", "simulated fate of the gap centre", u1, "%", u0, u0);
  const size_t every = std::max<size_t>(1, cr->lines.size() / 20);
  for (size_t k = 0; k < cr->lines.size(); k += every) {
    const LineLos& l = cr->lines[k];
    fmt::print(
        "{:12.3f} {:>12} {:14.3e} {:14.5f}  {}\n", l.omega,
        fmt::format(l.fraction > 0 && l.fraction < 5e-7 ? "{:.2e}" : "{:.4f}", 100 * l.fraction),
        l.widest_gap, l.gap_center, l.witness ? l.witness->reason : std::string());
  }
  fmt::print("\nTRM {:.2f} ms, total {:.2f} ms ({} trajectories simulated to check arcs)\n",
             1e3 * trm_seconds, 1e3 * seconds, cr->simulations);
}

// Throws Error naming the first of `flags` given: they do not apply to this model.
void refuse_flags(const std::vector<const CLI::Option*>& flags, const std::string& why) {
  for (const CLI::Option* f : flags)
    if (f->count() > 0) throw Error(fmt::format("sd: {} {}", f->get_name(), why));
}

// A model file's domain: traced (TRM) for 2 states, else the sampled share that settles on the
// post-fault SEP.
void run_model(const SdCommand& cmd) {
  refuse_config_with_model(cmd.common.config);
  const ModelFile file = load_model_file(*cmd.model, cmd.common.sets);
  const System& post = file.stage(Stage::kPostFault);
  const std::vector<StateInfo>& states = post.states();
  std::vector<std::string> names, units;
  for (const StateInfo& s : states) {
    names.push_back(s.name);
    units.push_back(s.unit.empty() ? "1" : s.unit);
  }
  const std::string volume = volume_unit(post);
  if (file.dimension() == 2) {
    refuse_flags(cmd.sample_flags,
                 "applies to models of more than 2 states (a sampled reference); a 2-state "
                 "model's domain is traced by TRM (box: --delta-left, --delta-right, --omega-lo, "
                 "--omega-hi)");
    cmd.trm.validate("trm");
    const bool periodic = states[0].period.has_value();
    if (periodic) {
      cmd.omega.validate("omega_cr");
      cmd.omega.check_scan_lines("omega_cr", cmd.trm.omega_lo, cmd.trm.omega_hi);
    }
    Stopwatch clock;
    const StabilityDomain domain = trm(file.scenario(), cmd.trm);
    const double trm_seconds = clock.seconds();
    const double area = domain.area();
    std::optional<OmegaCrResult> cr;
    if (periodic) cr = omega_cr(domain, cmd.omega);
    const double seconds = clock.seconds();
    if (!cmd.csv.empty()) write_csv(domain, cmd.csv);
    nlohmann::json ueps = nlohmann::json::array();
    for (const Vec2& u : domain.ueps()) ueps.push_back({u[0], u[1]});
    const nlohmann::json extra = {{"model", file.name()},
                                  {"source", file.source()},
                                  {"states", names},
                                  {"units", units},
                                  {"reference", "trajectory reversing (TRM)"},
                                  {"period", optional_json(states[0].period)},
                                  {"ueps", ueps},
                                  {"area_unit", volume}};
    const DomainLabels labels{fmt::format("the SEP of model {} (2 states)", file.name()),
                              {names[0], names[1]},
                              {units[0], units[1]},
                              volume,
                              periodic ? fmt::format("{:g} {}", *states[0].period, units[0]) : ""};
    print_domain(cmd, domain, labels, area, cr, trm_seconds, seconds, extra);
    return;
  }
  refuse_flags(cmd.trm_flags,
               "applies to the traced domain of the built-in GFL converter or a 2-state model; "
               "a model of more than 2 states has a sampled reference (--box, --samples, "
               "--t-max)");
  const Eigen::VectorXd& sep = file.scenario().post_fault_equilibrium();
  Stopwatch clock;
  const DomainSample d = sample_reference_domain(post, sep, cmd.sample);
  const double seconds = clock.seconds();
  if (cmd.common.json) {
    print_json(
        {{"model", file.name()},
         {"source", file.source()},
         {"states", names},
         {"units", units},
         {"reference", "simulation on a deterministic sample (Halton points)"},
         {"method", d.method},
         {"sep", std::vector<double>(sep.data(), sep.data() + sep.size())},
         {"box",
          {{"center", std::vector<double>(d.center.data(), d.center.data() + d.center.size())},
           {"half_widths", std::vector<double>(d.half_widths.data(),
                                               d.half_widths.data() + d.half_widths.size())}}},
         {"samples", d.count},
         {"settled", d.settled_count},
         {"settled_share", d.settled_share()},
         {"box_volume", d.box_volume()},
         {"domain_volume", d.settled_share() * d.box_volume()},
         {"volume_unit", volume},
         {"seconds", seconds}});
    return;
  }
  fmt::print(
      "Stability domain of model {} ({} states): no trajectory reversing for more than 2 "
      "states;\n{}\n",
      file.name(), file.dimension(), d.method);
  fmt::print(
      "Settled on the SEP: {} of {} sample points ({:.2f}%); box volume {:.6g}{}, "
      "domain volume in the box about {:.6g}{}\n",
      d.settled_count, d.count, 100.0 * d.settled_share(), d.box_volume(), unit_suffix(volume),
      d.settled_share() * d.box_volume(), unit_suffix(volume));
}

void run(const SdCommand& cmd) {
  if (!is_builtin_gfl(cmd.model)) return run_model(cmd);
  const GflModel model(load_params(cmd.common));
  cmd.trm.validate("trm");
  cmd.omega.validate("omega_cr");
  cmd.omega.check_scan_lines("omega_cr", cmd.trm.omega_lo, cmd.trm.omega_hi);
  Stopwatch clock;
  const StabilityDomain domain = trm(model, cmd.trm);
  const double trm_seconds = clock.seconds();
  const double area = domain.area();
  const OmegaCrResult cr = omega_cr(domain, cmd.omega);
  const double seconds = clock.seconds();
  if (!cmd.csv.empty()) write_csv(domain, cmd.csv);
  const DomainLabels labels{"the SEP", {"delta", "omega"}, {"rad", "rad/s"}, "rad^2/s", "2pi"};
  print_domain(cmd, domain, labels, area, cr, trm_seconds, seconds, nlohmann::json::object());
}

}  // namespace

void register_sd(CLI::App& app) {
  auto* command = app.add_subcommand(
      "sd",
      fmt::format(
          "Exact stability domain (TRM), omega_cr and area (the built-in GFL converter "
          "or a 2-state --model; a sampled reference for more states). Work bounds: at most {} "
          "scanned lines, {} steps per traced branch, {} simulated trajectories; beyond "
          "them sd stops with a message",
          kMaxScanLines, kMaxBranchSteps, kDomainSimulationBudget));
  auto cmd = std::make_shared<SdCommand>();
  add_common_options(*command, cmd->common);
  auto& trm_flags = cmd->trm_flags;
  trm_flags.push_back(
      add_number_option(*command, "--delta-left", cmd->trm.delta_left,
                        "Box extent left of the SEP (delta_left), rad, in (0, 100]"));
  trm_flags.push_back(
      add_number_option(*command, "--delta-right", cmd->trm.delta_right,
                        "Box extent right of the SEP (delta_right), rad, in (0, 100]"));
  trm_flags.push_back(add_number_option(*command, "--omega-lo", cmd->trm.omega_lo,
                                        "Box bottom (omega_lo), rad/s, in [-1000, 0)"));
  trm_flags.push_back(add_number_option(*command, "--omega-hi", cmd->trm.omega_hi,
                                        "Box top (omega_hi), rad/s, in (0, 1000]"));
  trm_flags.push_back(add_number_option(
      *command, "--trace-margin", cmd->trm.trace_margin_omega,
      "Extra omega range above and below the box in which branches are traced "
      "(trace_margin_omega), rad/s, in [0, 1000]; sd widens it (and the delta margin) itself "
      "where a branch leaves the trace box among the box's lines"));
  trm_flags.push_back(add_number_option(
      *command, "--step", cmd->omega.step,
      "Spacing of the scanned omega lines (step), rad/s, >= 0.001 and at most 4000 lines in the "
      "box"));
  trm_flags.push_back(add_number_option(*command, "--los-tolerance", cmd->omega.los_tolerance,
                                        "LOS fraction allowed below the practical omega_cr "
                                        "(los_tolerance), in (0, 1)"));
  add_model_option(*command, cmd->model);
  auto& sample_flags = cmd->sample_flags;
  sample_flags.push_back(add_number_list_option(
      *command, "--box", cmd->sample.half_widths,
      "--model with more than 2 states only: half-widths of the sampled box about the SEP, one "
      "per state in its unit (default: from the linearisation, one period along the first "
      "periodic state)"));
  sample_flags.push_back(add_integer_option(
      *command, "--samples", cmd->sample.count,
      fmt::format("--model with more than 2 states only: sample points simulated, in [1, {}]",
                  kMaxDomainSamples)));
  sample_flags.push_back(add_number_option(
      *command, "--t-max", cmd->sample.classify.t_max,
      "--model with more than 2 states only: longest simulation per sample point, s"));
  trm_flags.push_back(command->add_option(
      "--csv", cmd->csv, "Write the boundary polylines to this CSV file (atomically)"));
  const auto svg = add_svg_option(*command, "Write the domain (Fig. 2 analogue) as SVG here");
  command->callback([cmd, svg] {
    if (!svg->empty() && !is_builtin_gfl(cmd->model))
      throw Error(
          "sd: --svg draws the built-in GFL converter's domain; it does not apply to "
          "--model " +
          *cmd->model);
    run(*cmd);
    write_sd_figure(*svg, cmd->common, cmd->trm, cmd->omega);
  });
}

}  // namespace lyapkit::cli

// `lyapkit sd`: exact stability domain by trajectory reversing, ω_cr and area (SPEC §2); with
// `--model NAME|FILE.toml`, a reference domain by simulation on a deterministic sample
// (solvers/reference_domain_n.h: no trajectory reversing for model files).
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
  DomainSampleOptions sample;  // --model only
  TrmOptions trm;
  OmegaCrOptions omega;
  std::string csv;
};

void write_csv(const StabilityDomain& domain, const std::string& path) {
  std::string out = "curve,uep_delta_rad,side,delta_rad,omega_rad_s\n";
  int curve = 0;
  for (const ManifoldBranch& b : domain.boundary()) {
    const double uep = domain.uep_delta() + 2 * kPi * b.uep_shift;
    for (const Vec2& x : b.points)
      out += fmt::format("{},{:.10g},{:+d},{:.10g},{:.10g}\n", curve, uep, b.side, x[0], x[1]);
    ++curve;
  }
  write_file_atomically(path, out, "--csv");
}

std::string fate_text(const Fate& f) {
  return f.los ? "loss of synchronism" : fmt::format("SEP {:+d}", f.sep);
}

// A model file's reference domain: the sampled share that settles on the post-fault SEP.
void run_model(const SdCommand& cmd) {
  refuse_config_with_model(cmd.common.config);
  const ModelFile file = load_model_file(*cmd.model, cmd.common.sets);
  const System& post = file.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = file.scenario().post_fault_equilibrium();
  Stopwatch clock;
  const DomainSample d = sample_reference_domain(post, sep, cmd.sample);
  const double seconds = clock.seconds();
  const std::vector<StateInfo>& states = post.states();
  std::vector<std::string> units;
  for (const StateInfo& s : states) units.push_back(s.unit.empty() ? "1" : s.unit);
  const std::string volume_unit = fmt::format("{}", fmt::join(units, "*"));
  if (cmd.common.json) {
    std::vector<std::string> names;
    for (const StateInfo& s : states) names.push_back(s.name);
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
         {"volume_unit", volume_unit},
         {"seconds", seconds}});
    return;
  }
  fmt::print(
      "Stability domain of model {} ({} states): no trajectory reversing for model files;\n{}\n",
      file.name(), file.dimension(), d.method);
  fmt::print(
      "Settled on the SEP: {} of {} sample points ({:.2f}%); box volume {:.6g} {}, "
      "domain volume in the box about {:.6g} {}\n",
      d.settled_count, d.count, 100.0 * d.settled_share(), d.box_volume(), volume_unit,
      d.settled_share() * d.box_volume(), volume_unit);
}

void run(const SdCommand& cmd) {
  if (!is_builtin_gfl(cmd.model)) return run_model(cmd);
  const GflModel model(load_params(cmd.common));
  cmd.trm.validate();
  cmd.omega.validate(cmd.trm.omega_lo, cmd.trm.omega_hi);
  Stopwatch clock;
  const StabilityDomain domain = trm(model, cmd.trm);
  const double trm_seconds = clock.seconds();
  const double area = domain.area();
  const OmegaCrOptions& omega = cmd.omega;
  const OmegaCrResult cr = omega_cr(domain, omega);
  const double seconds = clock.seconds();
  if (!cmd.csv.empty()) write_csv(domain, cmd.csv);
  const Box& box = domain.box();

  if (cmd.common.json) {
    nlohmann::json boundary = nlohmann::json::array(), curves = nlohmann::json::array();
    for (const ManifoldBranch& b : domain.boundary()) {
      nlohmann::json line = nlohmann::json::array();
      for (const Vec2& x : b.points) line.push_back({x[0], x[1]});
      boundary.push_back(line);
      curves.push_back({{"uep", {domain.uep_delta() + 2 * kPi * b.uep_shift, 0.0}},
                        {"side", b.side},
                        {"end", branch_end_name(b.end)},
                        {"points", b.points.size()},
                        {"left", fate_text(b.left)},
                        {"right", fate_text(b.right)}});
    }
    nlohmann::json los = nlohmann::json::array(), witnesses = nlohmann::json::array();
    for (const LineLos& l : cr.lines) {
      los.push_back({l.omega, l.fraction});
      if (l.witness)
        witnesses.push_back({{"delta", l.gap_center},
                             {"omega", l.omega},
                             {"width", l.widest_gap},
                             {"settled", l.witness->settled},
                             {"slips", l.witness->slips},
                             {"fate", l.witness->reason}});
    }
    print_json(
        {{"sep", {domain.sep_delta(), 0.0}},
         {"box",
          {{"delta", {box.delta_lo, box.delta_hi}}, {"omega", {box.omega_lo, box.omega_hi}}}},
         {"boundary", boundary},
         {"boundary_curves", curves},
         {"omega_cr", optional_json(cr.strict)},
         {"omega_cr_bracket",
          {optional_json(cr.strict_bracket[0]), optional_json(cr.strict_bracket[1])}},
         {"omega_cr_practical", optional_json(cr.practical)},
         {"omega_cr_practical_bracket",
          {optional_json(cr.practical_bracket[0]), optional_json(cr.practical_bracket[1])}},
         {"los_tolerance", omega.los_tolerance},
         {"los_fraction", los},
         {"los_witnesses", witnesses},
         {"simulations", cr.simulations},
         {"area", area},
         {"trm_seconds", trm_seconds},
         {"seconds", seconds}});
    return;
  }
  fmt::print(
      "Stability domain of the SEP ({:.6f} rad, 0 rad/s) by trajectory reversing (SPEC §2)\n",
      domain.sep_delta());
  fmt::print("Box: delta in [{:.4f}, {:.4f}] rad, omega in [{:g}, {:g}] rad/s\n", box.delta_lo,
             box.delta_hi, box.omega_lo, box.omega_hi);
  fmt::print("Boundary: stable manifolds of the UEPs {:.6f} rad and {:.6f} rad\n",
             domain.uep_delta(), domain.uep_delta() - 2 * kPi);
  for (const ManifoldBranch& b : domain.boundary())
    fmt::print(
        "  UEP {:9.5f} rad, branch {:+d}: {:5d} points, ends at ({:.4f} rad, {:.4f} rad/s) [{}]\n",
        domain.uep_delta() + 2 * kPi * b.uep_shift, b.side, b.points.size(), b.points.back()[0],
        b.points.back()[1], branch_end_name(b.end));
  fmt::print("Area of the domain inside the box: {:.4f} rad^2/s\n", area);
  auto show = [](const char* name, const std::optional<double>& v,
                 const std::optional<double>(&br)[2]) {
    const std::string lo = br[0] ? fmt::format("{:.4f}", *br[0]) : "none";
    const std::string hi = br[1] ? fmt::format("{:.4f}", *br[1]) : "none";
    fmt::print("{:<19} {:>12}   bracket [{} , {}] rad/s\n", name,
               v ? fmt::format("{:.4f} rad/s", *v) : std::string("none"), lo, hi);
  };
  fmt::print("\nCritical PLL frequency (states with omega below it settle on some SEP):\n");
  show("omega_cr (strict)", cr.strict, cr.strict_bracket);
  show(fmt::format("omega_cr (LOS<{:g}%)", 100 * omega.los_tolerance).c_str(), cr.practical,
       cr.practical_bracket);
  fmt::print(
      "\nLOS fraction per line (share of one 2pi period of delta that loses synchronism):\n");
  fmt::print("{:>12} {:>12} {:>14} {:>14}  {}\n{:>12} {:>12} {:>14} {:>14}\n", "omega", "LOS",
             "widest gap", "gap centre", "simulated fate of the gap centre", "rad/s", "%", "rad",
             "rad");
  const size_t every = std::max<size_t>(1, cr.lines.size() / 20);
  for (size_t k = 0; k < cr.lines.size(); k += every) {
    const LineLos& l = cr.lines[k];
    fmt::print("{:12.3f} {:>12} {:14.3e} {:14.5f}  {}\n", l.omega,
               fmt::format("{:.4f}", 100 * l.fraction), l.widest_gap, l.gap_center,
               l.witness ? l.witness->reason : std::string());
  }
  fmt::print("\nTRM {:.2f} ms, total {:.2f} ms ({} trajectories simulated to check arcs)\n",
             1e3 * trm_seconds, 1e3 * seconds, cr.simulations);
}

}  // namespace

void register_sd(CLI::App& app) {
  auto* command = app.add_subcommand(
      "sd",
      fmt::format("Exact stability domain (TRM), omega_cr and area. Work bounds: at most {} "
                  "scanned lines, {} steps per traced branch, {} simulated trajectories; beyond "
                  "them sd stops with a message",
                  kMaxScanLines, kMaxBranchSteps, kDomainSimulationBudget));
  auto cmd = std::make_shared<SdCommand>();
  add_common_options(*command, cmd->common);
  add_number_option(*command, "--delta-left", cmd->trm.delta_left,
                    "Box extent left of the SEP, rad, in (0, 100]");
  add_number_option(*command, "--delta-right", cmd->trm.delta_right,
                    "Box extent right of the SEP, rad, in (0, 100]");
  add_number_option(*command, "--omega-lo", cmd->trm.omega_lo, "Box bottom, rad/s, in [-1000, 0)");
  add_number_option(*command, "--omega-hi", cmd->trm.omega_hi, "Box top, rad/s, in (0, 1000]");
  add_number_option(*command, "--trace-margin", cmd->trm.trace_margin_omega,
                    "Extra omega range above and below the box in which branches are traced, "
                    "rad/s, in [0, 1000]");
  add_number_option(
      *command, "--step", cmd->omega.step,
      "Spacing of the scanned omega lines, rad/s, >= 0.001 and at most 4000 lines in the box");
  add_number_option(*command, "--los-tolerance", cmd->omega.los_tolerance,
                    "LOS fraction allowed below the practical omega_cr, in (0, 1)");
  add_model_option(*command, cmd->model);
  add_number_list_option(*command, "--box", cmd->sample.half_widths,
                         "--model only: half-widths of the sampled box about the SEP, one per "
                         "state in its unit (default: from the linearisation, one period along "
                         "the first periodic state)");
  add_integer_option(
      *command, "--samples", cmd->sample.count,
      fmt::format("--model only: sample points simulated, in [1, {}]", kMaxDomainSamples));
  add_number_option(*command, "--t-max", cmd->sample.classify.t_max,
                    "--model only: longest simulation per sample point, s");
  command->add_option("--csv", cmd->csv,
                      "Write the boundary polylines to this CSV file (atomically)");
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

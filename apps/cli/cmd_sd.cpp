// `lyapkit sd`: exact stability domain by trajectory reversing, ω_cr and area (SPEC §2), of the
// built-in GFL converter or, with `--model NAME|FILE.toml`, of a 2-state model file (ω_cr where
// its first state is periodic); for a model of more than 2 states, a reference domain by
// simulation on a deterministic sample (solvers/domain/reference_domain.h).
#include <fmt/format.h>

#include <tuple>

#include "apps/cli/common.h"
#include "apps/cli/figures.h"
#include "apps/cli/model_option.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/domain/domain_report.h"

namespace lyapkit::cli {

namespace {

struct SdCommand : ModelCommand {
  DomainSampleOptions sample;  // --model with more than 2 states only
  TrmOptions trm;
  OmegaCrOptions omega;
  std::string csv, svg;
  std::vector<const CLI::Option*> sample_flags, trm_flags;  // to refuse those that do not apply
};

// Why a sampled reference's flag (--box ...) does not apply to a traced domain, and a traced
// domain's flag (--delta-left ...) not to a sampled reference.
constexpr const char* kSampleFlagsWhy =
    "applies to models of more than 2 states (a sampled reference); a 2-state model's domain is "
    "traced by TRM (box: --delta-left, --delta-right, --omega-lo, --omega-hi)";
constexpr const char* kTraceFlagsWhy =
    "applies to the traced domain of the built-in GFL converter or a 2-state model; a model of "
    "more than 2 states has a sampled reference (--box, --samples, --t-max)";

// Throws Error naming the first of `flags` given: they do not apply to this model.
void refuse_flags(const std::vector<const CLI::Option*>& flags, const char* why) {
  for (const CLI::Option* f : flags)
    if (f->count() > 0) throw Error(fmt::format("sd: {} {}", f->get_name(), why));
}

// Writes the boundary polylines to --csv (atomically) when given, then prints the domain.
void print_traced(const TracedDomain& d, const SdCommand& cmd) {
  if (!cmd.csv.empty()) write_file_atomically(cmd.csv, boundary_csv(d.domain), "--csv");
  print_result(d, cmd.common.json);
}

// The built-in GFL converter's or a 2-state model file's domain is traced (TRM); a model of more
// than 2 states has the sampled share that settles on the post-fault SEP.
void run(const SdCommand& cmd) {
  if (is_builtin_gfl(cmd.model)) {
    const Params params = load_params(cmd.common);
    const TracedDomain d = traced_domain(gfl_scenario(GflModel(params)), cmd.trm, cmd.omega);
    print_traced(d, cmd);
    return write_sd_figure(cmd.svg, d, params.Xc);
  }
  if (!cmd.svg.empty())
    throw Error(
        "sd: --svg draws the built-in GFL converter's domain; it does not apply to --model " +
        *cmd.model);
  refuse_config_with_model(cmd.common.config);
  const ModelFile file = load_model_file(*cmd.model, cmd.common.sets);
  if (file.dimension() != 2) {
    refuse_flags(cmd.trm_flags, kTraceFlagsWhy);
    return print_result(sampled_domain(file.scenario(), cmd.sample, domain_model(file)),
                        cmd.common.json);
  }
  refuse_flags(cmd.sample_flags, kSampleFlagsWhy);
  print_traced(traced_domain(file.scenario(), cmd.trm, cmd.omega, domain_model(file)), cmd);
}

// The traced domain's box and ω_cr scan options (--delta-left ... --los-tolerance).
void add_trm_options(CLI::App& command, SdCommand& cmd) {
  const std::tuple<const char*, double*, const char*> options[] = {
      {"--delta-left", &cmd.trm.delta_left,
       "Box extent left of the SEP (delta_left), rad, in (0, 100]"},
      {"--delta-right", &cmd.trm.delta_right,
       "Box extent right of the SEP (delta_right), rad, in (0, 100]"},
      {"--omega-lo", &cmd.trm.omega_lo, "Box bottom (omega_lo), rad/s, in [-1000, 0)"},
      {"--omega-hi", &cmd.trm.omega_hi, "Box top (omega_hi), rad/s, in (0, 1000]"},
      {"--trace-margin", &cmd.trm.trace_margin_omega,
       "Extra omega range above and below the box in which branches are traced "
       "(trace_margin_omega), rad/s, in [0, 1000]; sd widens it (and the delta margin) itself "
       "where a branch leaves the trace box among the box's lines"},
      {"--step", &cmd.omega.step,
       "Spacing of the scanned omega lines (step), rad/s, >= 0.001 and at most 4000 lines in the "
       "box"},
      {"--los-tolerance", &cmd.omega.los_tolerance,
       "LOS fraction allowed below the practical omega_cr (los_tolerance), in (0, 1)"}};
  for (const auto& [name, target, help] : options)
    cmd.trm_flags.push_back(add_number_option(command, name, *target, help));
}

// The sampled reference's options (--box, --samples, --t-max), for more than 2 states.
void add_sample_options(CLI::App& command, SdCommand& cmd) {
  auto& sample_flags = cmd.sample_flags;
  sample_flags.push_back(add_number_list_option(
      command, "--box", cmd.sample.half_widths,
      "--model with more than 2 states only: half-widths of the sampled box about the SEP, one "
      "per state in its unit (default: from the linearisation, one period along the first "
      "periodic state)"));
  sample_flags.push_back(add_integer_option(
      command, "--samples", cmd.sample.count,
      fmt::format("--model with more than 2 states only: sample points simulated, in [1, {}]",
                  kMaxDomainSamples)));
  sample_flags.push_back(add_number_option(
      command, "--t-max", cmd.sample.classify.t_max,
      "--model with more than 2 states only: longest simulation per sample point, s"));
}

}  // namespace

void register_sd(CLI::App& app) {
  auto cmd = std::make_shared<SdCommand>();
  CLI::App* command = add_model_command(
      app, "sd",
      fmt::format(
          "Exact stability domain (TRM), omega_cr and area (the built-in GFL converter "
          "or a 2-state --model; a sampled reference for more states). Work bounds: at most {} "
          "scanned lines, {} steps per traced branch, {} simulated trajectories; beyond "
          "them sd stops with a message",
          kMaxScanLines, kMaxBranchSteps, kDomainSimulationBudget),
      *cmd);
  add_trm_options(*command, *cmd);
  add_sample_options(*command, *cmd);
  cmd->trm_flags.push_back(command->add_option(
      "--csv", cmd->csv, "Write the boundary polylines to this CSV file (atomically)"));
  command->add_option("--svg", cmd->svg, "Write the domain (Fig. 2 analogue) as SVG here");
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli

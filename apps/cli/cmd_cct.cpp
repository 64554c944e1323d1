// `lyapkit cct --rf OHM[,OHM...]`: real critical clearing time by simulation (SPEC §3); with
// `--model NAME|FILE.toml`, of that model's fault scenario (solvers/scenario_cct.h).
#include <fmt/format.h>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "lib/error.h"
#include "lib/paper_reference.h"
#include "solvers/cct.h"
#include "solvers/scenario_cct.h"

namespace lyapkit::cli {

namespace {

// Each --rf value is one real_cct (a fraction of a second); this keeps a run within minutes.
constexpr std::size_t kMaxCctRuns = 100;

struct CctCommand {
  CommonOptions common;
  std::optional<std::string> model;
  std::vector<double> rf_ohm;
  bool no_jump = false;
  CctOptions options;
};

nlohmann::json bracket_json(const CctResult& r) {
  return {r.stable_tc, r.cct ? nlohmann::json(r.unstable_tc) : nlohmann::json(nullptr)};
}

// The CCT of a model file's scenario.
void run_model(const CctCommand& cmd) {
  if (!cmd.rf_ohm.empty())
    throw Error(
        fmt::format("cct: --rf applies only to the built-in GFL converter; set model {}'s "
                    "own parameters with --set KEY=VALUE",
                    *cmd.model));
  refuse_config_with_model(cmd.common.config);
  const ModelFile file = load_model_file(*cmd.model, cmd.common.sets);
  CctOptions options = cmd.options;
  options.switching_jumps = !cmd.no_jump;
  Stopwatch clock;
  const CctResult r = real_cct(file.scenario(), options);
  const double seconds = clock.seconds();
  const bool jumps = options.switching_jumps && file.scenario().has_jump();
  if (cmd.common.json) {
    print_json({{"model", file.name()},
                {"source", file.source()},
                {"states", file.dimension()},
                {"cct", optional_json(r.cct)},
                {"bracket", bracket_json(r)},
                {"switching_jumps", jumps},
                {"simulations", r.simulations},
                {"message", r.message},
                {"seconds", seconds}});
    return;
  }
  fmt::print("Real CCT by simulation of model {} ({} states), {}, bisection to {:g} s\n",
             file.name(), file.dimension(),
             file.scenario().has_jump()
                 ? fmt::format("switching jumps {}", options.switching_jumps ? "on" : "OFF")
                 : std::string("no jump map (states continuous at the switches)"),
             options.tolerance);
  if (r.cct)
    fmt::print("CCT = {:.5f} s, bracket [{:.6f}, {:.6f}] s, {} simulations\n", *r.cct, r.stable_tc,
               r.unstable_tc, r.simulations);
  else
    fmt::print("no CCT: {} ({} simulations)\n", r.message, r.simulations);
}

void run(const CctCommand& cmd) {
  if (!is_builtin_gfl(cmd.model)) return run_model(cmd);
  Params base = load_params(cmd.common);
  std::vector<double> rfs = cmd.rf_ohm.empty() ? std::vector<double>{base.Rf_ohm} : cmd.rf_ohm;
  if (rfs.size() > kMaxCctRuns)
    throw Error(fmt::format("cct: at most {} fault resistances (--rf) per run, got {}", kMaxCctRuns,
                            rfs.size()));
  CctOptions options = cmd.options;
  options.switching_jumps = !cmd.no_jump;
  options.validate();
  std::vector<GflModel> models;  // all validated before anything is printed
  for (double rf : rfs) {
    Params p = base;
    check_param_range(param_info("Rf_ohm", "cct"), rf, "cct: --rf");
    p.Rf_ohm = rf;
    models.emplace_back(p);
  }

  nlohmann::json rows = nlohmann::json::array();
  if (!cmd.common.json)
    fmt::print(
        "Real CCT by simulation (SPEC §3), switching jumps {}, bisection to {:g} s\n"
        "{:>8} {:>10} {:>22} {:>8} {:>10} {:>8}\n{:>8} {:>10} {:>22} {:>8} {:>10} {:>8}\n",
        options.switching_jumps ? "on" : "OFF", options.tolerance, "R_f", "CCT", "bracket", "sims",
        "paper", "diff", "ohm", "s", "s", "", "s", "%");
  for (const GflModel& model : models) {
    const Params& p = model.params();
    const double rf = p.Rf_ohm;
    Stopwatch clock;
    const CctResult r = real_cct(model, options);
    const double seconds = clock.seconds();
    const int k = paper::fault_index(rf);
    const bool paper_row = k >= 0 && paper::is_table_vi(p) && options.switching_jumps;
    nlohmann::json row = {{"rf_ohm", rf},
                          {"cct", r.cct ? nlohmann::json(*r.cct) : nlohmann::json(nullptr)},
                          {"bracket", bracket_json(r)},
                          {"switching_jumps", options.switching_jumps},
                          {"simulations", r.simulations},
                          {"message", r.message},
                          {"seconds", seconds}};
    if (paper_row) row["paper_cct"] = paper::kRealCct[static_cast<size_t>(k)];
    rows.push_back(row);
    if (cmd.common.json) continue;
    const std::string cct = r.cct ? fmt::format("{:.5f}", *r.cct) : std::string("none");
    const std::string bracket = r.cct ? fmt::format("[{:.6f}, {:.6f}]", r.stable_tc, r.unstable_tc)
                                      : fmt::format("stable to {:g}", r.stable_tc);
    std::string paper = "-", diff = "-";
    if (paper_row && r.cct) {
      const double ref = paper::kRealCct[static_cast<size_t>(k)];
      paper = fmt::format("{:.4f}", ref);
      diff = fmt::format("{:+.2f}", 100.0 * (*r.cct - ref) / ref);
    }
    fmt::print("{:>8g} {:>10} {:>22} {:>8} {:>10} {:>8}\n", rf, cct, bracket, r.simulations, paper,
               diff);
  }
  if (cmd.common.json) print_json(rows.size() == 1 ? rows[0] : nlohmann::json{{"results", rows}});
}

}  // namespace

void register_cct(CLI::App& app) {
  auto* command = app.add_subcommand("cct", "Real critical clearing time by simulation");
  auto cmd = std::make_shared<CctCommand>();
  add_common_options(*command, cmd->common);
  add_model_option(*command, cmd->model);
  add_number_list_option(*command, "--rf", cmd->rf_ohm,
                         "Fault resistance(s), ohm, comma-separated (default: Rf_ohm)");
  command->add_flag("--no-jump", cmd->no_jump, "Omit the switching jumps (shows their effect)");
  add_number_option(*command, "--tolerance", cmd->options.tolerance, "Bisection tolerance, s");
  add_number_option(*command, "--t-max", cmd->options.t_max, "Longest clearing time searched, s");
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli

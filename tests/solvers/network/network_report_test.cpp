// The multi-machine run's report (solvers/network/network_report.h) is what `lyapkit network`
// prints.
#include "solvers/network/network_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "solvers/network/case_file.h"
#include "tests/report_check.h"

namespace lyapkit {
namespace {

using nlohmann::json;

NetworkRun wscc9_run(const MultiMachineOptions& sim, const StudyOptions& options) {
  const std::string path = std::string(LYAPKIT_SOURCE_DIR) + "/networks/wscc9.m";
  NetworkRun run{path, prepare_study(read_matpower_case(path), options), sim, {}, "", "", 0};
  run.result = simulate_multi_machine(run.study, sim);
  return run;
}

TEST(NetworkReport, DefaultRunIsWhatNetworkPrints) {
  const NetworkRun run = wscc9_run(MultiMachineOptions{}, StudyOptions{});
  test::expect_cli_prints(to_json(run), report(run), "network --case " + run.case_path,
                          {"seconds "});
  const json j = json::parse(to_json(run));
  EXPECT_EQ(j["synchronized"], run.result.synchronized);
  EXPECT_EQ(j["load_flow"]["buses"].size(), run.study.grid.nodes.size());
  EXPECT_TRUE(j["trace_csv"].is_null());
  EXPECT_EQ(j["lvrt"], "on");
}

TEST(NetworkReport, OmegaResetWithoutLvrtIsWhatNetworkPrints) {
  MultiMachineOptions sim;
  sim.reset.mode = ResetMode::kOmega;
  StudyOptions options;
  options.converter.lvrt.enabled = false;
  const NetworkRun run = wscc9_run(sim, options);
  test::expect_cli_prints(to_json(run), report(run),
                          "network --reset omega --lvrt off --case " + run.case_path, {"seconds "});
  const json j = json::parse(to_json(run));
  EXPECT_EQ(j["lvrt"], "off");
  EXPECT_FALSE(j.contains("lvrt_rule"));
  EXPECT_EQ(j["reset_time"].is_null(), !run.result.reset_time.has_value());
}

}  // namespace
}  // namespace lyapkit

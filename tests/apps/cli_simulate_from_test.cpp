// `lyapkit simulate --from DELTA,OMEGA` (the explorer's click): the post-fault trajectory from
// that state, where it settles, and the trigger's V and decision, checked against the model's
// equilibria and the Zubov V of `lyapkit zubov` evaluated here.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/apps/cli_runner.h"

namespace lyapkit::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

double evaluate(const nlohmann::json& coefficients, double x1, double x2) {
  double v = 0;
  for (const auto& t : coefficients)
    v += t[2].get<double>() * std::pow(x1, t[0].get<int>()) * std::pow(x2, t[1].get<int>());
  return v;
}

std::string from_args(double delta, double omega) {
  return "simulate --degree 8 --json --from " + std::to_string(delta) + "," + std::to_string(omega);
}

TEST(SimulateFrom, ReportsVAndTheDecisionOfTheZubovTrigger) {
  const nlohmann::json zubov = run_json("zubov --degree 8 --json");
  const double sep = run_json("model --json")["sep"][0].get<double>();
  const double c = zubov["c"].get<double>();
  // Well inside (V << c) and outside (V > c) the region of V^(8).
  for (const auto& [delta, omega] : {std::pair{0.9, 4.0}, std::pair{2.6, 12.0}}) {
    const nlohmann::json j = run_json(from_args(delta, omega));
    const double v = evaluate(zubov["coefficients"], delta - sep, omega);
    EXPECT_NEAR(j["v"].get<double>(), v, 1e-9 * std::max(1.0, std::abs(v)));
    EXPECT_EQ(j["level"].get<double>(), c);
    EXPECT_EQ(j["inside"].get<bool>(), v <= c) << delta << ", " << omega;
    EXPECT_NE(std::abs(v - c), 0.0);
    const auto& path = j["trajectory"];
    ASSERT_GT(path.size(), 2u);
    EXPECT_EQ(path[0][0].get<double>(), std::stod(std::to_string(delta)));
    EXPECT_EQ(path[0][1].get<double>(), std::stod(std::to_string(omega)));
  }
  EXPECT_TRUE(run_json(from_args(0.9, 4.0))["inside"].get<bool>());
  EXPECT_FALSE(run_json(from_args(2.6, 12.0))["inside"].get<bool>());
}

// The states of the safe-decisions issue that the sampled region accepted although they settle a
// pole away or never settle: the default decision (the certified region) rejects each, and the
// command's own simulation shows the fate that makes that right.
TEST(SimulateFrom, TheCertifiedDecisionRejectsStatesThatSlip) {
  for (const char* args :
       {"--from 3.45,-3.85 --degree 20", "--from 0.95,-45 --degree 16 --phi 1,0,0.5",
        "--from -2.5087,19.0608 --degree 18", "--from -2.7959,19.9842 --degree 12 --set Xc=0.24"}) {
    const nlohmann::json j = run_json(std::string("simulate --json ") + args);
    EXPECT_FALSE(j["synchronized"].get<bool>()) << args;  // the truth, by simulation
    EXPECT_TRUE(j["certified"].get<bool>()) << args << ": " << j["certificate"];
    EXPECT_EQ(j["decision"], "certified");
    EXPECT_FALSE(j["inside"].get<bool>()) << args;
  }
}

TEST(SimulateFrom, SettlesOnTheEquilibriumItStartsNear) {
  const double sep = run_json("model --json")["sep"][0].get<double>();
  // Next to the SEP and next to the SEP one turn on: settled on k = 0 and k = 1, the
  // trajectory ending within the capture radius (1e-2 rad) of that equilibrium.
  for (int k : {0, 1}) {
    const double delta = sep + 2 * kPi * k + 0.05;
    const nlohmann::json j = run_json(from_args(delta, 0.0));
    EXPECT_TRUE(j["settled"].get<bool>());
    EXPECT_EQ(j["settled_sep_k"].get<int>(), k);
    EXPECT_EQ(j["synchronized"].get<bool>(), k == 0);
    const auto& last = j["trajectory"].back();
    EXPECT_LT(std::abs(last[0].get<double>() - sep - 2 * kPi * k), 1e-2);
  }
  // A large frequency deviation: the PLL slips away (ω runs away, SPEC §2).
  const nlohmann::json far = run_json(from_args(sep, 60.0));
  EXPECT_FALSE(far["settled"].get<bool>());
  EXPECT_FALSE(far["synchronized"].get<bool>());
}

TEST(SimulateFrom, RefusesTheFaultScenarioOptions) {
  const RunResult r = run_lyapkit("simulate --from 1,2 --fault-duration 0.1");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err,
            "lyapkit: simulate: --fault-duration does not apply with --from (a run of the "
            "post-fault dynamics from that state)\n");
  const RunResult three = run_lyapkit("simulate --from 1,2,3");
  EXPECT_EQ(three.status, 1);
  EXPECT_EQ(three.err, "lyapkit: simulate: --from takes two numbers delta,omega\n");
}

}  // namespace
}  // namespace lyapkit::test

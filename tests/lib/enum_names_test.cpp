// The enum-name table: the lookup, the parse, its error message, and the words of the enums that
// use it (the CLI's and SPEC's words, which must not change).
#include "lib/enum_names.h"

#include <gtest/gtest.h>

#include "lib/system.h"
#include "solvers/certify/certify_options.h"
#include "solvers/domain/trm.h"
#include "solvers/gfl/ablm.h"
#include "solvers/gfl/simulation.h"
#include "solvers/level/critical_level_status.h"
#include "solvers/network/multi_machine.h"
#include "solvers/network/study.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

enum class Colour { kRed, kGreen, kBlue, kUnnamed };
constexpr EnumNames<Colour, 3> kColours{
    {{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}}};

TEST(EnumNames, NamesAndParsesEveryListedValue) {
  for (const auto& [value, name] : kColours) {
    EXPECT_STREQ(enum_name(kColours, value), name);
    EXPECT_EQ(parse_enum(kColours, name, "colour"), value);
  }
  EXPECT_STREQ(enum_name(kColours, Colour::kUnnamed), "?");
}

TEST(EnumNames, ARefusedNameListsTheChoices) {
  test::expect_error([] { parse_enum(kColours, "Red", "paint: colour"); },
                     "paint: colour must be red, green or blue, got 'Red'");
  constexpr EnumNames<Colour, 2> two{{{Colour::kRed, "red"}, {Colour::kBlue, "blue"}}};
  test::expect_error([&] { parse_enum(two, "", "colour"); }, "colour must be red or blue, got ''");
  constexpr EnumNames<Colour, 1> one{{{Colour::kRed, "red"}}};
  test::expect_error([&] { parse_enum(one, "green", "colour"); },
                     "colour must be red, got 'green'");
}

TEST(EnumNames, TheLibrarysWordsAreTheContractsWords) {
  EXPECT_STREQ(stage_name(Stage::kPreFault), "pre-fault");
  EXPECT_STREQ(stage_name(Stage::kFault), "fault");
  EXPECT_STREQ(stage_name(Stage::kPostFault), "post-fault");
  EXPECT_STREQ(decision_name(CertifyDecision::kCertified), "certified");
  EXPECT_STREQ(decision_name(CertifyDecision::kNotDecided), "not decided");
  EXPECT_STREQ(decision_name(CertifyDecision::kRefuted), "refuted");
  EXPECT_STREQ(critical_level_status_name(CriticalLevelStatus::kOk), "ok");
  EXPECT_STREQ(critical_level_status_name(CriticalLevelStatus::kUnverified), "unverified");
  EXPECT_STREQ(critical_level_status_name(CriticalLevelStatus::kNoCriticalPoint),
               "no-critical-point");
  EXPECT_STREQ(ablm_approximation_name(AblmApproximation::kRay), "ray");
  EXPECT_STREQ(ablm_approximation_name(AblmApproximation::kTrapezoid), "trapezoid");
  EXPECT_STREQ(ablm_approximation_name(AblmApproximation::kNone), "none");
  EXPECT_STREQ(branch_end_name(ManifoldBranch::End::kTimeLimit), "time limit");
  EXPECT_STREQ(branch_end_name(ManifoldBranch::End::kOrbit), "orbit");
  for (ResetMode mode : {ResetMode::kNone, ResetMode::kOmega, ResetMode::kOmegaDelta})
    EXPECT_EQ(parse_reset_mode(reset_mode_name(mode)), mode);
  EXPECT_STREQ(reset_mode_name(ResetMode::kOmegaDelta), "omega-delta");
  test::expect_error([] { parse_reset_mode("both", "simulate: --reset"); },
                     "simulate: --reset must be none, omega or omega-delta, got 'both'");
  for (ExtraImpedance e : {ExtraImpedance::kSeries, ExtraImpedance::kSeriesConverterBase,
                           ExtraImpedance::kParallel, ExtraImpedance::kNone})
    EXPECT_EQ(parse_extra_impedance(extra_impedance_name(e)), e);
  test::expect_error([] { parse_extra_impedance("shunt"); },
                     "network: extra impedance must be series, series-converter-base, parallel or "
                     "none, got 'shunt'");
  EXPECT_EQ(parse_network_trigger("delay"), NetworkTrigger::kDelay);
  EXPECT_STREQ(network_trigger_name(NetworkTrigger::kLyapunov), "lyapunov");
  test::expect_error([] { parse_network_trigger("time"); },
                     "network: trigger must be delay or lyapunov, got 'time'");
}

}  // namespace
}  // namespace lyapkit

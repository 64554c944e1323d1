// Hardening of `sd` (and the TRM behind zubov's coverage), issue 9 part 6: every input below
// ends within 60 s and 1 GB with one clear error line or a right answer.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/apps/bounded_run.h"

namespace lyapkit::test {
namespace {

using nlohmann::json;

TEST(CliHardeningSd, EveryCaseEndsWithOneClearLineOrARightAnswer) {
  const std::vector<HardeningCase> cases = {
      // Degenerate saddles aborted in TRM (internal error at trm.cpp:191); such gains are now
      // outside the plausible ranges, and the edges of those ranges end with an answer or a
      // clear line.
      {"sd --set Ki=1e-15", "Ki must be in [0.1, 10000]"},
      {"sd --set Kp=1e308", "Kp must be in [0.01, 1000]"},
      {"zubov --set Kp=1e308 --double --json", "Kp must be in [0.01, 1000]"},
      {"sd --set Kp=1e5", "Kp must be in [0.01, 1000]"},
      {"sd --set Ki=10000 --set Kp=0.01", "too lightly damped"},
      {"sd --set Kp=1000", "too heavily damped"},
      {"sd --set Ki=1 --set Kp=100", "too heavily damped"},
      {"zubov --set Kp=1000 --double --json", "",
       [](const json& j) {
         EXPECT_TRUE(j["trm_area"].is_null());  // no exact domain: no coverage claimed
         EXPECT_TRUE(j["coverage"].is_null());
         EXPECT_FALSE(j["coverage_note"].get<std::string>().empty());
       }},
      // Resource bounds, checked before or during the work.
      {"sd --omega-lo -1000 --omega-hi 1000 --step 0.001", "at most 4000 are allowed"},
      {"sd --step inf", "--step: expected a decimal number"},
      {"sd --step nan", "--step: expected a decimal number"},
      // Every number follows the one grammar (lib/number_text.h), naming the option.
      {"sd --step 0x10", "--step: expected a decimal number"},
      {"sd --omega-hi ' 2'", "--omega-hi: expected a decimal number"},
      {"sd --delta-left '1 '", "--delta-left: expected a decimal number"},
      {"sd --trace-margin ''", "--trace-margin: expected a decimal number"},
      {"sd --los-tolerance nan", "--los-tolerance: expected a decimal number"},
      {"sd --omega-lo -inf", "--omega-lo: expected a decimal number"},
      {"sd --delta-left 0", "delta_left must be a finite number in (0, 100] rad, got 0"},
      {"sd --omega-hi 2000", "omega_hi must be a finite number in [-1000, 1000] rad/s"},
      {"sd --los-tolerance 1", "los_tolerance must be in (0, 1), got 1"},
      // A message with a readable bound, not DBL_MAX in 309 digits.
      {"sd --trace-margin -1",
       "trace_margin_omega must be a finite number in [0, 1000] rad/s, got -1"},
      // Issue 21: X_c = 0.3 ran out of the simulation budget (exit 1, naming options that do
      // not exist), with any --trace-margin; it resolves (its omega_cr is checked against
      // simulation in cli_sd_exact_domain_test.cpp), and so does a box taller than the default
      // trace box.
      {"sd --set Xc=0.3 --json", "", [](const json& j) { EXPECT_TRUE(j["omega_cr"].is_number()); }},
      {"sd --set Xc=0.3 --trace-margin 100 --json", "",
       [](const json& j) { EXPECT_TRUE(j["omega_cr"].is_number()); }},
      {"sd --omega-lo -80 --omega-hi 80 --json", "",
       [](const json& j) { EXPECT_GT(j["area"].get<double>(), 0.0); }},
      // Too near the saddle-node to resolve: said so, no claim.
      {"sd --set Ic=2.25153712", "too close to the saddle-node"},
      {"zubov --set Ic=2.25153712 --double --json", "",
       [](const json& j) {
         EXPECT_TRUE(j["trm_area"].is_null());
         EXPECT_TRUE(j["coverage"].is_null());
         EXPECT_NE(j["coverage_note"].get<std::string>().find("saddle-node"), std::string::npos);
         // No fault can be ridden through (real CCT 0 s): no relative error, not -inf.
         EXPECT_LT(j["cct"].get<double>(), 1e-4);
         EXPECT_TRUE(j["error"].is_null());
       }},
      // Near it but resolvable: a coverage is a share, never above 1.
      {"zubov --set Ic=2.2515 --double --json", "",
       [](const json& j) {
         ASSERT_TRUE(j["trm_area"].is_number());
         if (!j["coverage"].is_null()) {
           EXPECT_GE(j["coverage"].get<double>(), 0.0);
           EXPECT_LE(j["coverage"].get<double>(), 1.0);
         } else {
           EXPECT_FALSE(j["coverage_note"].get<std::string>().empty());
         }
       }},
      {"sd --set Ic=2.2515 --json", "",
       [](const json& j) {
         // Simulated row by row in tests/solvers/trm_saddle_node_test.cpp: about 1.75e-4 rad²/s.
         EXPECT_GT(j["area"].get<double>(), 1.5e-4);
         EXPECT_LT(j["area"].get<double>(), 2.0e-4);
       }},
  };
  for (const HardeningCase& c : cases) check_hardening_case(c);
}

TEST(CliHardeningSd, CsvToAnUnwritablePathFailsCleanly) {
  // The CSV goes through write_file_atomically (temp file + rename, tested in lib/): a path it
  // cannot write is refused with one line, and no partial file is left.
  const TempDir dir;
  const std::string missing = dir.file("no/such/folder/b.csv").string();
  check_hardening_case({"sd --csv '" + missing + "'", "--csv: cannot write"});
  EXPECT_FALSE(std::filesystem::exists(missing));
}

}  // namespace
}  // namespace lyapkit::test

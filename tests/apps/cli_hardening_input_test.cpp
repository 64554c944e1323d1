// Issue 9 part 6, inputs of `model`, `cct`, `zubov`, `ablm` and the common options: every
// input ends within 60 s and 1 GB with one clear line naming it, or with a right answer
// (checked here without the library's own numbers).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/apps/bounded_run.h"

namespace {

using namespace lyapkit::test;
using nlohmann::json;

void check_all(const std::vector<HardeningCase>& cases) {
  for (const HardeningCase& c : cases) check_hardening_case(c);
}

// A real CCT row is consistent: the CCT is the stable end of a bracket no wider than the
// bisection tolerance (1e-5 s by default), or every clearing time up to t_max is stable.
void expect_consistent_cct(const json& j) {
  if (j["cct"].is_null()) {
    EXPECT_GT(j["bracket"][0].get<double>(), 0.0);
    return;
  }
  const double cct = j["cct"].get<double>(), lo = j["bracket"][0].get<double>(),
               hi = j["bracket"][1].get<double>();
  EXPECT_EQ(cct, lo);
  EXPECT_GT(hi, lo);
  EXPECT_LE(hi - lo, 1e-5);
}

TEST(HardeningInput, NumbersFollowOneStrictGrammar) {
  check_all({
      {"model --set Ki=0x10", "--set: parameter override 'Ki=0x10': expected a decimal number"},
      {"model --set 'Ki= 1'", "--set: parameter override 'Ki= 1': expected a decimal number"},
      {"model --set 'Ki=1 '", "--set: parameter override 'Ki=1 ': expected a decimal number"},
      {"model --set Ki=inf", "--set: parameter override 'Ki=inf': expected a decimal number"},
      {"model --set Ki=1e-400", "underflows to 0"},
      {"model --set Ki=1e400", "beyond the range of a double"},
      {"cct --rf , --json", "--rf: empty item in ','"},
      {"cct --rf 1,,2", "--rf: empty item in '1,,2'"},
      {"cct --rf ''", "--rf: empty item in ''"},
      {"cct --rf 0x1", "--rf: expected a decimal number"},
      {"cct --tolerance ' 1e-5'", "--tolerance: expected a decimal number"},
      {"zubov --phi 1,,0.05", "--phi: empty item"},
      {"zubov --phi 1,0,nan", "--phi: expected a decimal number"},
      {"zubov --degree 0x10", "--degree: expected an integer"},
      {"zubov --rays 7.5", "--rays: expected an integer"},
      {"zubov --degrees 4::8", "--degrees: empty item"},
      {"zubov --degrees 4:8:2:1", "--degrees: expected A:B or A:B:S"},
      {"zubov --degrees 4:99999999999", "beyond the range of an integer"},
      {"zubov --phi-terms '3,0,0x1'", "--phi-terms c: expected a decimal number"},
      {"zubov --phi-terms '3,0,1;;'", "--phi-terms: empty item"},
      {"ablm --rf ' 1'", "--rf: expected a decimal number"},
      {"model --config ''", "--config: parameter file: the file name is empty"},
      // The accepted forms give the same model as the plain numbers.
      {"model --set Ki=+1.0e2 --set Xc=.36 --json", "",
       [](const json& j) {
         EXPECT_EQ(j["params"]["Ki"].get<double>(), 100.0);
         EXPECT_EQ(j["params"]["Xc"].get<double>(), 0.36);
       }},
  });
}

TEST(HardeningInput, TomlValuesFollowTheSameGrammar) {
  const TempDir dir;
  const auto config = [&dir](const std::string& name, const std::string& text) {
    write_text(dir.file(name), text);
    return "model --config '" + dir.file(name).string() + "'";
  };
  check_all({
      {config("hex.toml", "Ki = 0x10\n"), "parameter Ki must be a decimal number"},
      {config("octal.toml", "Ki = 0o17\n"), "parameter Ki must be a decimal number"},
      {config("inf.toml", "Ki = inf\n"), "parameter Ki must be a decimal number"},
      {config("nan.toml", "Ki = nan\n"), "parameter Ki must be a decimal number"},
      {config("range.toml", "Ki = 1e308\n"), "Ki must be in [0.1, 10000]"},
      {config("int.toml", "Ki = 120\n") + " --json", "",
       [](const json& j) { EXPECT_EQ(j["params"]["Ki"].get<double>(), 120.0); }},
  });
}

TEST(HardeningInput, ParametersOutsideTheirPlausibleRangeAreRefusedByName) {
  check_all({
      {"cct --set Ki=1e308", "model: Ki must be in [0.1, 10000] 1/s^2 per p.u."},
      {"cct --set Ki=1e-308", "model: Ki must be in [0.1, 10000]"},  // subnormal, read as such
      {"sd --set Kp=1e5", "model: Kp must be in [0.01, 1000] 1/s per p.u."},
      {"model --set Ic=1e308", "model: Ic must be in [0.001, 10] p.u."},
      {"model --set Ug=0", "model: Ug must be in [0.01, 10] p.u."},
      {"model --set phi_I=4", "model: phi_I must be in"},
      {"model --set Xc=1e3", "model: Xc must be in [-100, 100] p.u."},
      {"model --set Rf_ohm=0", "model: Rf_ohm must be in [0.001, 1e+06] ohm"},
      {"cct --rf 1e7", "cct: --rf: Rf_ohm must be in [0.001, 1e+06] ohm"},
      {"zubov --rf 0", "zubov: --rf: Rf_ohm must be in"},
      {"ablm --rf -1", "ablm: --rf: Rf_ohm must be in"},
      // Z_g = −Z_l: the network is resonant, and that is what the message says.
      {"model --set Rg=0 --set Rl=0 --set Xg=-5", "pre-fault network is resonant"},
  });
}

TEST(HardeningInput, NoEquilibriumMessageShowsTheDifference) {
  // Ic just above the saddle-node (|P_m| = P_e near Ic = 2.2515375): both numbers with
  // enough digits to differ, and their ratio.
  check_all({{"model --set Ic=2.25154", "|P_m|/P_e = 1.0000"},
             {"model --set Ic=2.25154", "rad/s^2, P_e = "}});
  const BoundedRun b = run_lyapkit_bounded("model --set Ic=2.25154");
  const auto number_after = [&b](const std::string& label) {
    return std::stod(b.run.err.substr(b.run.err.find(label) + label.size()));
  };
  EXPECT_GT(number_after("|P_m| = "), number_after("P_e = "));
}

TEST(HardeningInput, CctOptionsAndParameterCornersEndInTime) {
  check_all({
      {"cct --tolerance 0", "cct: tolerance must be in [1e-09, 0.1] s, got 0"},
      {"cct --t-max 1e9", "cct: t_max must be in (0, 100] s"},
      {"cct --t-max 0", "cct: t_max must be in (0, 100] s"},
      // The corners of the PLL gains' range are accepted and end in bounded time.
      {"cct --set Ki=10000 --set Kp=1000 --json", "", expect_consistent_cct},
      {"cct --set Ki=0.1 --set Kp=0.01 --json", "", expect_consistent_cct},
      {"cct --set Ki=10000 --set Kp=0.01 --json", "", expect_consistent_cct},
      {"cct --rf $(seq -s, 1 101)", "cct: at most 100 fault resistances (--rf) per run, got 101"},
      {"cct --rf 1 --rf 2 --json", "",
       [](const json& j) {
         ASSERT_EQ(j["results"].size(), 2u);
         EXPECT_EQ(j["results"][0]["rf_ohm"].get<double>(), 1.0);
         EXPECT_EQ(j["results"][1]["rf_ohm"].get<double>(), 2.0);
       }},
  });
}

TEST(HardeningInput, ZubovRaysAndDegreesAreBounded) {
  check_all({
      {"zubov --rays 2147483647", "zubov: rays must be 8..100000, got 2147483647"},
      {"zubov --rays 7", "zubov: rays must be 8..100000, got 7"},
      {"zubov --degrees 4:8:0", "S >= 1"},
      {"zubov --degrees 8:4", "2 <= A <= B <= 40 and S >= 1, got 8:4:1"},
      {"zubov --degrees 4:41", "A <= B <= 40"},
      // A huge step gives the first degree only, without overflowing the sweep.
      {"zubov --degrees 2:40:2147483647 --json", "",
       [](const json& j) { EXPECT_EQ(j["degree"].get<int>(), 2); }},
      // A:B is documented: step 1.
      {"zubov --degrees 4:8 --json", "",
       [](const json& j) {
         ASSERT_EQ(j["rows"].size(), 5u);
         for (int k = 0; k < 5; ++k) EXPECT_EQ(j["rows"][k]["degree"].get<int>(), 4 + k);
       }},
      {"zubov --degrees 4:4 --json", "",
       [](const json& j) { EXPECT_EQ(j["degree"].get<int>(), 4); }},
  });
}

TEST(HardeningInput, NonFiniteResultsAreErrorsNamingTheField) {
  check_all({
      {"zubov --phi 1e308,0,1e308 --json", "zubov: the coefficient of x1^"},
      {"zubov --phi-terms '3,0,1e308' --json", "zubov: the coefficient of x1^"},
      {"zubov --phi 1e308,0,1e308", "overflows double"},
  });
}

}  // namespace

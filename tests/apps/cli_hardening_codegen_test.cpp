// Hardening of `atrm` and `codegen` (issue 9, part 6): every case ends within 60 s and 1 GB
// with a right answer or one clear stderr line naming the input (tests/apps/bounded_run.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tests/apps/bounded_run.h"

namespace {

using namespace lyapkit::test;
using nlohmann::json;

TEST(CliHardeningCodegen, EveryCaseEndsWithARightAnswerOrOneClearLine) {
  const TempDir dir;
  std::filesystem::create_directories(dir.file("folder"));
  const std::string out = "'" + dir.file("v.h").string() + "'";
  const std::string zubov = "codegen --method zubov --degree 4 --double --out " + out;
  const std::string atrm_gen = "codegen --method atrm --degrees 4 --out " + out;
  std::vector<HardeningCase> cases = {
      // Non-finite inputs and results of atrm: an error naming the field, never JSON null.
      {"atrm --v0 1e308,0,1e308 --json", "atrm: v0"},
      {"atrm --v0 1e308,0,1e308 --k0 0.8 --json", "atrm: v0"},
      {"atrm --v0 inf,0,1 --k0 0.8 --json", "--v0: expected a decimal number"},
      {"atrm --v0 1,nan,1 --k0 0.8 --json", "--v0: expected a decimal number"},
      {"atrm --v0 1,0,0.01 --k0 inf --json", "--k0: expected a decimal number"},
      {"atrm --v0 1,0,0.01 --k0 nan --json", "--k0: expected a decimal number"},
      {"atrm --k0 0.5 --margin 0.5 --json", "atrm: margin and k0 both given"},
      // Start regions the level search cannot see: beyond its box, or below its resolution.
      {"atrm --v0 1,0,0.01 --k0 1e300 --json", "beyond the search box"},
      {"atrm --v0 1,0,1e-300 --k0 0.8 --json", "beyond the search box"},
      {"atrm --v0 1e150,0,1e150 --k0 0.8 --json", "below the level search's resolution"},
      {"atrm --k0 1e-300 --json", "below the level search's resolution"},
      {"atrm --margin inf --json", "--margin: expected a decimal number"},
      {"atrm --degrees 6,40 --json", "atrm: degrees"},
      // Every number follows the one grammar (lib/number_text.h), naming the option.
      {"atrm --rf 1,,2", "--rf: expected a decimal number (like 0.36, -2 or 1e-3), got '1,,2'"},
      {"atrm --rf 0x1", "--rf: expected a decimal number"},
      {"atrm --k0 ' 0.8'", "--k0: expected a decimal number"},
      {"atrm --margin '0.9 '", "--margin: expected a decimal number"},
      {"atrm --v0 1,,0.01", "--v0: empty item in '1,,0.01'"},
      {"atrm --v0 1,0", "atrm: v0 takes the 3 coefficients of x_i x_j (i <= j) of 2 states"},
      {"atrm --degrees 6,,10", "--degrees: empty item in '6,,10'"},
      {"atrm --degrees 0x6", "--degrees: expected an integer"},
      {"atrm --degrees '6, 10'", "--degrees: expected an integer"},
      {"atrm --degrees 6,inf", "--degrees: expected an integer"},
      {"atrm --set Kp=20 --degrees 6,10 --json", "",
       [](const json& j) {
         EXPECT_TRUE(j.at("certified").get<bool>());
         EXPECT_EQ(j.at("degree"), 10);
       }},
      // codegen: atrm's checks hold in it; numbers follow the grammar (more cases below).
      {atrm_gen + " --v0 1e308,0,1e308 --k0 1", "atrm: v0"},
      {atrm_gen + " --k0 inf", "--k0: expected a decimal number"},
      {"codegen --method zubov --degree 0x10 --out " + out, "--degree: expected an integer"},
      // The header and the JSON never share stdout; the output file is written atomically.
      {"codegen --method zubov --degree 4 --double --json --out /dev/stdout", "stdout"},
      {"codegen --method zubov --degree 4 --double --json --out /dev/fd/1", "stdout"},
      {"codegen --method zubov --degree 4 --double --out /dev/full", "cannot write /dev/full"},
      {"codegen --method zubov --degree 4 --double --out '" + dir.file("folder").string() + "'",
       "is a folder"},
      {"codegen --method zubov --degree 4 --double --json --out " + out, "",
       [](const json& j) { EXPECT_EQ(j.at("degree"), 4); }},
  };
  // codegen --method atrm ARGS --out: the other method's options are refused, not ignored, and
  // every number follows the grammar.
  const std::pair<const char*, const char*> atrm_cases[] = {
      {"--phi 1,0,1", "--phi is an option of --method zubov"},
      {"--degree 8", "--degree is an option of --method zubov"},
      {"--double", "--double is an option of --method zubov"},
      {"--rays 100", "--rays is an option of --method zubov"},
      {"--degrees 4,,8", "--degrees: empty item"},
      {"--k0 0x1", "--k0: expected a decimal number"},
  };
  for (const auto& [args, message] : atrm_cases)
    cases.push_back({"codegen --method atrm " + std::string(args) + " --out " + out, message});
  // codegen --method zubov (degree 4, double) + ARGS: atrm's options refused; numbers; names
  // (reserved identifiers and keywords refused, "abc" accepted).
  const std::pair<const char*, const char*> zubov_cases[] = {
      {" --v0 1,0,1", "--v0 is an option of --method atrm"},
      {" --k0 1", "--k0 is an option of --method atrm"},
      {" --degrees 4,8", "--degrees is an option of --method atrm"},
      {" --margin 0.5", "--margin is an option of --method atrm"},
      {" --phi 1,,0.05", "--phi: empty item in '1,,0.05'"},
      {" --phi '1,0, 0.05'", "--phi: expected a decimal number"},
      {" --phi 1,nan,0.05", "--phi: expected a decimal number"},
      {" --rays 0x100", "--rays: expected an integer"},
      {" --rf inf", "--rf: expected a decimal number"},
      {" --name _X", "'_X'"},
      {" --name __x", "'__x'"},
      {" --name a__b", "'a__b'"},
      {" --name _lower", "'_lower'"},
      {" --name trailing_", "'trailing_'"},
      {" --name double", "keyword"},
      {" --name class", "keyword"},
      {" --name abc", ""},
  };
  for (const auto& [args, message] : zubov_cases) cases.push_back({zubov + args, message});
  for (const HardeningCase& c : cases) check_hardening_case(c);
}

}  // namespace

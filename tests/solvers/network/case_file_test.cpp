// The MATPOWER case reader: the shipped WSCC 9-bus case, and errors that name file, line and
// field.
#include "solvers/network/case_file.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/expect_error.h"

namespace lyapkit {
namespace {

using test::expect_error;

// A two-bus case: slack generator at bus 1, a load at bus 2, one line.
constexpr const char* kBus2 = "2 1 50 10 0 0 1 1 0 230 1 1.1 0.9;";
std::string two_bus(const std::string& bus_row_2 = kBus2,
                    const std::string& branch_row = "1 2 0.01 0.1 0.02 0 0 0 0 0 1 -360 360;") {
  return "function mpc = tiny\nmpc.version = '2';\nmpc.baseMVA = 100;\n"
         "mpc.bus = [\n  1 3 0 0 0 0 1 1.0 0 230 1 1.1 0.9; % the slack\n  " +
         bus_row_2 +
         "\n];\nmpc.gen = [\n  1 0 0 300 -300 1.0 100 1 250 10;\n];\n"
         "mpc.branch = [\n  " +
         branch_row + "\n];\nmpc.gencost = [ 2 0 0 3 0.1 20 0 ];\n";
}

TEST(CaseFile, ReadsTheShippedWscc9Case) {
  const PowerCase pc = read_matpower_case(LYAPKIT_SOURCE_DIR "/networks/wscc9.m");
  EXPECT_EQ(pc.base_mva, 100.0);
  ASSERT_EQ(pc.buses.size(), 9u);
  ASSERT_EQ(pc.gens.size(), 3u);
  ASSERT_EQ(pc.branches.size(), 9u);
  // The data of the issue (Anderson & Fouad, on 100 MVA).
  const CaseBus& load5 = pc.buses[pc.bus_index(5)];
  EXPECT_EQ(load5.pd, 125.0);
  EXPECT_EQ(load5.qd, 50.0);
  EXPECT_EQ(pc.gens[pc.gen_index(2)].pg, 163.0);
  EXPECT_EQ(pc.gens[pc.gen_index(3)].vg, 1.025);
  bool found = false;
  for (const CaseBranch& br : pc.branches)
    if (br.from == 5 && br.to == 7) {
      found = true;
      EXPECT_EQ(br.r, 0.032);
      EXPECT_EQ(br.x, 0.161);
      EXPECT_DOUBLE_EQ(br.b / 2, 0.153);
    }
  EXPECT_TRUE(found);
}

TEST(CaseFile, ReadsCommentsCommasAndIgnoresOtherFields) {
  const PowerCase pc = parse_matpower_case(
      two_bus("2, 1, 50, 10, 0, 0, 1, 1, 0, 230, 1, 1.1, 0.9 % comma separated"), "tiny.m");
  ASSERT_EQ(pc.buses.size(), 2u);
  EXPECT_EQ(pc.buses[1].pd, 50.0);
  EXPECT_EQ(pc.branches.size(), 1u);
}

TEST(CaseFile, DropsOutOfServiceBranches) {
  const PowerCase pc =
      parse_matpower_case(two_bus(kBus2, "1 2 0.01 0.1 0.02 0 0 0 0 0 0 -360 360;"), "tiny.m");
  EXPECT_TRUE(pc.branches.empty());
}

TEST(CaseFile, ErrorsNameFileLineAndField) {
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {two_bus("2 1 fifty 10 0 0 1 1 0 230 1 1.1 0.9;"),
       "tiny.m line 6: mpc.bus row 2 column 3 (PD): expected a finite number, got 'fifty'"},
      {two_bus("2 1 50 10 0 0 1 1 0;"), "tiny.m line 6: mpc.bus row 2 has 9 columns, needs 13"},
      {two_bus("2 7 50 10 0 0 1 1 0 230 1 1.1 0.9;"),
       "mpc.bus row 2 column 2 (BUS_TYPE): must be 1 (PQ), 2 (PV) or 3 (slack), got 7"},
      {two_bus("2 3 50 10 0 0 1 1 0 230 1 1.1 0.9;"), "needs exactly one slack bus"},
      {two_bus(kBus2, "1 9 0.01 0.1 0.02 0 0 0 0 0 1 -360 360;"),
       "tiny.m line 12: mpc.branch row 1 column 2 (T_BUS): bus 9 is not in mpc.bus"},
      {two_bus(kBus2, "1 2 0 0 0.02 0 0 0 0 0 1 -360 360;"),
       "mpc.branch row 1 column 4 (BR_X): the series impedance r + jx must be non-zero"},
      {"mpc.baseMVA = 100;\nmpc.bus = [\n 1 3 0 0 0 0 1 1 0 230 1 1.1 0.9;\n",
       "mpc.bus is not closed"},
      {"mpc.bus = [ 1 3 0 0 0 0 1 1 0 230 1 1.1 0.9 ];", "tiny.m: mpc.baseMVA is missing"},
      {"mpc.baseMVA = 100;\nmpc.bus = [ 1 3 0 0 0 0 1 1 0 230 1 1.1 0.9 ];",
       "tiny.m: mpc.gen is missing or empty"},
      {"mpc.baseMVA = -5;\n", "tiny.m line 1: mpc.baseMVA: must be > 0 MVA, got -5"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    expect_error([&] { parse_matpower_case(c.text, "tiny.m"); }, c.message);
  }
}

TEST(CaseFile, MissingFileIsOneClearError) {
  expect_error([] { read_matpower_case("/nonexistent/case.m"); },
               "cannot read case file '/nonexistent/case.m'");
}

}  // namespace
}  // namespace lyapkit

// README.md's PLL-reset scenario table (SPEC §5, paper Fig. 10/11): every cell is run as
// `lyapkit simulate ... --json` and must equal what the README says. Independently of the
// simulator, the §1 column (LVRT off, limiter off) is judged by classify() of eq. (3) from the
// §1 clearing state with the documented reset applied, and the paper column's LOS/stable
// claims must hold in every mode.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cctype>
#include <nlohmann/json.hpp>
#include <ostream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "lib/units.h"
#include "solvers/flow/cct.h"
#include "solvers/flow/classify.h"
#include "tests/apps/cli_runner.h"
#include "tests/flow_fixtures.h"

namespace {

using namespace lyapkit;
using namespace lyapkit::test;
using nlohmann::json;

// simulate's RK4 at 50 µs on the phasor PLL against clearing_state's dopri5 (rtol 1e-9) on
// eq. (3): both far below this over a fault of at most 1 s.
constexpr double kSameModelTolerance = 1e-5;

struct Cell {
  double xc, fault;
  std::string reset, paper;
  bool judged_unstable;
  bool lvrt, limiter;
  bool synchronized;
  int k;  // settled_sep_k when synchronized
  int slips;
};

std::vector<std::string> split_row(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line.substr(1));
  for (std::string cell; std::getline(in, cell, '|');) {
    const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

// The table under the header "| X_c | fault (s) | reset | judged unstable | paper ...", one
// Cell per row and mode column. Throws std::runtime_error if a cell cannot be read.
std::vector<Cell> readme_cells() {
  std::istringstream readme(read_text(LYAPKIT_SOURCE_DIR "/README.md"));
  const std::regex mode_re(R"(LVRT (on|off), limiter (on|off))");
  const std::regex outcome_re(R"((yes|no): (?:k = (-?\d+), )?(\d+) slips?)");
  std::vector<Cell> cells;
  std::vector<std::pair<bool, bool>> modes;
  bool in_table = false;
  for (std::string line; std::getline(readme, line);) {
    if (!in_table) {
      if (line.rfind("| X_c | fault (s) | reset | judged unstable | paper", 0) != 0) continue;
      in_table = true;
      const std::vector<std::string> header = split_row(line);
      for (size_t c = 5; c < header.size(); ++c) {
        std::smatch m;
        if (!std::regex_match(header[c], m, mode_re))
          throw std::runtime_error("README scenario table: bad mode column '" + header[c] + "'");
        modes.emplace_back(m[1] == "on", m[2] == "on");
      }
      continue;
    }
    if (line.rfind("|---", 0) == 0) continue;
    if (line.rfind("|", 0) != 0) break;
    const std::vector<std::string> row = split_row(line);
    if (row.size() != 5 + modes.size())
      throw std::runtime_error("README scenario table: wrong cell count in: " + line);
    for (size_t c = 0; c < modes.size(); ++c) {
      std::smatch m;
      if (!std::regex_match(row[5 + c], m, outcome_re))
        throw std::runtime_error("README scenario table: bad cell '" + row[5 + c] + "'");
      cells.push_back({std::stod(row[0]), std::stod(row[1]), row[2], row[4], row[3] == "yes",
                       modes[c].first, modes[c].second, m[1] == "yes",
                       m[2].matched ? std::stoi(m[2]) : 0, std::stoi(m[3])});
    }
  }
  return cells;
}

const std::vector<Cell>& cells() {
  static const std::vector<Cell> all = readme_cells();
  return all;
}

std::string on_off(bool on) { return on ? "on" : "off"; }

void PrintTo(const Cell& c, std::ostream* os) {
  *os << "X_c " << c.xc << ", fault " << c.fault << " s, reset " << c.reset << ", LVRT "
      << on_off(c.lvrt) << ", limiter " << on_off(c.limiter);
}

// The §1 model's own verdict: clearing state with both jumps, the reset as documented
// (ω reset: ω = −2π, δ kept; ω&δ reset: δ = 0, ω = 0), then eq. (3) to a SEP or LOS.
Outcome section1_fate(const Cell& c) {
  Params p;
  p.Xc = c.xc;
  const GflModel model(p);
  Vec2 x = clearing_state(gfl_scenario(model), c.fault);
  if (c.judged_unstable && c.reset == "omega") x[1] = -2.0 * kPi;
  if (c.judged_unstable && c.reset == "omega-delta") x = Vec2(0.0, 0.0);
  return test::classify_post_fault(model, x);
}

TEST(ReadmeSimulateTable, HasEveryStatedScenarioInFourModes) {
  // SPEC §5: X_c = 0.36 (0.27 s, 1 s; three resets), X_c = 0.6 (0.232 s, 1 s; three
  // resets), and short faults; LVRT on/off × limiter on/off.
  EXPECT_EQ(cells().size(), 14u * 4u);
}

class ReadmeSimulateCell : public ::testing::TestWithParam<Cell> {};

TEST_P(ReadmeSimulateCell, ProgramPrintsWhatTheReadmeSays) {
  const Cell& c = GetParam();
  const std::string args = fmt::format(
      "simulate --set Xc={} --fault-duration {} --reset {} --lvrt {} --limiter {} --json", c.xc,
      c.fault, c.reset, on_off(c.lvrt), on_off(c.limiter));
  SCOPED_TRACE(args);
  const json j = run_json(args);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["lvrt"], on_off(c.lvrt));
  EXPECT_EQ(j["limiter"], on_off(c.limiter));
  EXPECT_EQ(j["judged_unstable"].get<bool>(), c.judged_unstable);
  EXPECT_EQ(j["reset_fired"].get<bool>(), c.judged_unstable && c.reset != "none");
  EXPECT_EQ(j["synchronized"].get<bool>(), c.synchronized) << j["outcome"];
  EXPECT_EQ(j["slips"].get<int>(), c.slips) << j["outcome"];
  if (c.synchronized) {
    ASSERT_TRUE(j["settled_sep_k"].is_number_integer()) << j["settled_sep_k"];
    EXPECT_EQ(j["settled_sep_k"].get<int>(), c.k);
    const std::string outcome = j["outcome"];
    EXPECT_EQ(outcome.rfind("synchronised on the original SEP delta_s", 0) == 0, c.k == 0)
        << outcome;
  } else {
    EXPECT_TRUE(j["settled_sep_k"].is_null());
    // Without a successful reset the frequency runs to the limiter when there is one.
    EXPECT_EQ(j["limiter_reached"].get<bool>(), c.limiter);
  }

  // The paper's (and SPEC §5's) claims hold in every mode.
  if (c.paper.rfind("LOS", 0) == 0) {
    EXPECT_FALSE(c.synchronized) << c.paper;
  }
  if (c.paper.rfind("stable", 0) == 0) {
    EXPECT_TRUE(c.synchronized) << c.paper;
  }
  if (c.paper.rfind("no reset", 0) == 0) {
    EXPECT_FALSE(j["reset_fired"].get<bool>()) << c.paper;
  }

  if (!c.lvrt && !c.limiter) {  // SPEC §1 exactly: an independent verdict
    Params p;
    p.Xc = c.xc;
    const Vec2 x_clear = clearing_state(gfl_scenario(GflModel(p)), c.fault);
    EXPECT_NEAR(j["state_at_exit"][0].get<double>(), x_clear[0], kSameModelTolerance);
    EXPECT_NEAR(j["state_at_exit"][1].get<double>(), x_clear[1], kSameModelTolerance);
    const Outcome fate = section1_fate(c);
    EXPECT_EQ(fate.settled, c.synchronized) << fate.reason;
    if (fate.settled) {
      EXPECT_EQ(fate.sep_index, c.k) << fate.reason;
    }
  }
}

std::string cell_name(const ::testing::TestParamInfo<Cell>& info) {
  const Cell& c = info.param;
  std::string name = fmt::format("Xc{}_Fault{}_{}_Lvrt{}_Limiter{}", c.xc, c.fault, c.reset,
                                 on_off(c.lvrt), on_off(c.limiter));
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = ch == '.' ? 'p' : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Readme, ReadmeSimulateCell, ::testing::ValuesIn(cells()), cell_name);

}  // namespace

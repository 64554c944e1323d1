// The sweep's point list (solvers/sweep.h, SPEC §9): grid values, product order, shards, CSV.
#include "solvers/sweep.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/expect_error.h"

namespace lyapkit {
namespace {

using test::expect_error;

TEST(SweepGrid, IncludesStopAndGivesDecimalValues) {
  const SweepPoints p = sweep_grid({parse_sweep_axis("Xc=0.2:0.6:0.1")});
  ASSERT_EQ(p.keys, std::vector<std::string>{"Xc"});
  const std::vector<double> want = {0.2, 0.3, 0.4, 0.5, 0.6};  // the decimals, exactly
  ASSERT_EQ(p.values.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(p.values[i][0], want[i]) << i;
}

TEST(SweepGrid, StopIsIncludedWithinHalfAStep) {
  EXPECT_EQ(sweep_grid({{"Ki", 50, 249, 50}}).values.size(), 5u);  // 250 is within half a step
  EXPECT_EQ(sweep_grid({{"Ki", 50, 224, 50}}).values.size(), 4u);  // 250 is not
  EXPECT_EQ(sweep_grid({{"Ki", 50, 50, 10}}).values.size(), 1u);
}

TEST(SweepGrid, IsTheCartesianProductFirstAxisSlowest) {
  const SweepPoints p = sweep_grid({{"Xc", 0.3, 0.4, 0.1}, {"Ki", 100, 300, 100}});
  const std::vector<std::vector<double>> want = {{0.3, 100}, {0.3, 200}, {0.3, 300},
                                                 {0.4, 100}, {0.4, 200}, {0.4, 300}};
  EXPECT_EQ(p.values, want);
  EXPECT_EQ(p.keys, (std::vector<std::string>{"Xc", "Ki"}));
}

TEST(SweepGrid, RejectsBadAxesNamingTheField) {
  expect_error([] { sweep_grid({{"Foo", 1, 2, 1}}); }, "unknown parameter 'Foo'");
  expect_error([] { sweep_grid({{"Xc", 0.1, 0.2, 0}}); }, "grid Xc: STEP must be > 0");
  expect_error([] { sweep_grid({{"Xc", 0.1, 0.2, -1}}); }, "grid Xc: STEP must be > 0");
  expect_error([] { sweep_grid({{"Xc", 0.3, 0.2, 0.1}}); }, "grid Xc: STOP 0.2 is below START 0.3");
  expect_error([] { sweep_grid({{"Ki", -1, 2, 1}}); }, "grid Ki START: Ki must be in");
  expect_error([] { sweep_grid({{"Xc", 0.1, 0.2, 0.1}, {"Xc", 1, 2, 1}}); }, "Xc is given twice");
  expect_error(
      [] {
        sweep_grid({{"Xc", 0, 1, 1e-3}, {"Ki", 1, 1000, 1}});
      },
      "grid Ki: the grid has more than 1000000 points");
  expect_error([] { parse_sweep_axis("Xc=0.1:0.2"); }, "grid 'Xc=0.1:0.2': expected KEY=START");
  expect_error([] { parse_sweep_axis("Xc=0.1:x:0.1"); }, "grid 'Xc=0.1:x:0.1' STOP");
}

TEST(SweepShard, TakesIndicesCongruentToK) {
  EXPECT_EQ(shard_indices(10, 1, 3), (std::vector<std::size_t>{1, 4, 7}));
  EXPECT_EQ(shard_indices(2, 3, 4), std::vector<std::size_t>{});
  // The shards partition the list.
  std::vector<int> seen(25, 0);
  for (int k = 0; k < 4; ++k)
    for (std::size_t i : shard_indices(25, k, 4)) ++seen[i];
  EXPECT_EQ(seen, std::vector<int>(25, 1));
  expect_error([] { shard_indices(5, 3, 3); }, "shard 3/3");
  expect_error([] { shard_indices(5, 0, 0); }, "shard 0/0");
}

TEST(SweepPointsCsv, ReadsAHeaderOfKeysAndRows) {
  const std::string path = ::testing::TempDir() + "sweep_points.csv";
  std::ofstream(path) << "Xc, Ki\n0.3,100\n\n0.45 ,2e2\r\n";
  const SweepPoints p = read_sweep_points_csv(path);
  EXPECT_EQ(p.keys, (std::vector<std::string>{"Xc", "Ki"}));
  EXPECT_EQ(p.values, (std::vector<std::vector<double>>{{0.3, 100}, {0.45, 200}}));
}

TEST(SweepPointsCsv, RejectsBadFilesNamingLineAndKey) {
  const std::string path = ::testing::TempDir() + "sweep_bad.csv";
  const auto expect_csv_error = [&](const std::string& text, const std::string& fragment) {
    std::ofstream(path) << text;
    expect_error([&] { read_sweep_points_csv(path); }, fragment);
  };
  expect_csv_error("Xc,Foo\n1,2\n", "line 1: unknown parameter 'Foo'");
  expect_csv_error("Xc,Ki\n0.3\n", "line 2: 1 values for 2 keys");
  expect_csv_error("Xc,Ki\n0.3,abc\n", "line 2 Ki");
  expect_csv_error("Xc,Ki\n0.3,-5\n", "line 2 Ki: Ki must be in");
  expect_csv_error("Xc,Ki\n", "no points");
  expect_error([] { read_sweep_points_csv("/nonexistent/p.csv"); }, "cannot open the file");
}

}  // namespace
}  // namespace lyapkit

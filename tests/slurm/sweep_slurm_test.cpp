// scripts/sweep_slurm.sh on a single-node Slurm cluster started for the test
// (tests/slurm/single_node_cluster.sh): a 4-task job array and its merge job give the records
// of the same sweep run locally. ctest label `slurm`; needs root and scripts/setup.sh.
#include <gtest/gtest.h>

#include "tests/apps/cli_runner.h"
#include "tests/sweep_records.h"

namespace lyapkit::test {
namespace {

TEST(SweepSlurm, FourTaskArrayMergesToTheLocalSweep) {
  TempDir dir;
  const std::string grid = "--grid Xc=0.3:0.5:0.1 --grid Ki=100:250:50";  // 3 × 4 points
  const RunResult local = run_shell("'" LYAPKIT_BIN "' sweep " + grid + " --threads 1 --out '" +
                                    dir.file("local.jsonl").string() + "'");
  ASSERT_EQ(local.status, 0) << local.err;
  const RunResult r = run_shell(
      "bash '" LYAPKIT_SOURCE_DIR "/tests/slurm/single_node_cluster.sh' bash '" LYAPKIT_SOURCE_DIR
      "/scripts/sweep_slurm.sh' --shards 4 --wait --lyapkit '" LYAPKIT_BIN "' --dir '" +
      dir.file("slurm").string() + "' -- " + grid);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("array job"), std::string::npos) << r.out;
  for (int k = 0; k < 4; ++k) {  // task K ran shard K/4
    const auto shard = read_records(dir.file("slurm") / ("shard-" + std::to_string(k) + ".jsonl"));
    EXPECT_EQ(shard.size(), 3u);
    for (const auto& rec : shard) EXPECT_EQ(rec["index"].get<int>() % 4, k);
  }
  const auto merged = read_records(dir.file("slurm") / "merged.jsonl");
  expect_same_records(merged, read_records(dir.file("local.jsonl")));
  for (const auto& rec : merged) expect_direct_cct(rec);
}

}  // namespace
}  // namespace lyapkit::test

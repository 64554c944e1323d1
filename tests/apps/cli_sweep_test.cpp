// `lyapkit sweep`, `sweep-merge`, `sweep-report` and scripts/sweep_parallel.sh (SPEC §9): each
// record is its command's own --json output for the point; shards through GNU parallel, a
// killed and resumed run, and the merge give the same records as one unsharded run.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "tests/apps/cli_runner.h"
#include "tests/svg_check.h"
#include "tests/sweep_records.h"

namespace lyapkit::test {
namespace {

// Small grids: a CCT costs a few ms a point.
const std::string kGrid = "--grid Xc=0.3:0.5:0.1 --grid Ki=100:200:50";  // 3 × 3 points
const std::vector<std::pair<double, double>> kGridPoints = {{0.3, 100}, {0.3, 150}, {0.3, 200},
                                                            {0.4, 100}, {0.4, 150}, {0.4, 200},
                                                            {0.5, 100}, {0.5, 150}, {0.5, 200}};

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// Runs a sweep writing to `out`; expects success and nothing on stdout.
void sweep_to(const std::string& args, const std::filesystem::path& out) {
  const RunResult r = run_lyapkit("sweep " + args + " --out " + quoted(out));
  ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(CliSweep, GridRecordsAreTheDirectCommandsJsonForEachPoint) {
  TempDir dir;
  sweep_to(kGrid + " --what cct,ablm --approx ray --threads 2", dir.file("r.jsonl"));
  const auto records = read_records(dir.file("r.jsonl"));
  ASSERT_EQ(records.size(), kGridPoints.size());
  std::set<std::size_t> indices;
  for (const auto& r : records) {
    ASSERT_EQ(r["status"], "ok") << r.dump();
    const auto i = r["index"].get<std::size_t>();
    ASSERT_LT(i, kGridPoints.size());
    indices.insert(i);
    const auto [xc, ki] = kGridPoints[i];
    EXPECT_EQ(r["point"], (nlohmann::json{{"Xc", xc}, {"Ki", ki}}));
    EXPECT_EQ(r["point"].size(), 2u);  // exactly the swept keys
    const std::string sets = fmt::format("--set Xc={} --set Ki={} --json", xc, ki);
    EXPECT_EQ(without_timings(r["cct"]), without_timings(run_json("cct " + sets)));
    EXPECT_EQ(without_timings(r["ablm"]), without_timings(run_json("ablm --approx ray " + sets)));
    EXPECT_TRUE(std::isfinite(r["cct"]["cct"].get<double>()));
  }
  EXPECT_EQ(indices.size(), kGridPoints.size());  // each point once
}

TEST(CliSweep, CommandOptionsReachEveryChosenCommandThatHasThem) {
  TempDir dir;
  sweep_to("--grid Xc=0.36:0.36:0.1 --set Ki=120 --what cct,zubov --degree 6 --rf 3",
           dir.file("z.jsonl"));
  const auto records = read_records(dir.file("z.jsonl"));
  ASSERT_EQ(records.size(), 1u);
  const std::string sets = "--set Ki=120 --set Xc=0.36 --rf 3 --json";
  EXPECT_EQ(records[0]["zubov"]["degree"], 6);
  EXPECT_EQ(records[0]["cct"]["rf_ohm"], 3.0);
  EXPECT_EQ(without_timings(records[0]["zubov"]),
            without_timings(run_json("zubov --degree 6 " + sets)));
  EXPECT_EQ(without_timings(records[0]["cct"]), without_timings(run_json("cct " + sets)));
}

// certify per point (issue 11): the record is the command's own certificate JSON, and an
// uncertified point with --require-certified is still a record (its `certified` says so).
TEST(CliSweep, CertifyRecordsAreTheDirectCertificates) {
  TempDir dir;
  sweep_to(
      "--grid Xc=0.3:0.4:0.1 --what certify --method zubov --degree 8 --no-search "
      "--require-certified --threads 1",
      dir.file("c.jsonl"));
  const auto records = read_records(dir.file("c.jsonl"));
  ASSERT_EQ(records.size(), 2u);
  for (const auto& r : records) {
    ASSERT_EQ(r["status"], "ok") << r.dump();
    const double xc = r["point"]["Xc"].get<double>();
    const RunResult direct = run_lyapkit(
        fmt::format("certify --method zubov --degree 8 --no-search --set Xc={} --json", xc));
    ASSERT_EQ(direct.status, 0) << direct.err;
    EXPECT_EQ(without_timings(r["certify"]), without_timings(nlohmann::json::parse(direct.out)));
    EXPECT_TRUE(r["certify"]["certified"].get<bool>()) << "Xc " << xc;
    EXPECT_GT(r["certify"]["c_certified"].get<double>(), 0.0);
  }
}

TEST(CliSweep, APointThatFailsIsAnErrorRecordAndTheSweepGoesOn) {
  // Ic = 3 p.u. drives P_m above P_e at Table VI: no equilibrium (SPEC §1).
  const RunResult r = run_lyapkit("sweep --grid Ic=1:3:1 --threads 2 --progress");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("sweep: 3/3 points (100.0 %), 1 errors,"), std::string::npos) << r.err;
  std::vector<nlohmann::json> records;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) records.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(records.size(), 3u);
  std::sort(records.begin(), records.end(),
            [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  EXPECT_EQ(records[0]["status"], "ok");
  EXPECT_EQ(records[1]["status"], "ok");
  EXPECT_EQ(records[2]["status"], "error");
  EXPECT_EQ(records[2]["point"], (nlohmann::json{{"Ic", 3.0}}));
  EXPECT_NE(records[2]["error"].get<std::string>().find("no equilibrium"), std::string::npos);
  EXPECT_FALSE(records[2].contains("cct"));
}

TEST(CliSweep, PointsFileGivesItsRowsInOrder) {
  TempDir dir;
  write_text(dir.file("p.csv"), "Ki,Kp\n80,8\n120,12\n");
  const RunResult r = run_lyapkit("sweep --points " + quoted(dir.file("p.csv")) + " --threads 1");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  const auto a = nlohmann::json::parse(first), b = nlohmann::json::parse(second);
  EXPECT_EQ(a["point"], (nlohmann::json{{"Ki", 80.0}, {"Kp", 8.0}}));
  EXPECT_EQ(b["point"], (nlohmann::json{{"Ki", 120.0}, {"Kp", 12.0}}));
  EXPECT_EQ(without_timings(b["cct"]),
            without_timings(run_json("cct --set Ki=120 --set Kp=12 --json")));
}

TEST(CliSweep, BadInputIsOneLineNamingTheField) {
  TempDir dir;
  write_text(dir.file("full.jsonl"), "{}\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--grid Foo=1:2:1", "unknown parameter 'Foo'"},
      {"--grid Xc=0.1:0.2:0", "grid Xc: STEP must be > 0"},
      {"--grid Xc=0.3:0.2:0.1", "grid Xc: STOP 0.2 is below START 0.3"},
      {"--grid Xc=0:1:1e-7", "grid Xc: the grid has more than 1000000 points"},
      {"--grid Xc=0.3:0.4:0.1 --what cct,foo", "--what: unknown command 'foo'"},
      {"--grid Xc=0.3:0.4:0.1 --degree 12", "option --degree belongs to none of --what cct"},
      {"--grid Xc=0.3:0.4:0.1 --what zubov --degree x", "zubov options: --degree"},
      {"--grid Xc=0.3:0.4:0.1 --shard 2/2", "shard 2/2"},
      {"--grid Xc=0.3:0.4:0.1 --shard 1", "--shard: expected K/N"},
      {"--grid Xc=0.3:0.4:0.1 --resume", "--resume needs --out"},
      {"--grid Xc=0.3:0.4:0.1 --points p.csv", "--grid or --points, not both"},
      {"", "no points"},
      {"--grid Xc=0.3:0.4:0.1 --out " + quoted(dir.file("full.jsonl")), "already holds records"},
  };
  for (const auto& [args, fragment] : cases) {
    const RunResult r = run_lyapkit("sweep " + args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(line_count(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\n" << r.err;
  }
}

TEST(CliSweep, ThreeShardsThroughGnuParallelMergeToTheUnshardedSweep) {
  TempDir dir;
  sweep_to(kGrid + " --threads 1", dir.file("whole.jsonl"));
  const RunResult r = run_shell("bash '" LYAPKIT_SOURCE_DIR
                                "/scripts/sweep_parallel.sh' --shards 3 "
                                "--jobs 2 --lyapkit '" LYAPKIT_BIN "' --dir " +
                                quoted(dir.file("shards")) + " -- " + kGrid);
  ASSERT_EQ(r.status, 0) << r.err;
  for (int k = 0; k < 3; ++k) {  // shard K holds the points with index mod 3 = K
    const auto shard = read_records(dir.file("shards") / fmt::format("shard-{}.jsonl", k));
    EXPECT_EQ(shard.size(), 3u);
    for (const auto& rec : shard) EXPECT_EQ(rec["index"].get<int>() % 3, k);
  }
  const auto merged = read_records(dir.file("shards") / "merged.jsonl");
  expect_same_records(merged, read_records(dir.file("whole.jsonl")));
  for (const auto& rec : merged) expect_direct_cct(rec);
}

TEST(CliSweep, AKilledRunResumedLosesAndDoublesNoPoint) {
  TempDir dir;
  const std::string grid = "--grid Xc=0.2:0.6:0.02 --grid Ki=50:250:25";  // 21 × 9 points
  constexpr std::size_t kPoints = 189;
  sweep_to(grid + " --threads 1", dir.file("whole.jsonl"));
  // SIGKILL once 20 lines are written, then a half-written line as a kill mid-write leaves.
  const std::string out = quoted(dir.file("run.jsonl"));
  const RunResult killed = run_shell(
      "{ '" LYAPKIT_BIN "' sweep " + grid + " --threads 2 --out " + out + " & pid=$!; " +
      "until [ \"$(wc -l 2>/dev/null < " + out + " || echo 0)\" -ge 20 ] || ! kill -0 $pid; " +
      "do sleep 0.005; done; " +  // a sweep that died early ends the wait (and fails below)
      "kill -9 $pid; wait $pid; printf '{\"point\":{\"Xc\":0.2' >> " + out + "; echo $(wc -l < " +
      out + "); }");
  ASSERT_FALSE(killed.out.empty()) << killed.err;
  const std::size_t before = std::stoul(killed.out);
  EXPECT_GE(before, 20u) << killed.out << killed.err;
  EXPECT_LT(before, kPoints) << "the run ended before it was killed; the test needs a larger grid";
  sweep_to(grid + " --threads 2 --resume", dir.file("run.jsonl"));
  auto resumed = read_records(dir.file("run.jsonl"));  // every line parses: the cut one is gone
  ASSERT_EQ(resumed.size(), kPoints);
  std::sort(resumed.begin(), resumed.end(),
            [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  expect_same_records(resumed, read_records(dir.file("whole.jsonl")));
  // A second resume finds nothing to do.
  sweep_to(grid + " --resume", dir.file("run.jsonl"));
  EXPECT_EQ(read_records(dir.file("run.jsonl")).size(), kPoints);
}

// The lines of `path` (each without its newline).
std::vector<std::string> lines_of(const std::filesystem::path& path) {
  std::istringstream text(read_text(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(text, line);) lines.push_back(line);
  return lines;
}

// Issue 22, item 7: --resume completes only a file of the same sweep (its points, --shard and
// --what); anything else is refused with one line naming the file and the line, and the file
// is left as it was.
TEST(CliSweep, ResumeRefusesAFileOfAnotherSweepAndLeavesItUntouched) {
  TempDir dir;
  // One worker each, so that the records are in point order (with more, in order of completion).
  sweep_to("--grid Xc=0.3:0.4:0.1 --what zubov --degree 6 --uncertified --threads 1",
           dir.file("zubov.jsonl"));
  sweep_to("--grid Ki=100:300:100 --shard 0/2 --threads 1", dir.file("shard0.jsonl"));  // 0, 2
  const std::string zubov_line = lines_of(dir.file("zubov.jsonl")).at(0);
  const std::string ki_line = lines_of(dir.file("shard0.jsonl")).at(0);  // point 0, Ki = 100
  struct Case {
    std::string content, args, fragment;
  };
  const std::vector<Case> cases = {
      {"hello world\n", "--grid Xc=0.3:0.4:0.1", "line 1: not a sweep record"},
      {"hello world", "--grid Xc=0.3:0.4:0.1", "line 1: not a sweep record"},
      {ki_line + "\n{\"point\": 1}\n", "--grid Ki=100:300:100", "line 2: not a sweep record"},
      {read_text(dir.file("zubov.jsonl")), "--grid Xc=0.3:0.4:0.1 --what cct",
       "line 1: not a record of this sweep: it holds the results of zubov, not of --what cct"},
      {zubov_line + "\n", "--grid Xc=0.3:0.4:0.1 --what cct,zubov",
       "it holds the results of zubov, not of --what cct,zubov"},
      {R"({"point":{"Ki":100.0},"index":0,"status":"error","command":"zubov","error":"x"})"
       "\n",
       "--grid Ki=100:300:100", "line 1: not a record of this sweep: it is an error of \"zubov\""},
      {read_text(dir.file("shard0.jsonl")), "--grid Xc=0.3:0.5:0.1",
       "line 1: not a record of this sweep: its point {\"Ki\":100.0} is not this sweep's point 0, "
       "{\"Xc\":0.3}"},
      {read_text(dir.file("shard0.jsonl")), "--grid Ki=100:200:100",
       "line 2: not a record of this sweep: its index 2 is past this sweep's 2 points"},
      {read_text(dir.file("shard0.jsonl")), "--grid Ki=100:300:100 --shard 1/2",
       "line 1: not a record of this sweep: its index 0 is not in --shard 1/2"},
      {ki_line + "\n", "--grid Ki=100:300:50",  // point 0 is Ki = 100 here too, but ...
       ""},                                     // ... accepted: the same point at its index
  };
  for (const Case& c : cases) {
    const std::filesystem::path out = dir.file("resume.jsonl");
    write_text(out, c.content);
    const RunResult r =
        run_lyapkit("sweep " + c.args + " --threads 1 --resume --out " + quoted(out));
    if (c.fragment.empty()) {
      EXPECT_EQ(r.status, 0) << c.args << "\n" << r.err;
      EXPECT_EQ(lines_of(out).size(), 5u) << c.args;
      EXPECT_EQ(lines_of(out).at(0), ki_line) << c.args;
      continue;
    }
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_EQ(line_count(r.err), 1) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(read_text(out), c.content) << c.args;  // nothing refused is deleted
  }
}

TEST(CliSweep, ResumeDropsRepeatedRecordsAndKeepsOneWithoutItsNewline) {
  TempDir dir;
  sweep_to(kGrid + " --threads 1", dir.file("whole.jsonl"));
  const std::vector<std::string> whole = lines_of(dir.file("whole.jsonl"));
  // Lines 1-5, lines 2 and 3 again (as two sweeps on one file wrote them), then line 6 whose
  // newline is missing.
  std::string text;
  for (int k : {0, 1, 2, 3, 4, 1, 2}) text += whole[k] + "\n";
  text += whole[5];
  write_text(dir.file("run.jsonl"), text);
  const RunResult r = run_lyapkit("sweep " + kGrid + " --threads 2 --resume --out " +
                                  quoted(dir.file("run.jsonl")));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("dropped 2 record(s) of a point already there (the first at line 6)"),
            std::string::npos)
      << r.err;
  const std::vector<std::string> lines = lines_of(dir.file("run.jsonl"));
  ASSERT_EQ(lines.size(), whole.size());
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(lines[k], whole[k]) << "line " << k + 1;
  auto records = read_records(dir.file("run.jsonl"));
  std::sort(records.begin(), records.end(),
            [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  expect_same_records(records, read_records(dir.file("whole.jsonl")));
}

// A sweep locks --out: a second one on the same file, resuming or not, fails at once while
// the first runs on.
TEST(CliSweep, ASecondSweepOnTheSameOutFailsAtOnce) {
  TempDir dir;
  const std::string grid = "--grid Xc=0.2:0.6:0.002 --grid Ki=50:250:5";  // 8241 points, ~30 s
  const std::string out = quoted(dir.file("run.jsonl"));
  const std::string second = "'" LYAPKIT_BIN "' sweep " + grid + " --threads 1 --out " + out;
  const RunResult r = run_shell("{ " + second + " & pid=$!; " + "until [ -s " + out +
                                " ] || ! kill -0 $pid; do sleep 0.005; done; " + second +
                                " --resume; echo resume=$?; " + second + "; echo fresh=$?; " +
                                "kill -0 $pid && echo first running; kill -9 $pid; wait $pid; }");
  EXPECT_NE(r.out.find("resume=1\nfresh=1\nfirst running\n"), std::string::npos) << r.out << r.err;
  // Two lines, each naming the file and the lock (the shell adds its own "Killed" line).
  const std::string locked = "lyapkit: sweep: --out " + dir.file("run.jsonl").string() +
                             ": another sweep is writing it (the file is locked); wait for it to "
                             "end or give another --out\n";
  EXPECT_EQ(r.err.rfind(locked + locked, 0), 0u) << r.err;
  // Each point the first sweep wrote is there once.
  std::set<std::size_t> indices;
  for (const auto& rec : read_records(dir.file("run.jsonl")))
    EXPECT_TRUE(indices.insert(rec["index"].get<std::size_t>()).second) << rec["index"];
}

// A FIFO, a device or a folder as --points is refused before it is opened (opening a FIFO
// blocks until a writer comes); `timeout` turns a block into a failure, not a hung test.
TEST(CliSweep, PointsThatAreNotARegularFileAreRefusedWithoutBlocking) {
  TempDir dir;
  ASSERT_EQ(run_shell("mkfifo " + quoted(dir.file("fifo"))).status, 0);
  std::filesystem::create_directory(dir.file("folder"));
  for (const std::string& points :
       {dir.file("fifo").string(), std::string("/dev/zero"), dir.file("folder").string()}) {
    const RunResult r =
        run_shell("{ timeout 20 '" LYAPKIT_BIN "' sweep --points '" + points + "'; echo rc=$?; }");
    EXPECT_NE(r.out.find("rc=1"), std::string::npos) << points << ": " << r.out;
    EXPECT_EQ(r.err, "lyapkit: sweep: points " + points +
                         ": not a regular file (a FIFO, device or folder is refused)\n");
  }
}

TEST(CliSweep, MergeRefusesDuplicatesAndTruncatedShards) {
  TempDir dir;
  sweep_to("--grid Ki=100:200:100 --threads 1", dir.file("a.jsonl"));
  const RunResult twice =
      run_lyapkit("sweep-merge " + quoted(dir.file("a.jsonl")) + " " + quoted(dir.file("a.jsonl")));
  EXPECT_NE(twice.status, 0);
  EXPECT_NE(twice.err.find("is in"), std::string::npos) << twice.err;
  write_text(dir.file("cut.jsonl"), read_text(dir.file("a.jsonl")) + "{\"point\":");
  const RunResult cut = run_lyapkit("sweep-merge " + quoted(dir.file("cut.jsonl")));
  EXPECT_NE(cut.status, 0);
  EXPECT_NE(cut.err.find("truncated"), std::string::npos) << cut.err;
}

TEST(CliSweep, ReportSummarisesAndMapsTheRecords) {
  TempDir dir;
  sweep_to(kGrid + " --what cct,ablm --approx ray", dir.file("r.jsonl"));
  auto records = read_records(dir.file("r.jsonl"));
  std::sort(records.begin(), records.end(),  // point order: Xc ascending within each Ki
            [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& r : records) {
    lo = std::min(lo, r["cct"]["cct"].get<double>());
    hi = std::max(hi, r["cct"]["cct"].get<double>());
  }
  const RunResult r = run_lyapkit("sweep-report " + quoted(dir.file("r.jsonl")) +
                                  " --x Xc --y Ki --svg " + quoted(dir.file("map.svg")));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("9 points, 9 ok, 0 errors"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fmt::format("{:<14} {:>8} {:>12.5f} {:>12.5f}", "CCT (cct)", 9, lo, hi)),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("eCCT (ablm)"), std::string::npos) << r.out;
  // The map's row Ki = 150 holds the CCTs at Xc = 0.3, 0.4, 0.5.
  std::string row = fmt::format("{:>12g}", 150.0);
  for (const auto& rec : records)
    if (rec["point"]["Ki"] == 150.0)
      row += fmt::format(" {:>10.5f}", rec["cct"]["cct"].get<double>());
  EXPECT_NE(r.out.find(row + "\n"), std::string::npos) << row << "\n" << r.out;
  const std::string svg = read_text(dir.file("map.svg"));
  EXPECT_EQ(check_xml(svg).error, "");
  EXPECT_EQ(gnuplot_series(svg), 6u);  // 3 Ki lines in the CCT and in the eCCT panel
  const RunResult bad =
      run_lyapkit("sweep-report " + quoted(dir.file("r.jsonl")) + " --x Kp --y Ki");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.err.find("Kp is not a swept key"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace lyapkit::test

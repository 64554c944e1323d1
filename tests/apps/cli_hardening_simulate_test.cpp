// Hardening of `lyapkit simulate` (issue 9, part 6): every bad or extreme input ends within the
// bounded-run limits with one clear line naming the field, or with a right answer.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/apps/bounded_run.h"

namespace {

using namespace lyapkit::test;
using nlohmann::json;

// A short fault at the defaults: the reset does not fire and the converter stays on its SEP.
void stays_on_the_original_sep(const json& j) {
  EXPECT_TRUE(j["synchronized"].get<bool>()) << j["outcome"];
  EXPECT_EQ(j["settled_sep_k"], 0);
  EXPECT_FALSE(j["reset_fired"].get<bool>());
}

const std::vector<HardeningCase> kCases = {
    // Time step: bounded, the documented range is the real one, work budget up front.
    {"simulate --fault-duration 0.1 --dt 1e-300", "dt must be a finite number in [1e-06, 0.001] s"},
    {"simulate --fault-duration 0.1 --dt 0", "dt must be"},
    {"simulate --fault-duration 0.1 --dt -1e-4", "dt must be"},
    {"simulate --fault-duration 0.1 --dt inf", "--dt: expected a decimal number"},
    {"simulate --fault-duration 0.1 --dt nan", "--dt: expected a decimal number"},
    {"simulate --fault-duration 0.1 --dt 2e-3", "dt must be"},
    {"simulate --fault-duration 0.1 --dt 1e-3 --json", "", stays_on_the_original_sep},
    {"simulate --fault-duration 0.1 --dt 1e-3 --lvrt off --json", "", stays_on_the_original_sep},
    {"simulate --fault-duration 0.1 --dt 1e-6 --t-end 600", "exceeds the work budget"},
    {"simulate --fault-duration 0.1 --t-end inf", "--t-end: expected a decimal number"},
    {"simulate --fault-duration 0.1 --t-end 1e308", "t_end must be"},
    {"simulate --fault-duration 0.1 --t-end 0.4", "t_end must be at least settle.window"},
    {"simulate --fault-duration inf", "--fault-duration: expected a decimal number"},
    {"simulate --fault-duration nan", "--fault-duration: expected a decimal number"},
    {"simulate --fault-duration 1e308", "fault_duration must be"},
    // Every number follows the one grammar (lib/number_text.h), naming the option.
    {"simulate --fault-duration ' 0.2'", "--fault-duration: expected a decimal number"},
    {"simulate --fault-duration '0.2 '", "--fault-duration: expected a decimal number"},
    {"simulate --fault-duration 0x1", "--fault-duration: expected a decimal number"},
    {"simulate --fault-duration ''", "--fault-duration: expected a decimal number"},
    {"simulate --fault-duration 0.1 --phi 1,,0.05", "--phi: empty item in '1,,0.05'"},
    {"simulate --fault-duration 0.1 --phi 1,0,", "--phi: empty item"},
    {"simulate --fault-duration 0.1 --phi 1,0,inf", "--phi: expected a decimal number"},
    {"simulate --fault-duration 0.1 --phi 1,0", "simulate: --phi takes three numbers q0,q1,q2"},
    {"simulate --fault-duration 0.1 --degree 0x10", "--degree: expected an integer"},
    {"simulate --fault-duration 0.1 --rays ' 720'", "--rays: expected an integer"},
    {"simulate --fault-duration 0.1 --fault-start inf", "--fault-start: expected a decimal number"},
    {"simulate --fault-duration 0.1 --fault-start -1", "fault_start must be"},
    // Non-finite and out-of-range LVRT, limiter and reset values name their field.
    {"simulate --fault-duration 0.1 --lvrt-k inf", "--lvrt-k: expected a decimal number"},
    {"simulate --fault-duration 0.1 --lvrt-k nan", "--lvrt-k: expected a decimal number"},
    {"simulate --fault-duration 0.1 --lvrt-k -1", "lvrt.k_q must be"},
    {"simulate --fault-duration 0.1 --lvrt off --lvrt-k -1", "lvrt.k_q must be"},
    {"simulate --fault-duration 0.1 --lvrt-imax inf", "--lvrt-imax: expected a decimal number"},
    {"simulate --fault-duration 0.1 --lvrt-imax 0", "lvrt.i_max must be"},
    {"simulate --fault-duration 0.1 --lvrt-ramp inf", "--lvrt-ramp: expected a decimal number"},
    {"simulate --fault-duration 0.1 --lvrt-ramp 0", "lvrt.id_ramp must be"},
    {"simulate --fault-duration 0.1 --lvrt-threshold inf",
     "--lvrt-threshold: expected a decimal number"},
    {"simulate --fault-duration 0.1 --lvrt-threshold nan",
     "--lvrt-threshold: expected a decimal number"},
    {"simulate --fault-duration 0.1 --lvrt-threshold 0", "lvrt.u_threshold must be"},
    {"simulate --fault-duration 0.1 --f-max inf", "--f-max: expected a decimal number"},
    {"simulate --fault-duration 0.1 --f-max nan", "--f-max: expected a decimal number"},
    {"simulate --fault-duration 0.1 --f-max 50", "limiter.f_max_hz must be"},
    {"simulate --fault-duration 0.1 --f-min -inf", "--f-min: expected a decimal number"},
    {"simulate --fault-duration 0.1 --f-min nan", "--f-min: expected a decimal number"},
    {"simulate --fault-duration 0.1 --f-min 50", "limiter.f_min_hz must be"},
    {"simulate --fault-duration 0.1 --lvrt off --f-max 50", "limiter.f_max_hz must be"},
    {"simulate --fault-duration 0.1 --omega-reset inf", "--omega-reset: expected a decimal number"},
    {"simulate --fault-duration 0.1 --omega-reset nan", "--omega-reset: expected a decimal number"},
    {"simulate --fault-duration 0.1 --omega-reset -100", "reset.omega_cr must be"},
    {"simulate --fault-duration 0.1 --limiter off --omega-reset -1000", "reset.omega_cr must be"},
    {"simulate --fault-duration 0.1 --limiter maybe", "--limiter must be on or off"},
    // The trace file: refused targets are one line, nothing on stdout.
    {"simulate --fault-duration 0.1 --trace /dev/full --json", "simulate --trace: cannot write"},
    {"simulate --fault-duration 0.1 --trace /tmp --json", "simulate --trace: /tmp is a folder"},
    {"simulate --fault-duration 0.1 --trace /dev/stdout --json", "--trace must not be stdout"},
};

TEST(CliHardeningSimulate, EveryCaseEndsWithOneClearLineOrARightAnswer) {
  for (const HardeningCase& c : kCases) check_hardening_case(c);
}

TEST(CliHardeningSimulate, AFailedTraceWriteKeepsTheOldFile) {
  // A full disk, as the process sees it: a 16 KiB file-size limit (SIGXFSZ ignored, so the
  // write fails with EFBIG). The trace is written to a temporary file and renamed into place
  // (lib/atomic_file.h), so the old file survives whole and no partial file is left.
  namespace fs = std::filesystem;
  const TempDir dir;
  const fs::path csv = dir.file("trace.csv");
  write_text(csv, "old\n");
  const RunResult r = run_shell("trap '' XFSZ; ulimit -f 16; exec '" LYAPKIT_BIN
                                "' simulate --fault-duration 0.1 --json --trace '" +
                                csv.string() + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("simulate --trace: cannot write"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(csv), "old\n");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.file(""))) files += entry.is_regular_file();
  EXPECT_EQ(files, 1) << "a temporary file was left behind";

  // Without the limit the same run replaces the file whole.
  check_hardening_case({"simulate --fault-duration 0.1 --trace '" + csv.string() + "' --json", ""});
  const std::string text = read_text(csv);
  EXPECT_EQ(text.rfind("t,U_c,delta,omega,f_hz,reset,lvrt,fault,i_d,i_q\n", 0), 0u);
  EXPECT_GT(text.size(), 16u * 1024u);
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace

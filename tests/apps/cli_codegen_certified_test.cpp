// `codegen --certify` (issue 11): NAME_is_inside_certified of the generated C99 header agrees
// with the library's certified region, V ≤ c_certified inside B (solvers/certify.h), on 10^5
// random states, and is the header's default NAME_is_inside (the segment test stays as
// NAME_is_inside_segment, deciding as LyapunovRegion::contains); the header compiles strictly and
// its banner carries the proof's summary.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "lib/lyapunov_region.h"
#include "lib/model.h"
#include "solvers/certify.h"
#include "solvers/zubov_lyapunov.h"
#include "tests/apps/cli_runner.h"

namespace lyapkit::test {
namespace {

constexpr int kStates = 100000;  // issue 11 acceptance

// A 64-bit LCG, the same in the test and in the generated program.
constexpr const char* kLcg =
    "static unsigned long long s = 12345u;\n"
    "static double next(void) { s = s * 6364136223846793005ull + 1442695040888963407ull;\n"
    "  return (double)(s >> 11) / 9007199254740992.0; }\n";

double next(uint64_t& s) {
  s = s * 6364136223846793005ull + 1442695040888963407ull;
  return static_cast<double>(s >> 11) / 9007199254740992.0;
}

TEST(CliCodegenCertified, IsInsideCertifiedAgreesWithTheLibraryOnRandomStates) {
  const TempDir dir;
  const std::string header = dir.file("lkc.h").string();
  const RunResult r = run_lyapkit(
      "codegen --method zubov --degree 16 --phi 1,0,0.05 --certify "
      "--lang c --name lkc --json --out '" +
      header + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::string text = read_text(header);
  for (const char* key :
       {"certified level", "certificate", "cells of", "boxes, depth", "Arb balls",
        "lkc_is_inside_certified", "lkc_certified_level", "lkc_is_inside_segment"})
    EXPECT_NE(text.find(key), std::string::npos) << key;

  // The library's region, built the same way as the command does.
  const GflModel model{Params{}};
  const ZubovLyapunov z = build_zubov_lyapunov(model, ZubovLyapunovOptions{}, "test");
  CertifyOptions o;
  o.estimate_cct = false;
  const CertifyResult cert = certify(model, z.zu.V, *z.level.c, o);
  ASSERT_TRUE(cert.c_certified);
  EXPECT_DOUBLE_EQ(j.at("certified_level").get<double>(), *cert.c_certified);
  const double c = *cert.c_certified, sep = model.sep_delta();

  const std::string program = dir.file("main.c").string(), exe = dir.file("main").string();
  write_text(program, std::string("#include <stdio.h>\n#include \"") + header + "\"\n" + kLcg +
                          "int main(void) { int k; for (k = 0; k < " + std::to_string(kStates) +
                          "; ++k) { const double d = " + std::to_string(sep) +
                          " + 7.0*next() - 3.5; const double w = 80.0*next() - 40.0;\n"
                          "  putchar(lkc_is_inside_certified(d, w) ? '1' : '0');\n"
                          "  putchar(lkc_is_inside(d, w) ? '1' : '0');\n"
                          "  putchar(lkc_is_inside_segment(d, w) ? '1' : '0'); }\n"
                          "  return 0; }\n");
  const RunResult cc = run_shell("gcc -std=c99 -O2 -Wall -Wextra -Werror -pedantic -o '" + exe +
                                 "' '" + program + "' -lm");
  ASSERT_EQ(cc.status, 0) << cc.err;
  const RunResult run = run_shell("'" + exe + "'");
  ASSERT_EQ(run.status, 0);
  ASSERT_EQ(run.out.size(), static_cast<size_t>(3 * kStates));
  const LyapunovRegion segment{z.zu.V, *z.level.c, model.sep_delta(), true};

  uint64_t s = 12345u;
  int inside = 0, disagree = 0, not_default = 0, segment_disagree = 0;
  for (int k = 0; k < kStates; ++k) {
    const double d = std::stod(std::to_string(sep)) + 7.0 * next(s) - 3.5;
    const double w = 80.0 * next(s) - 40.0;
    double x1 = d - sep;  // wrapped to (−π, π], as the header does
    if (x1 > kPi || x1 <= -kPi) x1 -= 2 * kPi * std::ceil((x1 - kPi) / (2 * kPi));
    const bool want = cert.best.cells.contains(x1, w) && z.zu.V.value(x1, w) <= c;
    inside += want;
    // A state within rounding of V = c may fall either way.
    const char* got = run.out.c_str() + 3 * static_cast<size_t>(k);
    if (want != (got[0] == '1') && std::abs(z.zu.V.value(x1, w) - c) > 1e-9) ++disagree;
    if (got[1] != got[0]) ++not_default;
    if ((got[2] == '1') != segment.contains(d, w)) ++segment_disagree;
  }
  EXPECT_EQ(disagree, 0);
  EXPECT_EQ(not_default, 0);
  EXPECT_EQ(segment_disagree, 0);
  EXPECT_GT(inside, kStates / 100);  // the sample reaches into the region
}

}  // namespace
}  // namespace lyapkit::test

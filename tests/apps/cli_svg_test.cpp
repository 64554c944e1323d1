// `--svg FILE` of sd, zubov and simulate (apps/cli/figures.h): well-formed SVG whose series and
// labels are the ones the same run's --json reports.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "tests/apps/cli_runner.h"
#include "tests/svg_check.h"

namespace lyapkit::test {
namespace {

void expect_svg(const std::string& figure) {
  const XmlCheck xml = check_xml(figure);
  EXPECT_EQ(xml.error, "");
  EXPECT_EQ(xml.root, "svg");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Branches of the JSON boundary with a point inside the JSON box: the ones the figure draws.
size_t branches_in_box(const nlohmann::json& sd) {
  const auto& box = sd["box"];
  size_t n = 0;
  for (const auto& line : sd["boundary"])
    for (const auto& x : line)
      if (x[0] >= box["delta"][0] && x[0] <= box["delta"][1] && x[1] >= box["omega"][0] &&
          x[1] <= box["omega"][1]) {
        ++n;
        break;
      }
  return n;
}

TEST(CliSvg, SdDrawsEveryBoundaryBranchAndOmegaCr) {
  const TempDir dir;
  const std::string svg = dir.file("sd.svg").string();
  const nlohmann::json j = run_json("sd --set Xc=0.24 --svg '" + svg + "' --json");
  const std::string figure = read_text(svg);
  expect_svg(figure);
  ASSERT_TRUE(j["omega_cr_practical"].is_number());  // SPEC §2: ω_cr exists at X_c = 0.24
  EXPECT_EQ(gnuplot_series(figure), branches_in_box(j) + 1);
  EXPECT_TRUE(contains(figure, fmt::format("ω_cr = {:.3f} rad/s",
                                           j["omega_cr_practical"].get<double>())));
  for (const char* label : {"δ (rad)", "ω (rad/s)", "X_c = 0.24"})
    EXPECT_TRUE(contains(figure, label)) << label;
}

TEST(CliSvg, ZubovDrawsItsRegionOverTheExactDomain) {
  const TempDir dir;
  const std::string svg = dir.file("zubov.svg").string();
  const nlohmann::json j = run_json("zubov --degree 10 --svg '" + svg + "' --json");
  const nlohmann::json sd = run_json("sd --json");
  const std::string figure = read_text(svg);
  expect_svg(figure);
  EXPECT_EQ(gnuplot_series(figure), branches_in_box(sd) + 1);  // the boundary and {V = c}
  EXPECT_TRUE(contains(figure, fmt::format("Zubov V^(10) &lt; c = {:.4f}", j["c"].get<double>())))
      << "the region's legend names the level of the same run";
}

TEST(CliSvg, SimulateDrawsDeltaOmegaAndVoltage) {
  const TempDir dir;
  const std::string svg = dir.file("sim.svg").string();
  const nlohmann::json j =
      run_json("simulate --fault-duration 0.27 --reset omega --degree 8 --svg '" + svg + "' --json");
  const std::string figure = read_text(svg);
  expect_svg(figure);
  EXPECT_EQ(gnuplot_series(figure), 3u);  // one series per panel
  for (const char* label : {"δ (rad)", "ω (rad/s)", "U_c (p.u.)", "t (s)", "reset omega"})
    EXPECT_TRUE(contains(figure, label)) << label;
  EXPECT_TRUE(contains(figure, j["outcome"].get<std::string>()));
}

TEST(CliSvg, BadSvgPathIsOneClearLine) {
  const RunResult r = run_lyapkit("sd --svg /nonexistent/dir/sd.svg --json");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(line_count(r.err), 1);
  EXPECT_TRUE(contains(r.err, "--svg")) << r.err;
}

}  // namespace
}  // namespace lyapkit::test

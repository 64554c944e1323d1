// `lyapkit network`: the acceptance of issue 14 through the command line, its outputs (JSON,
// table, trace CSV, SVG) and one clear line for bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/apps/bounded_run.h"
#include "tests/apps/cli_runner.h"
#include "tests/svg_check.h"

namespace lyapkit::test {
namespace {

TEST(CliNetwork, ResetOutcomesMatchThePaper) {
  const nlohmann::json none = run_json("network --reset none --json");
  const nlohmann::json omega = run_json("network --reset omega --json");
  const nlohmann::json both = run_json("network --reset omega-delta --json");
  EXPECT_EQ(none["synchronized"], false);
  EXPECT_EQ(omega["synchronized"], true);
  EXPECT_EQ(both["synchronized"], true);
  EXPECT_LT(both["max_voltage_deviation"].get<double>(),
            omega["max_voltage_deviation"].get<double>());
  EXPECT_TRUE(none["reset_time"].is_null());
  EXPECT_NEAR(omega["reset_time"].get<double>(), 0.32, 1e-9);
  for (const char* key : {"final_delta", "max_power_deviation", "load_flow", "trace_csv"})
    EXPECT_TRUE(both.contains(key)) << key;
  EXPECT_EQ(both["extra_impedance"], "series-converter-base");
  EXPECT_EQ(both["lvrt_rule"]["k_q"], 1.0);  // every outcome is reported with its LVRT rule
  // Buses 1..9 and the series node 12.
  EXPECT_EQ(both["load_flow"]["buses"].size(), 10u);
}

TEST(CliNetwork, WritesTraceAndFigure) {
  const TempDir dir;
  const std::string csv = dir.file("trace.csv").string(), svg = dir.file("fig13.svg").string();
  const nlohmann::json j =
      run_json("network --reset omega-delta --trace '" + csv + "' --svg '" + svg + "' --json");
  EXPECT_EQ(j["trace_csv"], csv);
  const std::string trace = read_text(csv);
  EXPECT_EQ(trace.rfind("t,U,P,Q,delta,omega,f_hz,", 0), 0u);
  EXPECT_GT(line_count(trace), 5000);  // 5 s at 1 ms
  const std::string figure = read_text(svg);
  const XmlCheck xml = check_xml(figure);
  EXPECT_EQ(xml.error, "");
  EXPECT_EQ(xml.root, "svg");
  EXPECT_EQ(gnuplot_series(figure), 12u);  // 4 panels x 3 reset controls
  for (const char* label : {"δ_c (rad)", "ω_c (rad/s)", "U (p.u.)", "P (p.u.)", "t (s)",
                            "reset none", "reset omega", "reset omega-delta"})
    EXPECT_NE(figure.find(label), std::string::npos) << label;
}

TEST(CliNetwork, FigureWithoutGnuplotIsOneClearLine) {
  const TempDir dir;
  const std::string svg = dir.file("fig13.svg").string();
  const RunResult r =
      run_shell("env PATH=/nonexistent '" LYAPKIT_BIN "' network --svg '" + svg + "' --json");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "lyapkit: network figure: gnuplot is not installed (no gnuplot on PATH; Debian package "
            "gnuplot-nox)\n");
  EXPECT_FALSE(std::filesystem::exists(svg));
}

TEST(CliNetwork, TablePrintsUnits) {
  const RunResult r = run_lyapkit("network --reset omega");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* text : {"synchronised  yes", "p.u.", "rad", "Mvar", "ohm", "p.u./s"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
}

TEST(CliNetwork, BadInputIsOneClearLine) {
  const TempDir dir;
  const std::string bad = dir.file("bad.m").string();
  write_text(bad,
             "mpc.baseMVA = 100;\nmpc.bus = [\n 1 3 0 0 0 0 1 1 0 230 1 1.1 0.9;\n"
             " 2 1 x 0 0 0 1 1 0 230 1 1.1 0.9;\n];\n");
  const std::vector<HardeningCase> cases = {
      {"network --case '" + bad + "'", "bad.m line 4: mpc.bus row 2 column 3 (PD)"},
      {"network --case /nonexistent/case.m", "cannot read case file '/nonexistent/case.m'"},
      {"network --converter-bus 42", "converter bus 42 is not a bus of"},
      {"network --fault-bus 10", "fault bus 10 is the internal EMF node of the generator at bus 1"},
      {"network --fault-bus 77", "fault bus 77 is not a bus of"},
      {"network --extra-impedance series", "load flow did not converge"},
      {"network --extra-impedance diagonal", "got 'diagonal'"},
      {"network --reset sideways",
       "network: reset must be none, omega or omega-delta, got 'sideways'"},
      {"network --t-end nan", "--t-end: expected a decimal number"},
      {"network --t-end 0.1", "t_end must be after the reset instant 0.32 s"},
      // Every number follows the one grammar (lib/number_text.h), naming the option.
      {"network --fault-duration 0x1", "--fault-duration: expected a decimal number"},
      {"network --rf ' 1'", "--rf: expected a decimal number"},
      {"network --dt '1e-3 '", "--dt: expected a decimal number"},
      {"network --omega-reset inf", "--omega-reset: expected a decimal number"},
      {"network --fault-bus 0x7", "--fault-bus: expected an integer"},
      {"network --converter-bus 2.0", "--converter-bus: expected an integer"},
      {"network --degree nan", "--degree: expected an integer"},
      {"network --phi 1,,0.05", "--phi: empty item in '1,,0.05'"},
      {"network --phi 1,0", "network: --phi takes three numbers q0,q1,q2"},
      {"network --trigger sometimes", "trigger must be delay or lyapunov"},
      {"network --lvrt maybe", "--lvrt must be on or off"},
      {"network --fault-duration 0", "fault.duration must be in (0, 10] s"},
      {"network --rf -1", "fault.rf_ohm must be > 0 ohm"},
      {"network --lvrt-imax 0", "converter.lvrt.i_max must be > 0 p.u."},
      {"network --trace /nonexistent/dir/t.csv", "--trace: cannot write"},
      {"network --extra-impedance parallel --json", "",
       [](const nlohmann::json& j) { EXPECT_EQ(j["synchronized"], true); }},
  };
  for (const HardeningCase& c : cases) check_hardening_case(c);
}

}  // namespace
}  // namespace lyapkit::test

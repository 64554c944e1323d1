// `zubov --model` and `codegen --model` (SPEC §8) as separate processes: a 2-state model is
// certified by default, with the certificate of `certify --model`; the 3-state PLL with a
// low-pass filter gives a sampled level (--uncertified); its sampled header compiles strictly and
// agrees with the library's V, ∇V and segment test on random states; README's own-model workflow
// runs from a temporary folder and its compiled (certified) header decides like the library.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lib/lyapunov_region.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/emit/evaluator_codegen.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "tests/apps/cli_runner.h"
#include "tests/kick_model.h"

namespace lyapkit {
namespace {

using namespace lyapkit::test;

const std::string kLpf = LYAPKIT_SOURCE_DIR "/models/gfl_pll_lpf.toml";

// What the compiled header printed for one state.
struct Evaluated {
  int inside;
  double v;
  std::vector<double> g;
};

// Compiles a driver of header `name`.h in `dir` with g++ -std=c++17 strictly, runs it on
// `states` and returns what it printed (the decision NAME + `decision`); n = 2 uses the
// 2-argument functions.
std::vector<Evaluated> compile_and_run(const TempDir& dir, const std::string& name, int n,
                                       const std::vector<Eigen::VectorXd>& states,
                                       const std::string& decision = "_is_inside") {
  std::string args, array;
  for (int i = 0; i < n; ++i) args += (i ? ", x[" : "x[") + std::to_string(i) + "]";
  const std::string call = n == 2 ? "(" + args + ")" : "(x)";
  const std::string gradient = n == 2 ? "(" + args + ", g)" : "(x, g)";
  const std::string driver = "#include <cstdio>\n#include \"" + name +
                             ".h\"\n"
                             "namespace lyapkit::generated {}  // a C99 header has no namespace\n"
                             "using namespace lyapkit::generated;\n"
                             "int main(int argc, char** argv) {\n"
                             "  double x[" +
                             std::to_string(n) + "], g[" + std::to_string(n) +
                             "];\n"
                             "  std::FILE* in = std::fopen(argv[argc - 1], \"r\");\n"
                             "  if (!in) return 3;\n"
                             "  for (;;) {\n"
                             "    for (int i = 0; i < " +
                             std::to_string(n) +
                             "; ++i) if (std::fscanf(in, \"%lf\", &x[i]) != 1) return 0;\n"
                             "    " +
                             name + "_gradient" + gradient +
                             ";\n"
                             "    std::printf(\"%d %.17g\", (int)" +
                             name + decision + call + ", " + name + "_value" + call +
                             ");\n"
                             "    for (int i = 0; i < " +
                             std::to_string(n) +
                             "; ++i) std::printf(\" %.17g\", g[i]);\n"
                             "    std::printf(\"\\n\");\n"
                             "  }\n"
                             "}\n";
  write_text(dir.file("driver.cpp"), driver);
  const RunResult cc = run_shell("g++ -std=c++17 -Werror -Wall -Wextra -pedantic -O2 -I'" +
                                 dir.file("").string() + "' '" + dir.file("driver.cpp").string() +
                                 "' -o '" + dir.file("driver").string() + "'");
  EXPECT_EQ(cc.status, 0) << cc.err;
  EXPECT_EQ(cc.err, "");
  std::ostringstream input;
  input.precision(17);
  for (const auto& x : states) {
    for (int i = 0; i < n; ++i) input << x[i] << ' ';
    input << '\n';
  }
  write_text(dir.file("states.txt"), input.str());
  const RunResult run =
      run_shell("'" + dir.file("driver").string() + "' '" + dir.file("states.txt").string() + "'");
  EXPECT_EQ(run.status, 0) << run.err;
  std::vector<Evaluated> got;
  std::istringstream out(run.out);
  for (Evaluated e{0, 0, std::vector<double>(static_cast<size_t>(n))}; out >> e.inside >> e.v;) {
    for (auto& g : e.g) out >> g;
    got.push_back(e);
  }
  EXPECT_EQ(got.size(), states.size());
  return got;
}

// The library's V for a model file and its header spec (the CLI's default options), with the
// certified region when `certified` (as codegen writes it without --uncertified).
EvaluatorSpec library_spec(const std::string& path, int degree, bool certified) {
  const ModelFile model = ModelFile::load(path);
  ZubovLyapunovOptions options;
  options.degree = degree;
  EvaluatorSpec spec =
      zubov_evaluator_spec(model, build_zubov_lyapunov(model.scenario(), options, "test"), options);
  if (certified) certify_evaluator(model, spec);
  return spec;
}

// Σ_α |c_α y^α| of ∂V/∂y_i (i = −1: V itself): the scale of the rounding errors.
double abs_sum(const Polynomial& V, const Eigen::VectorXd& y, int i) {
  double s = 0;
  for (const auto& t : V.terms()) {
    double f = std::abs(t.value);
    MultiIndex a = t.alpha;
    if (i >= 0) {
      if (a[static_cast<size_t>(i)] == 0) continue;
      f *= a[static_cast<size_t>(i)]--;
    }
    for (size_t k = 0; k < a.size(); ++k)
      f *= std::pow(std::abs(y[static_cast<Eigen::Index>(k)]), a[k]);
    s += f;
  }
  return s;
}

// Random states around the SEP, `half` the half-widths of the box.
std::vector<Eigen::VectorXd> random_states(const Eigen::VectorXd& sep, const Eigen::VectorXd& half,
                                           int count) {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::VectorXd> states;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd x = sep;
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += half[i] * u(rng);
    states.push_back(x);
  }
  return states;
}

// The header agrees with the library: value and gradient to 1e-12 Σ|terms| (double rounding
// over at most a few hundred operations), and the same is_inside decision.
void expect_header_agrees(const EvaluatorSpec& spec, const std::vector<Evaluated>& got,
                          const std::vector<Eigen::VectorXd>& states, int* inside_count) {
  constexpr double kRounding = 1e-12;
  std::vector<std::optional<double>> periods;
  for (const auto& s : spec.states) periods.push_back(s.period);
  for (size_t k = 0; k < got.size() && k < states.size(); ++k) {
    const Eigen::VectorXd y = shifted_state(states[k], spec.equilibrium, periods);
    const auto [v, g] = spec.V.value_and_gradient(y);
    EXPECT_NEAR(got[k].v, v, kRounding * abs_sum(spec.V, y, -1)) << "state " << k;
    for (int i = 0; i < g.size(); ++i)
      EXPECT_NEAR(got[k].g[static_cast<size_t>(i)], g[i], kRounding * abs_sum(spec.V, y, i))
          << "state " << k << ", component " << i;
    const bool want = evaluator_is_inside(spec, CodegenPrecision::kDouble, states[k]);
    EXPECT_EQ(got[k].inside, want ? 1 : 0) << "state " << k;
    *inside_count += want;
  }
}

// --uncertified: the sampled figures of the 3-state model (M = 10 does not certify: README), its
// reference sample and its level.
TEST(CliZubovModel, ThreeStatePllWithFilterGivesASampledLevel) {
  const nlohmann::json j =
      run_json("zubov --model '" + kLpf + "' --degree 10 --uncertified --json");
  EXPECT_EQ(j.at("model"), "gfl_pll_lpf");
  EXPECT_EQ(j.at("states").size(), 3u);
  EXPECT_EQ(j.at("phi"), (std::vector<double>{1, 0, 0, 0.05, 0, 0.05}));  // the default
  // Not proved, the sampled figures alone: CliZubovUncertified (cli_zubov_test.cpp).
  const nlohmann::json& sampled = j.at("sampled");
  ASSERT_TRUE(sampled.at("c").is_number()) << j.dump();
  EXPECT_TRUE(sampled.at("check_passed").get<bool>()) << sampled.at("level_message");
  // Coverage: a share of the settled points of the simulated reference sample.
  ASSERT_TRUE(sampled.at("coverage").is_number()) << sampled.at("coverage_note");
  EXPECT_GT(sampled.at("coverage").get<double>(), 0.0);
  EXPECT_LE(sampled.at("coverage").get<double>(), 1.0);
  EXPECT_GT(j.at("reference").at("settled").get<int>(), 0);
  EXPECT_NE(j.at("reference").at("method").get<std::string>().find("simulation"),
            std::string::npos);
  // c is the library's level for the same V (the same computation, deterministic).
  const EvaluatorSpec spec = library_spec(kLpf, 10, false);
  EXPECT_NEAR(sampled.at("c").get<double>(), spec.level, 1e-12 * spec.level);
}

// By default a model of up to 3 states is proved: the certificate is `certify --model`'s for the
// same V^(M), its level is the decision's c, and a 4-state model says it is not proved.
TEST(CliZubovModel, ZubovOnAModelFileIsCertifiedByDefault) {
  const nlohmann::json z = run_json("zubov --model smib --degree 8 --json");
  const nlohmann::json c = run_json("certify --model smib --degree 8 --json");
  EXPECT_EQ(z.at("decision"), "certified");
  ASSERT_TRUE(z.at("certify").is_object());
  ASSERT_TRUE(z.at("certified").get<bool>()) << z.at("certificate_message");
  EXPECT_EQ(z.at("c").get<double>(), c.at("c_certified").get<double>());
  EXPECT_EQ(z.at("certify").at("boxes").get<long>(), c.at("boxes").get<long>());
  EXPECT_LE(z.at("c").get<double>(), z.at("sampled").at("c").get<double>());
  // At the certified level: eCCT below the real CCT (a [fault] stage), and not above the
  // sampled level's eCCT (a smaller region is left earlier).
  ASSERT_TRUE(z.at("ecct").is_number()) << z.at("ecct_message");
  EXPECT_LE(z.at("ecct").get<double>(), z.at("cct").get<double>());
  EXPECT_LE(z.at("ecct").get<double>(), z.at("sampled").at("ecct").get<double>());
  EXPECT_TRUE(z.at("conservative").get<bool>());
  const nlohmann::json four = run_json("zubov --model smib_one_axis --degree 4 --json");
  EXPECT_FALSE(four.at("certified").get<bool>());
  EXPECT_TRUE(four.at("c").is_null());
  EXPECT_NE(four.at("certificate_message").get<std::string>().find("4 states"), std::string::npos)
      << four.at("certificate_message");
}

// A clearing jump into a far valley of V below c (tests/kick_model.h, W = 20 rad/s): the state
// after clearing is outside the region at once, and the real system loses synchronism for every
// fault duration (real CCT 0, by simulation). zubov says eCCT 0 at both levels, not "V stays
// below c".
TEST(CliZubovModel, AClearingJumpOutOfTheRegionHasEcctZero) {
  const TempDir dir;
  write_text(dir.file("kick.toml"), kKickModel);
  const nlohmann::json z =
      run_json("zubov --model '" + dir.file("kick.toml").string() + "' --set W=20 --json");
  ASSERT_TRUE(z.at("certified").get<bool>()) << z.at("certificate_message");
  ASSERT_TRUE(z.at("cct").is_number());
  EXPECT_EQ(z.at("cct").get<double>(), 0.0);
  for (const nlohmann::json& at : {z, z.at("sampled")}) {
    ASSERT_TRUE(at.at("ecct").is_number()) << at.at("ecct_message");
    EXPECT_EQ(at.at("ecct").get<double>(), 0.0);
    EXPECT_EQ(at.at("ecct_message").get<std::string>().find("stays"), std::string::npos)
        << at.at("ecct_message");
  }
  EXPECT_TRUE(z.at("conservative").get<bool>());
}

TEST(CliZubovModel, TwoStateCoverageIsTheRegionsShareOfTheTracedDomain) {
  const nlohmann::json j = run_json("zubov --model smib --degree 8 --double --uncertified --json");
  const nlohmann::json& sampled = j.at("sampled");
  ASSERT_TRUE(sampled.at("check_passed").get<bool>()) << sampled.at("level_message");
  const nlohmann::json& ref = j.at("reference");
  EXPECT_NE(ref.at("method").get<std::string>().find("trajectory reversing"), std::string::npos);
  // The exact domain is sd's (the same default box).
  const nlohmann::json sd = run_json("sd --model smib --json");
  EXPECT_NEAR(ref.at("area").get<double>(), sd.at("area").get<double>(),
              1e-12 * sd.at("area").get<double>());
  ASSERT_TRUE(sampled.at("coverage").is_number()) << sampled.at("coverage_note");
  const double region = ref.at("region_area").get<double>();
  EXPECT_NEAR(sampled.at("coverage").get<double>(), region / ref.at("area").get<double>(), 1e-12);
  // The region's area by the test's own count: grid cells whose centre x has V(s·x) < c at 512
  // points s of the segment from the SEP (V from the printed coefficients, in x − SEP, collapsed
  // to a polynomial in s on each segment).
  const double c = sampled.at("c").get<double>();
  std::vector<std::array<double, 3>> terms;  // i, j, value
  int degree = 0;
  for (const nlohmann::json& t : j.at("coefficients")) {
    terms.push_back({t[0][0].get<double>(), t[0][1].get<double>(), t[1].get<double>()});
    degree = std::max(degree, t[0][0].get<int>() + t[0][1].get<int>());
  }
  constexpr int kCells = 200, kSamples = 512;
  constexpr double kHalf1 = 4.0, kHalf2 = 25.0;  // rad, rad/s: beyond the region (checked)
  const double h1 = 2 * kHalf1 / kCells, h2 = 2 * kHalf2 / kCells;
  int inside = 0;
  bool on_edge = false;
  std::vector<double> by_degree(static_cast<size_t>(degree) + 1);
  for (int a = 0; a < kCells; ++a)
    for (int b = 0; b < kCells; ++b) {
      const double x1 = -kHalf1 + (a + 0.5) * h1, x2 = -kHalf2 + (b + 0.5) * h2;
      std::fill(by_degree.begin(), by_degree.end(), 0.0);
      for (const auto& [i, k, v] : terms)
        by_degree[static_cast<size_t>(i + k)] += v * std::pow(x1, i) * std::pow(x2, k);
      bool in = true;
      for (int m = 1; m <= kSamples && in; ++m) {
        const double s = static_cast<double>(m) / kSamples;
        double v = 0;
        for (size_t d = by_degree.size(); d-- > 0;) v = v * s + by_degree[d];
        in = v < c;
      }
      inside += in;
      on_edge = on_edge || (in && (a == 0 || b == 0 || a == kCells - 1 || b == kCells - 1));
    }
  EXPECT_FALSE(on_edge);
  // Relative: the boundary cells of a 200 × 200 grid, and the thin channel of {V < c} through
  // the pass of V at the critical level, which sampled segments leave partly open.
  constexpr double kGridTolerance = 0.02;
  EXPECT_NEAR(region, inside * h1 * h2, kGridTolerance * region);
}

TEST(CliZubovModel, ThreeStateHeaderCompilesAndAgreesWithTheLibrary) {
  const TempDir dir;
  const RunResult r = run_lyapkit("codegen --method zubov --model '" + kLpf +
                                  "' --degree 10 --uncertified --lang cpp --name lpf --out '" +
                                  dir.file("lpf.h").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string header = read_text(dir.file("lpf.h"));
  for (const char* text :
       {"lpf_value(const double x[3])", "lpf_gradient(const double x[3], double g[3])",
        "lpf_is_inside_sampled(const double x[3])", "model gfl_pll_lpf (3 states",
        "x[0] = delta (rad), x[1] = omega (rad/s), x[2] = uf (p.u.)",
        "LYAPKIT_EVALUATOR_lpf_CPP17_DOUBLE_H"})
    EXPECT_NE(header.find(text), std::string::npos) << text;
  EXPECT_EQ(header.find("GFL converter's PLL ("), std::string::npos);  // not the built-in banner
  const EvaluatorSpec spec = library_spec(kLpf, 10, false);
  Eigen::VectorXd half(3);
  half << 2.5, 40.0, 5.0;  // a box around the SEP larger than the region in every state
  const auto states = random_states(spec.equilibrium, half, 400);
  int inside = 0;
  expect_header_agrees(spec, compile_and_run(dir, "lpf", 3, states, "_is_inside_sampled"), states,
                       &inside);
  EXPECT_GT(inside, 20);  // both decisions occur
  EXPECT_LT(inside, 380);
}

// README's "Your own model" section: the TOML block and the `lyapkit` lines after it.
struct ReadmeWorkflow {
  std::string toml;
  std::vector<std::string> commands;
};
ReadmeWorkflow readme_workflow() {
  std::istringstream readme(read_text(LYAPKIT_SOURCE_DIR "/README.md"));
  ReadmeWorkflow w;
  bool in_toml = false, after = false;
  for (std::string line; std::getline(readme, line);) {
    const std::string text = line.size() >= 4 ? line.substr(4) : "";
    if (line == "    # pendulum.toml: a model of your own") in_toml = true;
    if (in_toml && line.empty()) in_toml = false, after = true;
    if (in_toml) w.toml += text + "\n";
    if (after && text.rfind("lyapkit ", 0) == 0 && line.rfind("    ", 0) == 0)
      w.commands.push_back(text.substr(8));
    if (after && line.rfind("## ", 0) == 0) break;
  }
  return w;
}

TEST(CliZubovModel, ReadmeOwnModelGoesToACompiledHeaderThatDecidesLikeTheLibrary) {
  const ReadmeWorkflow w = readme_workflow();
  ASSERT_FALSE(w.toml.empty());
  ASSERT_EQ(w.commands.size(), 2u);
  const TempDir dir;
  write_text(dir.file("pendulum.toml"), w.toml);
  for (const auto& args : w.commands) {
    const RunResult r =
        run_shell("cd '" + dir.file("").string() + "' && '" LYAPKIT_BIN "' " + args);
    ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
    EXPECT_FALSE(r.out.empty()) << args;
  }
  const EvaluatorSpec spec = library_spec(dir.file("pendulum.toml").string(), 10, true);
  Eigen::VectorXd half(2);
  half << 3.5, 8.0;
  const auto states = random_states(spec.equilibrium, half, 400);
  int inside = 0;
  expect_header_agrees(spec, compile_and_run(dir, "pendulum_v", 2, states), states, &inside);
  EXPECT_GT(inside, 20);
  EXPECT_LT(inside, 380);
}

TEST(CliZubovModel, BadInputIsOneStderrLineNamingIt) {
  for (const std::string args :
       {"zubov --model gfl_pll_lpf --rf 2", "zubov --model gfl_pll_lpf --phi 1,0,0.05",
        "zubov --model gfl_pll_lpf --degree 41", "zubov --model no_such_model",
        "codegen --method atrm --model gfl_pll_lpf --out x.h",
        "codegen --method zubov --model gfl_pll_lpf --no-wrap --out x.h"}) {
    const RunResult r = run_lyapkit(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
  }
}

}  // namespace
}  // namespace lyapkit

// `codegen`'s default header (SPEC §7): NAME_is_inside_certified of the generated C99 header
// agrees with the library's certified region, V ≤ c_certified inside B (solvers/certify/certify.h),
// on 10^5 random states, and is the header's NAME_is_inside; the header compiles strictly and its
// banner carries the proof's summary. `--uncertified` writes only the sampled segment test,
// NAME_is_inside_sampled (deciding as LyapunovRegion::contains), with a NOT PROVED banner. The
// same for a 2-state model file (smib: its certificate with the file's true dynamics,
// solvers/certify/certify.h), and a 3-state model file's array header; 4 states are refused.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/gfl/model.h"
#include "lib/lyapunov_region.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/certify/certify.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "tests/apps/codegen_run.h"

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

// The random states of both sides: x_d = centre_d + 2 half_d next() - half_d, drawn in order
// (centre_d printed with 6 decimals, as in the program).
struct StateBox {
  std::vector<std::pair<double, double>> axes;  // centre, half-width per state
  std::string text(double v) const { return std::to_string(v); }
  std::vector<double> draw(uint64_t& s) const {
    std::vector<double> x;
    for (const auto& [centre, half] : axes)
      x.push_back(std::stod(text(centre)) + std::stod(text(2 * half)) * next(s) -
                  std::stod(text(half)));
    return x;
  }
};

// The certified header's two decisions, printed per state by run_header.
const std::vector<std::string> kCertifiedFunctions = {"_is_inside_certified", "_is_inside"};

// Compiles a C99 program (strictly) that prints, for each of kStates random states of `box`,
// NAME + each of `functions` as '0'/'1'; returns them. Two states call the 2-argument
// functions, more the array ones.
std::string run_header(const TempDir& dir, const std::string& header, const std::string& name,
                       const StateBox& box,
                       const std::vector<std::string>& functions = kCertifiedFunctions) {
  const size_t n = box.axes.size();
  std::string draw;
  for (size_t d = 0; d < n; ++d)
    draw += fmt::format("    x[{}] = {} + {}*next() - {};\n", d, box.text(box.axes[d].first),
                        box.text(2 * box.axes[d].second), box.text(box.axes[d].second));
  const std::string args = n == 2 ? "(x[0], x[1])" : "(x)";
  std::string print;
  for (const std::string& f : functions)
    print += fmt::format("    putchar({}{}{} ? '1' : '0');\n", name, f, args);
  const std::string program = dir.file("main.c").string(), exe = dir.file("main").string();
  write_text(program, fmt::format("#include <stdio.h>\n#include \"{}\"\n{}"
                                  "int main(void) {{\n  int k;\n  double x[{}];\n"
                                  "  for (k = 0; k < {}; ++k) {{\n{}{}  }}\n  return 0;\n}}\n",
                                  header, kLcg, n, kStates, draw, print));
  const RunResult cc = run_shell("gcc -std=c99 -O2 -Wall -Wextra -Werror -pedantic -o '" + exe +
                                 "' '" + program + "' -lm");
  EXPECT_EQ(cc.status, 0) << cc.err;
  const RunResult run = run_shell("'" + exe + "'");
  EXPECT_EQ(run.status, 0);
  EXPECT_EQ(run.out.size(), functions.size() * kStates);
  return run.out;
}

// x1 = delta - sep wrapped to (−π, π], as the header does.
double wrapped(double x1) {
  if (x1 > kPi || x1 <= -kPi) x1 -= 2 * kPi * std::ceil((x1 - kPi) / (2 * kPi));
  return x1;
}

// Per state of `box` (kStates, in order), the header's two characters of `out` (certified, then
// the default is_inside) against the library's decision `decide(state)` = {want, V}.
struct Decision {
  bool want;
  double v;
};
struct HeaderAgreement {
  int inside = 0, disagree = 0, not_default = 0;
};
template <class Decide>
HeaderAgreement compare_header(const std::string& out, const StateBox& box, double c,
                               Decide decide) {
  HeaderAgreement a;
  uint64_t s = 12345u;
  for (int k = 0; k < kStates; ++k) {
    const Decision d = decide(box.draw(s));
    a.inside += d.want;
    // A state within rounding of V = c may fall either way.
    const char* got = out.c_str() + 2 * static_cast<size_t>(k);
    if (d.want != (got[0] == '1') && std::abs(d.v - c) > 1e-9) ++a.disagree;
    if (got[1] != got[0]) ++a.not_default;
  }
  return a;
}

// The library's certificate of a model file's V^(zo.degree), built as the command builds it,
// and its level c, which the command's --json `j` reports.
struct FileCertificate {
  ZubovLyapunov z;
  CertifyResult cert;
  double c = 0;
};
void certify_file(const ModelFile& model, const ZubovLyapunovOptions& zo, const nlohmann::json& j,
                  FileCertificate& f) {
  f.z = build_zubov_lyapunov(model.scenario(), zo, "test");
  ASSERT_TRUE(f.z.level.c && f.z.level.verified);
  CertifyOptions o;
  o.estimate_cct = false;
  f.cert = certify(model.scenario(), f.z.zu.V, *f.z.level.c, o);
  ASSERT_TRUE(f.cert.c_certified);
  f.c = *f.cert.c_certified;
  EXPECT_DOUBLE_EQ(j.at("certified_level").get<double>(), f.c);
}

TEST(CliCodegenCertified, IsInsideCertifiedAgreesWithTheLibraryOnRandomStates) {
  const TempDir dir;
  const auto [header, r] = run_codegen(dir, "lkc.h", kZubov16 + " --lang c --name lkc --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::string text = read_text(header);
  for (const char* key : {"certified level", "certificate", "cells of", "boxes, depth", "Arb balls",
                          "lkc_is_inside_certified", "lkc_certified_level"})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  // No sampled test in a certified header, so none can be called by mistake.
  EXPECT_EQ(text.find("_is_inside_sampled"), std::string::npos);
  EXPECT_EQ(text.find("NOT PROVED"), std::string::npos);
  EXPECT_EQ(j.at("decision"), "certified");

  // The library's region, built the same way as the command does.
  const GflModel model{Params{}};
  const ZubovLyapunov z = build_zubov_lyapunov(gfl_scenario(model), ZubovLyapunovOptions{}, "test");
  const Polynomial2 V = dense2(z.zu.V, "test");
  CertifyOptions o;
  o.estimate_cct = false;
  const CertifyResult cert = certify(gfl_scenario(model), z.zu.V, *z.level.c, o);
  ASSERT_TRUE(cert.c_certified);
  EXPECT_DOUBLE_EQ(j.at("certified_level").get<double>(), *cert.c_certified);
  const double c = *cert.c_certified, sep = model.sep_delta();

  const StateBox box{{{sep, 3.5}, {0.0, 40.0}}};
  const std::string out = run_header(dir, header, "lkc", box);
  ASSERT_EQ(out.size(), static_cast<size_t>(2 * kStates));

  const HeaderAgreement a = compare_header(out, box, c, [&](const std::vector<double>& x) {
    const double d = x[0], w = x[1], x1 = wrapped(d - sep);
    const double y[2] = {x1, w};
    return Decision{cert.best.cells.contains(y) && V.value(x1, w) <= c, V.value(x1, w)};
  });
  EXPECT_EQ(a.disagree, 0);
  EXPECT_EQ(a.not_default, 0);
  EXPECT_GT(a.inside, kStates / 100);  // the sample reaches into the region
}

// `--uncertified`: only NAME_is_inside_sampled, the segment test (LyapunovRegion::contains) at
// the sampled level, and a banner that says it is not proved; no NAME_is_inside to call.
TEST(CliCodegenCertified, UncertifiedHeaderHasOnlyTheSampledTest) {
  const TempDir dir;
  const auto [header, r] =
      run_codegen(dir, "lks.h", kZubov16 + " --uncertified --lang c --name lks --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("decision"), "sampled");
  EXPECT_TRUE(j.at("certified_level").is_null());
  const std::string text = read_text(header);
  EXPECT_NE(text.find("WARNING: SAMPLED REGION, NOT PROVED"), std::string::npos);
  EXPECT_NE(text.find("lks_is_inside_sampled(double delta, double omega)"), std::string::npos);
  EXPECT_EQ(text.find("lks_is_inside("), std::string::npos);
  EXPECT_EQ(text.find("_certified"), std::string::npos);

  const GflModel model{Params{}};
  const ZubovLyapunov z = build_zubov_lyapunov(gfl_scenario(model), ZubovLyapunovOptions{}, "test");
  const Polynomial2 V = dense2(z.zu.V, "test");
  const LyapunovRegion segment =
      evaluator_region(gfl_evaluator_spec(z.zu.V, *z.level.c, model.sep_delta()));
  const StateBox box{{{model.sep_delta(), 3.5}, {0.0, 40.0}}};
  const std::string out = run_header(dir, header, "lks", box, {"_is_inside_sampled"});
  ASSERT_EQ(out.size(), static_cast<size_t>(kStates));
  uint64_t s = 12345u;
  int disagree = 0;
  for (int k = 0; k < kStates; ++k) {
    const std::vector<double> x = box.draw(s);
    if ((out[static_cast<size_t>(k)] == '1') != segment.contains(Eigen::Vector2d(x[0], x[1])))
      ++disagree;
  }
  EXPECT_EQ(disagree, 0);
}

// A 2-state model file: the header's certified test decides as the library's certificate of the
// file's V^(16) (B's cells and V ≤ c_certified, x1 wrapped with smib's period 2π), and its banner
// names the certificate's level, cells and boxes.
TEST(CliCodegenCertified, ModelFileHeaderAgreesWithItsCertificate) {
  const TempDir dir;
  const auto [header, r] =
      run_codegen(dir, "lks.h", "--method zubov --model smib --lang c --name lks --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);

  const ModelFile model = ModelFile::load(LYAPKIT_SOURCE_DIR "/models/smib.toml");
  ZubovLyapunovOptions zo;
  zo.degree = 16;  // codegen's default, and the certify default of a 2-state model
  ASSERT_EQ(default_certify_degree(model.dimension()), zo.degree);
  FileCertificate f;
  ASSERT_NO_FATAL_FAILURE(certify_file(model, zo, j, f));
  const ZubovLyapunov& z = f.z;
  const CertifyResult& cert = f.cert;
  const double c = f.c;
  EXPECT_LE(c, *z.level.c);  // a proof holds below where V̇ = 0 touches {V ≤ c}

  const std::string text = read_text(header);
  for (const std::string& key :
       {fmt::format("certified level   {:.9g}", c),
        fmt::format("B = {} cells of", cert.best.cells.count()),
        fmt::format("; {} boxes, depth {}", cert.best.boxes, cert.best.depth),
        fmt::format("{} level proofs", cert.proofs), std::string("lks_is_inside_certified"),
        std::string("lks_certified_level"), std::string("model             smib")})
    EXPECT_NE(text.find(key), std::string::npos) << key;

  const double sep = model.scenario().post_fault_equilibrium()[0];
  ASSERT_EQ(model.scenario().post_fault_equilibrium()[1], 0.0);
  const StateBox box{{{sep, 3.5}, {0.0, 10.0}}};  // B's box is about ±2 rad × ±7 rad/s
  const std::string out = run_header(dir, header, "lks", box);
  ASSERT_EQ(out.size(), static_cast<size_t>(2 * kStates));
  const HeaderAgreement a = compare_header(out, box, c, [&](const std::vector<double>& state) {
    Eigen::VectorXd x(2);
    x << wrapped(state[0] - sep), state[1];
    const double v = z.zu.V.value(x);
    return Decision{cert.best.cells.contains(x.data()) && v <= c, v};
  });
  EXPECT_EQ(a.disagree, 0);
  EXPECT_EQ(a.not_default, 0);
  EXPECT_GT(a.inside, kStates / 100);
  EXPECT_LT(a.inside, kStates - kStates / 100);  // and out of it
}

// The library's verdict when no level is certified: no region, the certificate's reason named.
TEST(CliCodegenCertified, NoCertifiedLevelIsRefusedByTheLibrary) {
  CertifyResult none;
  none.message = "no level certified: B not found";
  EvaluatorSpec spec;
  try {
    add_certified_region(spec, none);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "codegen: no certified region for the header: no level certified: B not found");
  }
  EXPECT_FALSE(spec.certified);
}

// A 3-state model of the test's own (a pendulum with a filtered feedback, θ periodic; V^(4)
// certifies in seconds): the n-state header's NAME_is_inside_certified(x) decides as the
// library's certificate (y = x − SEP with θ wrapped, y in B's cells and V(y) ≤ c_certified) and
// is the default NAME_is_inside; the banner names the level, cells and boxes.
TEST(CliCodegenCertified, ThreeStateHeaderAgreesWithItsCertificate) {
  const TempDir dir;
  const std::string file = dir.file("p3.toml").string();
  write_text(file,
             "name = \"pendulum_filter\"\n"
             "description = \"damped pendulum with a filtered damping feedback\"\n"
             "states = [\"theta\", \"omega\", \"z\"]\n"
             "units = [\"rad\", \"rad/s\", \"\"]\n"
             "periodic = { theta = 6.283185307179586 }\n"
             "[parameters]\na = 4.0\nb = 1.0\n"
             "[dynamics]\ntheta = \"omega\"\nomega = \"1 - a*sin(theta) - b*omega - z\"\n"
             "z = \"-4*z + omega\"\n"
             "[equilibrium]\ntheta = 0.25\nomega = 0.0\nz = 0.0\n");
  const auto [header, r] = run_codegen(
      dir, "p3.h", "--method zubov --model '" + file + "' --degree 4 --lang c --name p3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);

  const ModelFile model = ModelFile::load(file);
  ZubovLyapunovOptions zo;
  zo.degree = 4;
  FileCertificate f;
  ASSERT_NO_FATAL_FAILURE(certify_file(model, zo, j, f));
  const ZubovLyapunov& z = f.z;
  const CertifyResult& cert = f.cert;
  const double c = f.c;
  EXPECT_EQ(j.at("degree").get<int>(), 4);

  const std::string text = read_text(header);
  for (const std::string& key :
       {fmt::format("certified level   {:.9g}", c),
        fmt::format("B = {} cells of", cert.best.cells.count()),
        fmt::format("; {} boxes, depth {}", cert.best.boxes, cert.best.depth),
        std::string("p3_is_inside_certified(const double x[3])"),
        std::string("p3_certified_x3_min")})
    EXPECT_NE(text.find(key), std::string::npos) << key;

  EvaluatorSpec spec = zubov_evaluator_spec(model, z, zo);  // the library's decision
  add_certified_region(spec, cert);
  const Eigen::VectorXd sep = model.scenario().post_fault_equilibrium();
  // B's box is about ±1.2 rad × ±3.1 rad/s × ±8.9; θ over more than a period tests the wrap.
  const StateBox box{{{sep[0], 4.0}, {sep[1], 4.0}, {sep[2], 11.0}}};
  const std::string out = run_header(dir, header, "p3", box);
  ASSERT_EQ(out.size(), static_cast<size_t>(2 * kStates));
  int library_disagree = 0;
  const HeaderAgreement a = compare_header(out, box, c, [&](const std::vector<double>& state) {
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(state.data(), 3);
    Eigen::VectorXd y(3);
    y << wrapped(state[0] - sep[0]), state[1] - sep[1], state[2] - sep[2];
    const double v = z.zu.V.value(y);
    const bool want = cert.best.cells.contains(y.data()) && v <= c;
    if (evaluator_is_inside_certified(spec, x) != want && std::abs(v - c) > 1e-9)
      ++library_disagree;
    return Decision{want, v};
  });
  EXPECT_EQ(a.disagree, 0);
  EXPECT_EQ(a.not_default, 0);
  EXPECT_EQ(library_disagree, 0);
  EXPECT_GT(a.inside, kStates / 100);
  EXPECT_LT(a.inside, kStates - kStates / 100);
}

// A model of 4 states has no certified header: one stderr line naming the model and its states,
// before V is built; non-zero exit, no header written.
TEST(CliCodegenCertified, FourStatesIsOneClearLine) {
  const TempDir dir;
  const auto [header, r] = run_codegen(dir, "x.h", "--method zubov --model smib_one_axis");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("model smib_one_axis has 4 states"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(header));
}

}  // namespace
}  // namespace lyapkit::test

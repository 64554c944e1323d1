// `--model NAME|FILE.toml` on cct, model and sd (the n-state fault scenario of a model file),
// checked against independent integrations written here: the model equations typed in again,
// a fixed-step RK4, the clearing time bisected. Commands whose method needs the built-in GFL
// converter refuse other models in one line.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <complex>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"
#include "tests/temp_model.h"
#include "tests/vanderpol_cycle.h"

namespace {

using namespace lyapkit::test;
using nlohmann::json;
using State = std::vector<double>;
using Field = std::function<State(const State&)>;

constexpr double kPi = 3.14159265358979323846;

// Fixed-step classical RK4 over [0, t] in ceil(t/h) equal steps.
State rk4(const Field& f, State x, double t, double h) {
  if (t <= 0) return x;
  const int n = static_cast<int>(std::ceil(t / h));
  const double dt = t / n;
  auto axpy = [](const State& a, double s, const State& b) {
    State r = a;
    for (size_t i = 0; i < r.size(); ++i) r[i] += s * b[i];
    return r;
  };
  for (int k = 0; k < n; ++k) {
    const State k1 = f(x), k2 = f(axpy(x, dt / 2, k1)), k3 = f(axpy(x, dt / 2, k2)),
                k4 = f(axpy(x, dt, k3));
    for (size_t i = 0; i < x.size(); ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return x;
}

// A fault scenario typed in the test: the fault-on and post-fault fields (states continuous at
// the switches: none of these models has a jump map) and the operating point, which is the
// pre- and post-fault SEP; state 0 is the periodic angle.
struct Scenario {
  Field fault, post;
  State sep;
};

constexpr double kStep = 5e-4;       // s, RK4 step (|λ h| < 0.05 for the fastest mode, −90/s)
constexpr double kSettleTime = 20;   // s of post-fault simulation before judging
constexpr double kNearSep = 0.05;    // rad: δ back at δ_s (not δ_s + 2πk) and still
constexpr double kScanStep = 0.02;   // s, the CLI's default scan (first instability)
constexpr double kBisection = 1e-6;  // s

bool stable(const Scenario& s, double t_c) {
  const State x = rk4(s.post, rk4(s.fault, s.sep, t_c, kStep), kSettleTime, kStep);
  if (!std::isfinite(x[0]) || std::abs(x[0] - s.sep[0]) > kNearSep) return false;
  for (size_t i = 1; i < x.size(); ++i)
    if (!(std::abs(x[i] - s.sep[i]) < kNearSep * (1 + std::abs(s.sep[i])))) return false;
  return true;
}

// The first unstable clearing time: scan, then bisect.
double independent_cct(const Scenario& s) {
  double lo = 0, hi = kScanStep;
  while (stable(s, hi)) {
    lo = hi;
    hi += kScanStep;
    EXPECT_LT(hi, 2.0) << "no instability up to 2 s";
    if (hi >= 2.0) return NAN;
  }
  while (hi - lo > kBisection) {
    const double mid = 0.5 * (lo + hi);
    (stable(s, mid) ? lo : hi) = mid;
  }
  return lo;
}

// The CLI bisects to 1e-5 s (reports the stable end) and we to 1e-6 s; both integrations are far
// more accurate than that, so the two CCTs agree within the CLI's bracket plus ours.
constexpr double kCctAgreement = 1e-5 + 2 * kBisection;  // s

double cli_cct(const std::string& model) {
  const json j = run_json("cct --model " + model + " --json");
  EXPECT_EQ(j.value("model", ""), model);
  EXPECT_TRUE(j["cct"].is_number()) << j.dump();
  EXPECT_EQ(j["bracket"][0], j["cct"]);
  EXPECT_LE(j["bracket"][1].get<double>() - j["bracket"][0].get<double>(), 1e-5);
  return j["cct"].is_number() ? j["cct"].get<double>() : NAN;
}

// models/smib.toml: M δ'' = Pm − Pmax sin δ − D δ', Pmax 2 → 0.4 during the fault.
Scenario smib() {
  const double Pm = 0.9, D = 0.15, M = 0.1;
  auto field = [=](double Pmax) {
    return [=](const State& x) { return State{x[1], (Pm - Pmax * std::sin(x[0]) - D * x[1]) / M}; };
  };
  return {field(0.4), field(2.0), {std::asin(Pm / 2.0), 0.0}};
}

// models/gfl_pll_lpf.toml: the GFL PLL (Table VI) with T_f u_f' = U_cq(δ) − u_f,
// ω = K_p u_f + x_I. The reduced network of each stage from the impedances, as in SPEC §1.
struct Network {
  double zeq1, theta1, zeq2, theta2;
};
Network network(bool fault) {
  const std::complex<double> zl{0.5, 5.0}, zg{0.0, 0.12}, zc{0.0, 0.36};
  const double rf = 1.0 / 529.0;  // 1 ohm on Z_base = 230²/100
  const std::complex<double> zle = fault ? zl * rf / (zl + rf) : zl;
  const std::complex<double> z1 = zle / (zg + zle), z2 = zle * zg / (zle + zg) + zc;
  return {std::abs(z1), std::arg(z1), std::abs(z2), std::arg(z2)};
}
Scenario gfl_pll_lpf() {
  const double Ug = 1.1, Ic = 1.0, Kp = 10, Ki = 100, Tf = 0.01;
  auto field = [=](const Network& n) {
    return [=](const State& x) {
      const double u = n.zeq1 * Ug * std::sin(n.theta1 - x[0]) + n.zeq2 * Ic * std::sin(n.theta2);
      return State{x[1], Kp * (u - x[2]) / Tf + Ki * x[2], (u - x[2]) / Tf};
    };
  };
  const Network pre = network(false);
  // Equilibrium: u_f = 0 and U_cq(δ) = 0.
  const double delta_s =
      pre.theta1 + std::asin(pre.zeq2 * Ic * std::sin(pre.theta2) / (pre.zeq1 * Ug));
  return {field(network(true)), field(pre), {delta_s, 0.0, 0.0}};
}

// models/smib_one_axis.toml: one-axis machine with a static exciter; V 1 → 0.3 in the fault.
Scenario smib_one_axis() {
  const double Pm = 0.8, Xd = 1.6, Xq = 1.55, Xdp = 0.32, Xe = 0.4, Td0 = 6.0, M = 0.0159, D = 0.05,
               KA = 20.0, TA = 0.2, Vref = 1.05;
  const double Xdt = Xdp + Xe, Xqt = Xq + Xe;
  auto field = [=](double V) {
    return [=](const State& x) {
      const double d = x[0], w = x[1], eq = x[2], efd = x[3];
      const double pe = eq * V * std::sin(d) / Xqt +
                        (Xq - Xdp) * (eq - V * std::cos(d)) * V * std::sin(d) / (Xdt * Xqt);
      const double vq = eq - Xdp * (eq - V * std::cos(d)) / Xdt, vd = Xq * V * std::sin(d) / Xqt;
      return State{w, (Pm - pe - D * w) / M,
                   (efd - eq - (Xd - Xdp) * (eq - V * std::cos(d)) / Xdt) / Td0,
                   (KA * (Vref - std::sqrt(vd * vd + vq * vq)) - efd) / TA};
    };
  };
  // The operating point by Newton (central-difference Jacobian) from the file's guess.
  const Field pre = field(1.0);
  Eigen::Vector4d x(0.8, 0.0, 1.0, 2.0);
  auto f = [&](const Eigen::Vector4d& y) {
    const State r = pre({y[0], y[1], y[2], y[3]});
    return Eigen::Vector4d(r[0], r[1], r[2], r[3]);
  };
  for (int it = 0; it < 50 && f(x).norm() > 1e-13; ++it) {
    Eigen::Matrix4d j;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d e = Eigen::Vector4d::Zero();
      e[k] = 1e-6;
      j.col(k) = (f(x + e) - f(x - e)) / 2e-6;
    }
    x -= j.partialPivLu().solve(f(x));
  }
  EXPECT_LT(f(x).norm(), 1e-10);
  return {field(0.3), pre, {x[0], x[1], x[2], x[3]}};
}

TEST(CliModelCct, SmibMatchesAnIndependentIntegration) {
  EXPECT_NEAR(cli_cct("smib"), independent_cct(smib()), kCctAgreement);
}

TEST(CliModelCct, GflPllLpfMatchesAnIndependentIntegration) {
  EXPECT_NEAR(cli_cct("gfl_pll_lpf"), independent_cct(gfl_pll_lpf()), kCctAgreement);
}

TEST(CliModelCct, SmibOneAxisMatchesAnIndependentIntegration) {
  EXPECT_NEAR(cli_cct("smib_one_axis"), independent_cct(smib_one_axis()), kCctAgreement);
}

TEST(CliModelCct, GflFileGivesTheBuiltInCct) {
  // The issue's bar: models/gfl.toml (a path) reproduces the built-in `lyapkit cct`.
  const json file = run_json("cct --model '" LYAPKIT_SOURCE_DIR "/models/gfl.toml' --json");
  const json builtin = run_json("cct --json");
  EXPECT_NEAR(file["cct"].get<double>(), builtin["cct"].get<double>(), 1e-6);
  EXPECT_TRUE(file["switching_jumps"].get<bool>());  // the file's [jump] is the SPEC §1 jump
  // --no-jump drops the file's jump map as it drops the built-in jump.
  const json file_no_jump =
      run_json("cct --model '" LYAPKIT_SOURCE_DIR "/models/gfl.toml' --no-jump --json");
  const json builtin_no_jump = run_json("cct --no-jump --json");
  EXPECT_FALSE(file_no_jump["switching_jumps"].get<bool>());
  EXPECT_NEAR(file_no_jump["cct"].get<double>(), builtin_no_jump["cct"].get<double>(), 1e-6);
  EXPECT_GT(file_no_jump["cct"].get<double>(), file["cct"].get<double>());
}

TEST(CliModelCct, SetOverridesTheModelsParameters) {
  const json j = run_json("cct --model smib --set Pm=1.2 --set D=0.3 --json");
  const double Pm = 1.2, D = 0.3, M = 0.1;
  auto field = [=](double Pmax) {
    return [=](const State& x) { return State{x[1], (Pm - Pmax * std::sin(x[0]) - D * x[1]) / M}; };
  };
  // --set applies to every stage; the [fault] table still sets Pmax = 0.4 during the fault.
  const Scenario s{field(0.4), field(2.0), {std::asin(Pm / 2.0), 0.0}};
  EXPECT_NEAR(j["cct"].get<double>(), independent_cct(s), kCctAgreement);
}

// One line on stderr, a non-zero exit, naming `fragment`.
void expect_refused(const std::string& args, const std::string& fragment) {
  const RunResult r = run_lyapkit(args);
  EXPECT_NE(r.status, 0) << args;
  EXPECT_EQ(r.out, "") << args;
  EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << args << ": " << r.err;
}

TEST(CliModelOption, BadModelExitsNamingIt) {
  expect_refused("cct --model nosuchmodel --json", "nosuchmodel");
  expect_refused("model --model nosuchmodel", "nosuchmodel");
  expect_refused("sd --model nosuchmodel", "nosuchmodel");
  const TempDir dir;
  const std::string missing = dir.file("missing.toml").string();
  expect_refused("cct --model '" + missing + "'", missing);
  expect_refused("model --model '" + missing + "'", missing);
  expect_refused("cct --model vanderpol", "no fault stage");
  expect_refused("cct --model smib --rf 1", "--rf");
  expect_refused("cct --model smib --config '" LYAPKIT_SOURCE_DIR "/models/smib.toml'", "--config");
  expect_refused("cct --model smib --set Nope=1", "Nope");
}

TEST(CliModelOption, GflOnlyMethodsRefuseOtherModels) {
  for (const std::string command : {"ablm", "simulate --fault-duration 0.1", "network"}) {
    expect_refused(command + " --model smib", "applies only to the built-in GFL converter");
    expect_refused(command + " --model gfl_pll_lpf", "gfl_pll_lpf");
  }
}

TEST(CliModelCommand, PrintsStagesEquilibriaAndEigenvalues) {
  const json j = run_json("model --model smib --json");
  const double Pm = 0.9, Pmax = 2.0, D = 0.15, M = 0.1, delta_s = std::asin(Pm / Pmax);
  EXPECT_NEAR(j["sep"][0].get<double>(), delta_s, 1e-12);
  EXPECT_NEAR(j["sep"][1].get<double>(), 0.0, 1e-12);
  // M λ² + D λ + Pmax cos δ_s = 0.
  const double re = -D / (2 * M), im = std::sqrt(Pmax * std::cos(delta_s) / M - re * re);
  const json& eig = j["stages"]["post-fault"]["eigenvalues"];
  ASSERT_EQ(eig.size(), 2u);
  for (const json& e : eig) {
    EXPECT_NEAR(e[0].get<double>(), re, 1e-9);
    EXPECT_NEAR(std::abs(e[1].get<double>()), im, 1e-9);
  }
  EXPECT_TRUE(j["stages"]["post-fault"]["hurwitz"].get<bool>());
  // During the fault Pm = 0.9 > Pmax = 0.4: no equilibrium.
  EXPECT_TRUE(j["stages"]["fault"]["equilibrium"].is_null());
  EXPECT_EQ(j["stages"]["fault"]["parameters"]["Pmax"].get<double>(), 0.4);
  EXPECT_EQ(j["states"][0]["unit"], "rad");
  EXPECT_NEAR(j["states"][0]["period"].get<double>(), 2 * kPi, 1e-15);

  const RunResult text = run_lyapkit("model --model smib_one_axis");
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("eigenvalues of the linearisation there"), std::string::npos);
  EXPECT_NE(text.out.find("1/s"), std::string::npos);
  EXPECT_NE(text.out.find("p.u."), std::string::npos);
}

// Issue 22 item 5: only the pre- and post-fault equilibria must be hyperbolic; the fault
// stage's is printed, and one whose linearisation has an eigenvalue 0 (x' = -k x - x³ with
// k = 0 during the fault: eigenvalues 0 and -1 at the origin) is not called Hurwitz or stable.
TEST(CliModelCommand, AFaultEquilibriumOnTheImaginaryAxisIsNotCalledStable) {
  const lyapkit::test::TempModel model(R"(name = "cubic_fault"
states = ["x", "y"]
[parameters]
k = 1.0
[dynamics]
x = "-k*x - x^3"
y = "-y"
[fault]
k = 0.0
)");
  const json j = run_json("model --model " + model.path() + " --json");
  const json& fault = j["stages"]["fault"];
  ASSERT_FALSE(fault["equilibrium"].is_null());
  EXPECT_FALSE(fault["hyperbolic"].get<bool>());
  EXPECT_FALSE(fault["hurwitz"].get<bool>());
  EXPECT_TRUE(j["stages"]["post-fault"]["hyperbolic"].get<bool>());
  EXPECT_TRUE(j["stages"]["post-fault"]["hurwitz"].get<bool>());
  const RunResult text = run_lyapkit("model --model " + model.path());
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("(not hyperbolic: the linearisation does not decide stability)"),
            std::string::npos)
      << text.out;
}

// Halton radical inverse, to regenerate the sample the CLI classifies.
double radical_inverse(int index, int base) {
  double v = 0, s = 1.0 / base;
  for (; index > 0; index /= base, s /= base) v += s * (index % base);
  return v;
}

TEST(CliModelSd, SampledReferenceOfAThreeStateModelMatchesAnIndependentClassification) {
  const int count = 120;
  const json j = run_json("sd --model gfl_pll_lpf --box 3,30,1 --samples " + std::to_string(count) +
                          " --json");
  EXPECT_NE(j["method"].get<std::string>().find("Halton"), std::string::npos);
  EXPECT_NE(j["reference"].get<std::string>().find("simulation"), std::string::npos);
  EXPECT_EQ(j["samples"].get<int>(), count);
  const Scenario s = gfl_pll_lpf();
  const double half[3] = {3.0, 30.0, 1.0};
  const int bases[3] = {2, 3, 5};
  int settled = 0;
  for (int k = 1; k <= count; ++k) {
    State x0(3);
    for (int i = 0; i < 3; ++i)
      x0[static_cast<size_t>(i)] =
          s.sep[static_cast<size_t>(i)] + (2 * radical_inverse(k, bases[i]) - 1) * half[i];
    const State x = rk4(s.post, x0, kSettleTime, kStep);
    bool near = std::isfinite(x[0]);
    for (size_t i = 0; i < 3; ++i) near = near && std::abs(x[i] - s.sep[i]) < kNearSep;
    settled += near;
  }
  // A point within integration error of the domain's boundary may go either way: allow one.
  EXPECT_NEAR(j["settled"].get<int>(), settled, 1);
  EXPECT_GT(settled, 0);
  EXPECT_LT(settled, count);
  EXPECT_NEAR(j["settled_share"].get<double>(), j["settled"].get<double>() / count, 1e-15);
  EXPECT_NEAR(j["box_volume"].get<double>(), 6.0 * 60.0 * 2.0, 1e-9);
  EXPECT_EQ(j["volume_unit"], "rad*rad/s*p.u.");
  const RunResult text = run_lyapkit("sd --model gfl_pll_lpf --samples 20");
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("reference domain by simulation"), std::string::npos);
  EXPECT_NE(text.out.find("rad/s"), std::string::npos);
}

TEST(CliModelSd, TracedDomainOfSmibHoldsWhatTheTestsSimulationSettles) {
  // A box small enough for a Monte-Carlo check by the test's RK4.
  const json j = run_json(
      "sd --model smib --delta-left 3 --delta-right 3 --omega-lo -12 --omega-hi 12 --json");
  EXPECT_EQ(j["reference"], "trajectory reversing (TRM)");
  EXPECT_NEAR(j["period"].get<double>(), 2 * kPi, 1e-15);
  // One UEP per period: δ_u = π − asin(Pm/Pmax), its stable manifolds the boundary (4 branches).
  const double delta_u = kPi - std::asin(0.9 / 2.0);
  ASSERT_EQ(j["ueps"].size(), 1u);
  EXPECT_NEAR(j["ueps"][0][0].get<double>(), delta_u, 1e-10);
  ASSERT_EQ(j["boundary"].size(), 4u);
  for (const json& curve : j["boundary_curves"]) {
    const double u = curve["uep"][0].get<double>();
    EXPECT_NEAR(std::remainder(u - delta_u, 2 * kPi), 0.0, 1e-10);
  }
  EXPECT_EQ(j["area_unit"], "rad*rad/s");
  EXPECT_TRUE(j["los_fraction"].is_array());
  EXPECT_FALSE(j["los_fraction"].empty());  // periodic δ: the LOS/ω_cr analysis ran
  // The area against the settled share of 200 Halton points of the box (4 standard errors).
  const Scenario s = smib();
  const int count = 200;
  int settled = 0;
  for (int k = 1; k <= count; ++k) {
    const State x0{s.sep[0] + (2 * radical_inverse(k, 2) - 1) * 3.0,
                   (2 * radical_inverse(k, 3) - 1) * 12.0};
    const State x = rk4(s.post, x0, kSettleTime, kStep);
    settled += std::abs(x[0] - s.sep[0]) < kNearSep && std::abs(x[1]) < kNearSep;
  }
  const double box = 6.0 * 24.0, p = static_cast<double>(settled) / count;
  EXPECT_NEAR(j["area"].get<double>(), p * box, 4 * std::sqrt(p * (1 - p) / count) * box);
  EXPECT_GT(settled, 20);
}

TEST(CliModelSd, TracedDomainOfVanDerPolIsInsideItsLimitCycle) {
  const json j = run_json("sd --model vanderpol --json");
  EXPECT_TRUE(j["period"].is_null());
  EXPECT_TRUE(j["ueps"].empty());
  ASSERT_EQ(j["boundary"].size(), 1u);  // the closed orbit about the SEP
  EXPECT_TRUE(j["boundary_curves"][0]["closed_orbit"].get<bool>());
  const std::vector<Eigen::Vector2d> cycle = lyapkit::test::limit_cycle();
  for (const json& p : j["boundary"][0])
    EXPECT_LT(
        lyapkit::test::distance_to(cycle, Eigen::Vector2d(p[0].get<double>(), p[1].get<double>())),
        3e-3);  // the test's cycle is sampled every 1e-3 s at speeds up to 3.5
  const double area = lyapkit::test::polygon_area(cycle);
  EXPECT_NEAR(j["area"].get<double>(), area, 1e-3 * area);
  EXPECT_TRUE(j["omega_cr"].is_null());
  EXPECT_NE(j["omega_cr_note"].get<std::string>().find("not periodic"), std::string::npos);
  const RunResult text = run_lyapkit("sd --model vanderpol");
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("closed orbit about the SEP"), std::string::npos);
  // Dimensionless states: the area has the unit "1" and is printed without one.
  EXPECT_EQ(j["area_unit"], "1");
  EXPECT_NE(text.out.find(fmt::format("inside the box: {:.4f}\n", j["area"].get<double>())),
            std::string::npos)
      << text.out;
}

TEST(CliModelSd, OptionsOfTheOtherReferenceAreRefused) {
  expect_refused("sd --model smib --samples 20", "--samples applies to models of more than 2");
  expect_refused("sd --model smib --box 3,15", "--box");
  expect_refused("sd --model gfl_pll_lpf --delta-left 2", "--delta-left");
  expect_refused("sd --model vanderpol --svg /tmp/x.svg", "--svg");
}

}  // namespace

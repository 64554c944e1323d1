// Fate of a trajectory (solvers/flow/classify.h): the Lyapunov capture of a System against RK4
// typed in again, and the input contract.
#include "solvers/flow/classify.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>

#include "lib/units.h"
#include "symbolic/model/model_file.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

ModelFile shipped(const std::string& name) {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
}

TEST(LyapunovMatrix, SolvesTheLyapunovEquation) {
  Eigen::Matrix3d a;
  a << -1, 2, 0, -3, -1, 1, 0.5, 0, -2;
  ASSERT_TRUE(is_hurwitz(a));
  const Eigen::Matrix3d q = Eigen::Vector3d(1, 2, 3).asDiagonal();
  const Eigen::MatrixXd p = lyapunov_matrix(a, q, "test");
  EXPECT_LT((a.transpose() * p + p * a + q).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues().minCoeff(), 0.0);
  test::expect_error([&] { lyapunov_matrix(-a, q, "test"); }, "not Hurwitz");
}

// RK4 of the smib swing equation (models/smib.toml, post-fault), typed in again.
Eigen::Vector2d smib_rk4(Eigen::Vector2d x, double t, double D) {
  const double Pm = 0.9, Pmax = 2.0, M = 0.1, h = 1e-3;
  auto f = [&](const Eigen::Vector2d& y) {
    return Eigen::Vector2d(y[1], (Pm - Pmax * std::sin(y[0]) - D * y[1]) / M);
  };
  for (int k = 0; k < static_cast<int>(t / h); ++k) {
    const Eigen::Vector2d k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2),
                          k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

TEST(Classify, SettlesOnTheSepShiftedByTheSlipsOfTheRk4Trajectory) {
  // With D = 0.4 a slipping machine loses speed and pulls in again, a whole number of turns on.
  const double D = 0.4;
  const ModelFile m = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml",
                                      {"D=" + std::to_string(D)});
  const System& post = m.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = m.scenario().post_fault_equilibrium();
  const Outcome near = classify(post, sep, sep + Eigen::Vector2d(0.3, 0.0));
  EXPECT_TRUE(near.settled);
  EXPECT_EQ(near.sep_index, 0);
  EXPECT_EQ(near.shifts, std::vector<int>({0, 0}));
  for (double omega0 : {20.0, 40.0}) {
    const Eigen::Vector2d x0(sep[0], omega0);
    const Eigen::Vector2d end = smib_rk4(x0, 40.0, D);
    ASSERT_LT(std::abs(end[1]), 1e-6) << "RK4 has not settled from omega0 = " << omega0;
    const int k = static_cast<int>(std::round((end[0] - sep[0]) / (2 * kPi)));
    ASSERT_GE(k, 1) << omega0;
    const Outcome o = classify(post, sep, x0);
    EXPECT_TRUE(o.settled) << o.reason;
    EXPECT_EQ(o.sep_index, k) << omega0;
    EXPECT_EQ(o.shifts, std::vector<int>({k, 0}));
    EXPECT_EQ(o.slips, k);
    if (k >= 2) {
      ClassifyOptions one;
      one.max_revolutions = 1;
      const Outcome los = classify(post, sep, x0, one);
      EXPECT_FALSE(los.settled);
      EXPECT_NE(los.reason.find("periods from the SEP"), std::string::npos) << los.reason;
    }
  }
}

TEST(Classify, RunningMachineIsLossOfSynchronism) {
  // With the shipped D = 0.15 a machine started at 12 rad/s keeps running (D ω ≈ P_m on
  // average): RK4 counts more than 12 turns in 40 s, and classify calls it LOS.
  const ModelFile m = shipped("smib");
  const Eigen::VectorXd& sep = m.scenario().post_fault_equilibrium();
  const Eigen::Vector2d x0(sep[0], 12.0);
  const Eigen::Vector2d end = smib_rk4(x0, 40.0, 0.15);
  ASSERT_GT((end[0] - sep[0]) / (2 * kPi), 12.0);
  const Outcome o = classify(m.stage(Stage::kPostFault), sep, x0);
  EXPECT_FALSE(o.settled);
  EXPECT_TRUE(o.shifts.empty());
  EXPECT_EQ(o.slips, 12);
  EXPECT_NE(o.reason.find("more than 12 periods"), std::string::npos) << o.reason;
}

TEST(Classify, VanDerPolOutsideTheCycleDiverges) {
  const ModelFile m = shipped("vanderpol");
  const Outcome o =
      classify(m.stage(Stage::kPostFault), Eigen::Vector2d::Zero(), Eigen::Vector2d(3.0, 3.0));
  EXPECT_FALSE(o.settled);
  EXPECT_NE(o.reason.find("diverged"), std::string::npos) << o.reason;
}

TEST(Classify, RejectsBadInput) {
  const ModelFile m = shipped("smib");
  const System& post = m.stage(Stage::kPostFault);
  const Eigen::VectorXd sep = m.scenario().post_fault_equilibrium();
  const Eigen::Vector2d x0 = sep + Eigen::Vector2d(0.1, 0);
  for (double bad : {0.0, -1.0, kNan}) {
    ClassifyOptions o;
    o.t_max = bad;
    test::expect_error([&] { classify(post, sep, x0, o); }, "classify.t_max");
    o = {};
    o.capture_radius = bad;
    test::expect_error([&] { classify(post, sep, x0, o); }, "classify.capture_radius");
    test::expect_error([&] { capture_ellipsoid(post, sep, bad); }, "capture_radius");
    o = {};
    o.ode.rtol = bad;
    test::expect_error([&] { classify(post, sep, x0, o); }, "ode.rtol");
    o = {};
    o.ode.event_tol = bad;
    test::expect_error([&] { classify(post, sep, x0, o); }, "ode.event_tol");
  }
  for (int bad : {0, -1}) {
    ClassifyOptions o;
    o.max_revolutions = bad;
    test::expect_error([&] { classify(post, sep, x0, o); }, "classify.max_revolutions");
  }
  test::expect_error([&] { classify(post, Eigen::Vector3d::Zero(), x0); }, "2 states");
  test::expect_error([&] { classify(post, sep, Eigen::Vector2d(kNan, 0)); }, "finite");
  const Eigen::Vector2d uep(kPi - sep[0], 0.0);  // the saddle: not asymptotically stable
  test::expect_error([&] { classify(post, uep, x0); }, "not asymptotically stable");
}

}  // namespace
}  // namespace lyapkit

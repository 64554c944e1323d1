// Dormand–Prince integration and event location against closed-form solutions.
#include "solvers/flow/integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "symbolic/model/model_file.h"
#include "tests/expect_error.h"
#include "tests/flow_fixtures.h"
#include "tests/temp_model.h"

namespace lyapkit {
namespace {

// Harmonic oscillator x'' = −x: x = cos t, v = −sin t.
const test::FieldSystem oscillator([](const Vec2& x) { return Vec2(x[1], -x[0]); });

TEST(Integrate, ReachesEndTimeAccurately) {
  const auto end = integrate(oscillator, Vec2(1.0, 0.0), 0.0, 10.0, OdeOptions{});
  EXPECT_EQ(end.event, -1);
  EXPECT_DOUBLE_EQ(end.t, 10.0);
  EXPECT_NEAR(end.x[0], std::cos(10.0), 1e-7);
  EXPECT_NEAR(end.x[1], -std::sin(10.0), 1e-7);
}

TEST(Integrate, LocatesEventOnDenseOutput) {
  // x = cos t first crosses 0.5 at t = π/3.
  const auto end = integrate(oscillator, Vec2(1.0, 0.0), 0.0, 10.0, OdeOptions{},
                             {[](double, const StateRef& x) { return x[0] - 0.5; }});
  EXPECT_EQ(end.event, 0);
  EXPECT_NEAR(end.t, std::acos(0.5), 1e-8);
  EXPECT_NEAR(end.x[0], 0.5, 1e-8);
}

TEST(Integrate, ObserverCanStop) {
  int calls = 0;
  const auto end = integrate(oscillator, Vec2(1.0, 0.0), 0.0, 10.0, OdeOptions{}, {},
                             [&](double t, const StateRef&) {
                               ++calls;
                               return t < 1.0;
                             });
  EXPECT_TRUE(end.observer_stop);
  EXPECT_GE(end.t, 1.0);
  EXPECT_LT(end.t, 1.0 + OdeOptions{}.max_step + 1e-12);
  EXPECT_GT(calls, 1);
}

const double kNan = std::numeric_limits<double>::quiet_NaN();

using test::TempModel;

// a' = −a, b' = −2b + a, c' = −c/2: a = a0 e^{−t}, b = (b0 − a0) e^{−2t} + a0 e^{−t},
// c = c0 e^{−t/2}.
constexpr const char* kLinear = R"(
name = "linear3"
states = ["a", "b", "c"]
[dynamics]
a = "-a"
b = "-2*b + a"
c = "-0.5*c"
)";

// rtol 1e-9 / atol 1e-10 (OdeOptions defaults) over a few time constants.
constexpr double kOdeAccuracy = 1e-8;

TEST(Integrate, FollowsTheClosedFormAndLocatesEvents) {
  const TempModel file(kLinear);
  const ModelFile m = ModelFile::load(file.path());
  const System& s = m.stage(Stage::kPreFault);
  const Eigen::Vector3d x0(1.0, 3.0, -2.0);
  const double t = 2.0;
  const IntegrationEnd end = integrate(s, x0, 0.0, t, OdeOptions{});
  EXPECT_EQ(end.t, t);
  EXPECT_NEAR(end.x[0], std::exp(-t), kOdeAccuracy);
  EXPECT_NEAR(end.x[1], (3.0 - 1.0) * std::exp(-2 * t) + std::exp(-t), kOdeAccuracy);
  EXPECT_NEAR(end.x[2], -2.0 * std::exp(-t / 2), kOdeAccuracy);
  // a(t) = 0.5 at t = ln 2.
  const EventFn half = [](double, const StateRef& x) { return x[0] - 0.5; };
  const IntegrationEnd hit = integrate(s, x0, 0.0, t, OdeOptions{}, {half});
  EXPECT_EQ(hit.event, 0);
  EXPECT_NEAR(hit.t, std::log(2.0), kOdeAccuracy);
}

TEST(Integrate, RejectsBadInput) {
  const TempModel file(kLinear);
  const ModelFile m = ModelFile::load(file.path());
  const System& s = m.stage(Stage::kPreFault);
  const Eigen::Vector3d x0(1.0, 3.0, -2.0);
  for (double bad : {0.0, -1.0, kNan}) {
    for (double OdeOptions::*field : {&OdeOptions::rtol, &OdeOptions::atol, &OdeOptions::max_step,
                                      &OdeOptions::first_step, &OdeOptions::event_tol}) {
      OdeOptions o;
      o.*field = bad;
      test::expect_error([&] { integrate(s, x0, 0.0, 1.0, o); }, "ode.");
    }
    test::expect_error([&] { integrate(s, x0, 0.0, bad, OdeOptions{}); }, "time span");
  }
  test::expect_error([&] { integrate(s, Eigen::Vector2d(1, 2), 0.0, 1.0, OdeOptions{}); },
                     "3 states");
  test::expect_error([&] { integrate(s, Eigen::Vector3d(kNan, 0, 0), 0.0, 1.0, OdeOptions{}); },
                     "not finite");
  OdeOptions tiny;
  tiny.max_step = 1e-5;  // 6e6 steps of at most 1e-5 s in 60 s: over the budget
  test::expect_error([&] { integrate(s, x0, 0.0, 60.0, tiny); }, "budget");
  tiny.max_step = 1e-9;  // below kMinOdeMaxStep
  test::expect_error([&] { integrate(s, x0, 0.0, 60.0, tiny); }, "ode.max_step");
}

}  // namespace
}  // namespace lyapkit

// The Newton–Raphson load flow of networks/wscc9.m against the published WSCC 9-bus solution
// (Anderson & Fouad, Power System Control and Stability, Fig. 2.18).
#include "solvers/network/load_flow.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lib/units.h"
#include "solvers/network/case_file.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

using test::expect_error;

constexpr double kVoltageTolerance = 1e-3;   // p.u.; published to 3 decimals (±5e-4)
constexpr double kAngleToleranceDeg = 0.06;  // published to 0.1° (±0.05°)
constexpr double kPowerTolerance = 0.06;     // MW or Mvar; published to 0.1 (±0.05)

struct PublishedBus {
  int id;
  double vm, va_deg;
};

// Anderson & Fouad Fig. 2.18: |V| p.u. and angle degrees at buses 1..9.
const PublishedBus kPublished[] = {{1, 1.040, 0.0},  {2, 1.025, 9.3},  {3, 1.025, 4.7},
                                   {4, 1.026, -2.2}, {5, 0.996, -4.0}, {6, 1.013, -3.7},
                                   {7, 1.026, 3.7},  {8, 1.016, 0.7},  {9, 1.032, 2.0}};

Grid wscc9() { return make_grid(read_matpower_case(LYAPKIT_SOURCE_DIR "/networks/wscc9.m")); }

TEST(LoadFlow, ReproducesThePublishedWscc9BusVoltages) {
  const Grid grid = wscc9();
  const LoadFlowResult r = solve_load_flow(grid);
  EXPECT_LT(r.mismatch, 1e-9);
  for (const PublishedBus& bus : kPublished) {
    SCOPED_TRACE("bus " + std::to_string(bus.id));
    const int i = grid.index(bus.id);
    ASSERT_GE(i, 0);
    EXPECT_NEAR(std::abs(r.v[i]), bus.vm, kVoltageTolerance);
    EXPECT_NEAR(std::arg(r.v[i]) * 180.0 / kPi, bus.va_deg, kAngleToleranceDeg);
  }
}

TEST(LoadFlow, ReproducesThePublishedGeneration) {
  const Grid grid = wscc9();
  const LoadFlowResult r = solve_load_flow(grid);
  const double base = grid.base_mva;
  // G1 = 71.6 MW + j27.0 Mvar (slack); G2 Q = 6.7 Mvar, G3 Q = −10.9 Mvar (PV buses).
  EXPECT_NEAR(r.generation[grid.index(1)].real() * base, 71.6, kPowerTolerance);
  EXPECT_NEAR(r.generation[grid.index(1)].imag() * base, 27.0, kPowerTolerance);
  EXPECT_NEAR(r.generation[grid.index(2)].imag() * base, 6.7, kPowerTolerance);
  EXPECT_NEAR(r.generation[grid.index(3)].imag() * base, -10.9, kPowerTolerance);
}

TEST(LoadFlow, ConservesPowerAcrossTheNetwork) {
  // Independent check: total generation − total load = the losses I²R of the branches minus
  // the charging, computed branch by branch from the solved voltages.
  const Grid grid = wscc9();
  const LoadFlowResult r = solve_load_flow(grid);
  Complex balance = 0;
  for (size_t i = 0; i < grid.nodes.size(); ++i) balance += r.generation[i] - grid.nodes[i].load;
  Complex losses = 0;
  for (const GridBranch& br : grid.branches) {
    const Complex vf = r.v[br.from] / br.tap, vt = r.v[br.to];
    const Complex series = (vf - vt) * br.y_series;
    losses += (vf - vt) * std::conj(series);
    losses += Complex(0, -br.b / 2) * (std::norm(vf) + std::norm(vt));
  }
  EXPECT_NEAR(balance.real(), losses.real(), 1e-9);
  EXPECT_NEAR(balance.imag(), losses.imag(), 1e-9);
}

TEST(LoadFlow, SaysWhenThereIsNoOperatingPoint) {
  Grid grid = wscc9();
  for (GridNode& n : grid.nodes) n.load *= 10.0;  // ten times the load: far past the nose
  expect_error([&] { solve_load_flow(grid); }, "load flow did not converge");
}

TEST(LoadFlow, OptionsValidateThemselves) {
  LoadFlowOptions o;
  o.tolerance = 0;
  expect_error([&] { o.validate("load flow"); }, "tolerance must be in (0, 1) p.u.");
  o = {};
  o.max_iterations = 0;
  expect_error([&] { o.validate("load flow"); }, "max_iterations must be 1..1000");
}

}  // namespace
}  // namespace lyapkit

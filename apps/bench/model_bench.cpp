// Timings of models as data: one right-hand-side call on the compiled expression tape against
// GiNaC substitution + evalf and against the built-in GFL model, Zubov's construction
// (symbolic/zubov.h) for n = 2 (the tridiagonal kernel) and n = 3, and the n-state critical
// level. Benchmarks only.
#include <benchmark/benchmark.h>

#include "apps/bench/fixtures.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "symbolic/dynamics.h"
#include "symbolic/zubov.h"

namespace {

using lyapkit::Stage;
using lyapkit::bench::model_file;

const lyapkit::ExpressionSystem& post_fault(const char* name) {
  return model_file(name).stage(Stage::kPostFault);
}

void rhs_on_tape(benchmark::State& state, const char* name) {
  const auto& s = post_fault(name);
  const Eigen::VectorXd x = model_file(name).scenario().post_fault_equilibrium().array() + 0.1;
  Eigen::VectorXd dx(s.dimension());
  for (auto _ : state) {
    s.rhs(x.data(), dx.data());
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_CAPTURE(rhs_on_tape, gfl_pll_lpf_3_states, "gfl_pll_lpf");
BENCHMARK_CAPTURE(rhs_on_tape, gfl_2_states, "gfl");
BENCHMARK_CAPTURE(rhs_on_tape, smib_one_axis_4_states, "smib_one_axis");

void rhs_by_evalf(benchmark::State& state, const char* name) {
  const auto& s = post_fault(name);
  const Eigen::VectorXd x = model_file(name).scenario().post_fault_equilibrium().array() + 0.1;
  for (auto _ : state) benchmark::DoNotOptimize(s.rhs_by_evalf(x));
}
BENCHMARK_CAPTURE(rhs_by_evalf, gfl_pll_lpf_3_states, "gfl_pll_lpf")->Unit(benchmark::kMicrosecond);

void BM_BuiltInGflRhs(benchmark::State& state) {
  const lyapkit::GflModel& m = lyapkit::bench::builtin();
  const auto& stage = m.stage(Stage::kPostFault);
  const Eigen::Vector2d x(m.sep_delta() + 0.1, 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(stage.rhs(x));
}
BENCHMARK(BM_BuiltInGflRhs);

// Zubov options of degree M = range(0), exact (range(1) = 1) or double.
template <class Options>
Options from_args(const benchmark::State& state) {
  Options options;
  options.degree = static_cast<int>(state.range(0));
  options.arithmetic = state.range(1) ? lyapkit::Arithmetic::kExact : lyapkit::Arithmetic::kDouble;
  return options;
}

// The 3-state runs' φ: q = (1, 0, 0, 0.05, 0, 1).
lyapkit::ZubovOptions with_lpf_phi(lyapkit::ZubovOptions options) {
  options.q = {1.0, 0.0, 0.0, 0.05, 0.0, 1.0};
  return options;
}

// The 2-state runs' arguments: M = 16, double and exact.
void m16_double_and_exact(benchmark::internal::Benchmark* b) {
  b->ArgNames({"M", "exact"})->Args({16, 0})->Args({16, 1})->Unit(benchmark::kMillisecond);
}

// n = 3: the PLL with a low-pass filter, M = range(0), exact (range(1) = 1) or double.
void BM_ZubovN3(benchmark::State& state) {
  const lyapkit::ZubovOptions options = with_lpf_phi(from_args<lyapkit::ZubovOptions>(state));
  const auto system = model_file("gfl_pll_lpf").taylor({options.degree - 1});
  for (auto _ : state) benchmark::DoNotOptimize(lyapkit::zubov(system, options));
}
BENCHMARK(BM_ZubovN3)
    ->ArgNames({"M", "exact"})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Args({16, 0})
    ->Unit(benchmark::kMillisecond);

// n = 2: Table VI's GFL at M = 16 (the tridiagonal kernel).
void BM_Zubov2(benchmark::State& state) {
  const lyapkit::GflModel& m = lyapkit::bench::builtin();
  const auto system = lyapkit::taylor_gfl(m.stage(Stage::kPostFault), m.sep_delta(), {15});
  const lyapkit::ZubovOptions options = from_args<lyapkit::ZubovOptions>(state);
  for (auto _ : state) benchmark::DoNotOptimize(lyapkit::zubov(system, options));
}
BENCHMARK(BM_Zubov2)->Apply(m16_double_and_exact);

// The 3-state critical level (default options: 2000 search and 8000 check directions) of the
// double M = 10 Zubov function.
void BM_CriticalLevelN3(benchmark::State& state) {
  const auto& file = model_file("gfl_pll_lpf");
  lyapkit::ZubovOptions options;
  options.degree = 10;
  options.arithmetic = lyapkit::Arithmetic::kDouble;
  const auto z = lyapkit::zubov(file.taylor({9}), with_lpf_phi(options));
  const auto f = lyapkit::shifted_field(file.stage(Stage::kPostFault),
                                        file.scenario().post_fault_equilibrium());
  for (auto _ : state)
    benchmark::DoNotOptimize(
        lyapkit::critical_level(z.V, f, lyapkit::CriticalLevelOptions::metric_rays()));
}
BENCHMARK(BM_CriticalLevelN3)->Unit(benchmark::kMillisecond);

// What `zubov --model gfl_pll_lpf --degree 10` computes (solvers/methods/zubov_lyapunov.h):
// Taylor data, zubov with the default φ, exact (range(0) = 1) or double, and the critical level.
void BM_ZubovLyapunovN3(benchmark::State& state) {
  const auto& file = model_file("gfl_pll_lpf");
  lyapkit::ZubovLyapunovOptions options;
  options.degree = 10;
  options.arithmetic = state.range(0) ? lyapkit::Arithmetic::kExact : lyapkit::Arithmetic::kDouble;
  for (auto _ : state)
    benchmark::DoNotOptimize(lyapkit::build_zubov_lyapunov(file.scenario(), options, "bench"));
}
BENCHMARK(BM_ZubovLyapunovN3)->ArgName("exact")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The 3-state Taylor expansion to order 9 (GiNaC series), for scale.
void BM_TaylorN3(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(model_file("gfl_pll_lpf").taylor({9}));
}
BENCHMARK(BM_TaylorN3)->Unit(benchmark::kMillisecond);

}  // namespace

// Timings of the Zubov path (SPEC §4) on Table VI: construction per degree in exact (CLN)
// and double arithmetic, the critical level, and the estimated CCT. Benchmarks only.
#include <benchmark/benchmark.h>

#include "apps/bench/fixtures.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"
#include "symbolic/dynamics.h"
#include "symbolic/zubov.h"

namespace {

using lyapkit::bench::builtin;
using lyapkit::bench::builtin_scenario;

lyapkit::ZubovResult build(int degree, lyapkit::Arithmetic arithmetic) {
  const auto system = lyapkit::taylor_gfl(builtin().stage(lyapkit::Stage::kPostFault),
                                          builtin().sep_delta(), {degree - 1});
  lyapkit::ZubovOptions options;
  options.degree = degree;
  options.arithmetic = arithmetic;
  return lyapkit::zubov(system, options);
}

void degrees(benchmark::internal::Benchmark* b) {
  b->ArgName("M")->DenseRange(4, 24, 4)->Unit(benchmark::kMillisecond);
}

void BM_ZubovExact(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(build(static_cast<int>(state.range(0)), lyapkit::Arithmetic::kExact));
}
BENCHMARK(BM_ZubovExact)->Apply(degrees);

void BM_ZubovDouble(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(build(static_cast<int>(state.range(0)), lyapkit::Arithmetic::kDouble));
}
BENCHMARK(BM_ZubovDouble)->Apply(degrees);

// Critical level (ray search, NLopt refinement, verification) of V^(16), on threads:1 and 2 (the
// default); CPU is the process's, both threads.
void BM_CriticalLevel(benchmark::State& state) {
  const auto V = build(16, lyapkit::Arithmetic::kDouble).V;
  const auto f = lyapkit::post_fault_field(builtin_scenario());
  lyapkit::CriticalLevelOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(lyapkit::critical_level(V, f, options));
}
BENCHMARK(BM_CriticalLevel)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// What `lyapkit zubov --degree 16` (exact) or `--double` computes: construction, level, eCCT
// and real CCT.
void pipeline(benchmark::State& state, lyapkit::Arithmetic arithmetic) {
  const auto f = lyapkit::post_fault_field(builtin_scenario());
  for (auto _ : state) {
    const auto V = build(16, arithmetic).V;
    const auto level = lyapkit::critical_level(V, f);
    const lyapkit::Polynomial2 V2 = lyapkit::dense2(V, "bench");  // as the built-in's eCCT
    benchmark::DoNotOptimize(lyapkit::ecct(
        builtin_scenario(),
        lyapkit::EcctRegion::level_crossing(
            [&V2](const lyapkit::Vec2& x) { return V2.value(x[0], x[1]); }, *level.c)));
  }
}

void BM_ZubovPipelineDouble(benchmark::State& state) {
  pipeline(state, lyapkit::Arithmetic::kDouble);
}
BENCHMARK(BM_ZubovPipelineDouble)->Unit(benchmark::kMillisecond);

void BM_ZubovPipelineExact(benchmark::State& state) {
  pipeline(state, lyapkit::Arithmetic::kExact);
}
BENCHMARK(BM_ZubovPipelineExact)->Unit(benchmark::kMillisecond);

}  // namespace

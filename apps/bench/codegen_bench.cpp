// Cost per call of the generated evaluator (SPEC §7): Zubov V^(16) headers written at build time
// by `lyapkit codegen --lang cpp` (apps/CMakeLists.txt): second-order Horner (the default) in
// double and float, plain nested Horner in double, the batch forms, the default (certified)
// is_inside and the sampled test of an --uncertified header, and the library's Polynomial2 loop.
// Compiled -O3 -march=native, as a controller's build for its own CPU would.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "lib/polynomial.h"
#include "lkbench_d.h"
#include "lkbench_f.h"
#include "lkbench_h.h"
#include "lkbench_s.h"

namespace {

using namespace lyapkit::generated;

constexpr int kStates = 1024;  // cycled through so that no call sees constant inputs

struct States {
  std::vector<double> delta, omega;
  std::vector<float> delta_f, omega_f;
  States() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> d(-2.5, 2.5), w(-20.0, 20.0);
    for (int k = 0; k < kStates; ++k) {
      delta.push_back(lkbench_d_sep_delta + d(rng));
      omega.push_back(w(rng));
      delta_f.push_back(static_cast<float>(delta.back()));
      omega_f.push_back(static_cast<float>(omega.back()));
    }
  }
};

const States& states() {
  static const States s;
  return s;
}

void BM_GeneratedValueDouble(benchmark::State& state) {
  const States& s = states();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lkbench_d_value(s.delta[k], s.omega[k]));
    k = (k + 1) & (kStates - 1);
  }
}
BENCHMARK(BM_GeneratedValueDouble);

void BM_GeneratedValueDoublePlainHorner(benchmark::State& state) {
  const States& s = states();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lkbench_h_value(s.delta[k], s.omega[k]));
    k = (k + 1) & (kStates - 1);
  }
}
BENCHMARK(BM_GeneratedValueDoublePlainHorner);

void BM_GeneratedGradientDouble(benchmark::State& state) {
  const States& s = states();
  size_t k = 0;
  double g[2];
  for (auto _ : state) {
    lkbench_d_gradient(s.delta[k], s.omega[k], g);
    benchmark::DoNotOptimize(g);
    benchmark::ClobberMemory();
    k = (k + 1) & (kStates - 1);
  }
}
BENCHMARK(BM_GeneratedGradientDouble);

void BM_GeneratedValueGradientDouble(benchmark::State& state) {
  const States& s = states();
  size_t k = 0;
  double g[2];
  for (auto _ : state) {
    benchmark::DoNotOptimize(lkbench_d_value_gradient(s.delta[k], s.omega[k], g));
    benchmark::DoNotOptimize(g);
    benchmark::ClobberMemory();
    k = (k + 1) & (kStates - 1);
  }
}
BENCHMARK(BM_GeneratedValueGradientDouble);

// The default header's decision: the range, the cell of the certified region, one V.
void BM_GeneratedIsInsideDouble(benchmark::State& state) {
  const States& s = states();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lkbench_d_is_inside(s.delta[k], s.omega[k]));
    k = (k + 1) & (kStates - 1);
  }
}
BENCHMARK(BM_GeneratedIsInsideDouble);

// `codegen --uncertified`: the sampled segment test (range test + 128 values of V).
void BM_GeneratedIsInsideSampledDouble(benchmark::State& state) {
  const States& s = states();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lkbench_s_is_inside_sampled(s.delta[k], s.omega[k]));
    k = (k + 1) & (kStates - 1);
  }
}
BENCHMARK(BM_GeneratedIsInsideSampledDouble);

// The batch forms over all kStates states per iteration; `per_state` is the time per state.
void BM_GeneratedValueBatchDouble(benchmark::State& state) {
  const States& s = states();
  std::vector<double> v(kStates);
  for (auto _ : state) {
    lkbench_d_value_batch(kStates, s.delta.data(), s.omega.data(), v.data());
    benchmark::DoNotOptimize(v.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_state"] = benchmark::Counter(
      kStates, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GeneratedValueBatchDouble);

void BM_GeneratedGradientBatchDouble(benchmark::State& state) {
  const States& s = states();
  std::vector<double> g1(kStates), g2(kStates);
  for (auto _ : state) {
    lkbench_d_gradient_batch(kStates, s.delta.data(), s.omega.data(), g1.data(), g2.data());
    benchmark::DoNotOptimize(g1.data());
    benchmark::DoNotOptimize(g2.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_state"] = benchmark::Counter(
      kStates, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GeneratedGradientBatchDouble);

void BM_GeneratedValueFloat(benchmark::State& state) {
  const States& s = states();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lkbench_f_value(s.delta_f[k], s.omega_f[k]));
    k = (k + 1) & (kStates - 1);
  }
}
BENCHMARK(BM_GeneratedValueFloat);

void BM_GeneratedGradientFloat(benchmark::State& state) {
  const States& s = states();
  size_t k = 0;
  float g[2];
  for (auto _ : state) {
    lkbench_f_gradient(s.delta_f[k], s.omega_f[k], g);
    benchmark::DoNotOptimize(g);
    benchmark::ClobberMemory();
    k = (k + 1) & (kStates - 1);
  }
}
BENCHMARK(BM_GeneratedGradientFloat);

// The library's Horner loop (Polynomial2::value) on a dense polynomial of the same degree and
// shape (terms of degree 2..16, random coefficients), for comparison.
void BM_LibraryPolynomialValue(benchmark::State& state) {
  lyapkit::Polynomial2 V(lkbench_d_degree);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> c(-1.0, 1.0);
  for (int d = 2; d <= V.degree(); ++d)
    for (int i = 0; i <= d; ++i) V.at(i, d - i) = c(rng) * 1e-3;
  const States& s = states();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(V.value(s.delta[k] - lkbench_d_sep_delta, s.omega[k]));
    k = (k + 1) & (kStates - 1);
  }
}
BENCHMARK(BM_LibraryPolynomialValue);

}  // namespace

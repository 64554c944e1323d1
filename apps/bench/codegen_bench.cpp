// Cost per call of the generated evaluator (SPEC §7): Zubov V^(16) headers written at build time
// by `lyapkit codegen --lang cpp` (apps/CMakeLists.txt): second-order Horner (the default) in
// double and float, plain nested Horner in double, the batch forms, the default (certified)
// is_inside and the sampled test of an --uncertified header, and the library's Polynomial2 loop.
// Compiled -O3 -march=native, as a controller's build for its own CPU would.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "lib/poly/polynomial2_internal.h"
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

// Registers NAME: per iteration, call(s, k) on the next of the kStates states k (cycled).
template <class Call>
void per_state(const char* name, Call call) {
  benchmark::RegisterBenchmark(name, [call](benchmark::State& state) mutable {
    const States& s = states();
    size_t k = 0;
    for (auto _ : state) {
      call(s, k);
      k = (k + 1) & (kStates - 1);
    }
  });
}

// Registers NAME: per iteration, call(s) on all kStates states (the batch forms); the counter
// "per_state" is the time per state.
template <class Call>
void all_states(const char* name, Call call) {
  benchmark::RegisterBenchmark(name, [call](benchmark::State& state) mutable {
    const States& s = states();
    for (auto _ : state) {
      call(s);
      benchmark::ClobberMemory();
    }
    state.counters["per_state"] = benchmark::Counter(
        kStates, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  });
}

// Registers NAME: F(delta, omega) of the next state per iteration (a double header's V or
// decision).
template <auto F>
void scalar(const char* name) {
  per_state(name,
            [](const States& s, size_t k) { benchmark::DoNotOptimize(F(s.delta[k], s.omega[k])); });
}

// A gradient call's output, kept from the optimiser.
template <class T>
void keep(const T (&g)[2]) {
  benchmark::DoNotOptimize(g);
  benchmark::ClobberMemory();
}

const bool kRegistered = [] {
  scalar<lkbench_d_value>("BM_GeneratedValueDouble");
  scalar<lkbench_h_value>("BM_GeneratedValueDoublePlainHorner");
  per_state("BM_GeneratedGradientDouble", [](const States& s, size_t k) {
    double g[2];
    lkbench_d_gradient(s.delta[k], s.omega[k], g);
    keep(g);
  });
  per_state("BM_GeneratedValueGradientDouble", [](const States& s, size_t k) {
    double g[2];
    benchmark::DoNotOptimize(lkbench_d_value_gradient(s.delta[k], s.omega[k], g));
    keep(g);
  });
  // The default header's decision: the range, the cell of the certified region, one V.
  scalar<lkbench_d_is_inside>("BM_GeneratedIsInsideDouble");
  // `codegen --uncertified`: the sampled segment test (range test + 128 values of V).
  scalar<lkbench_s_is_inside_sampled>("BM_GeneratedIsInsideSampledDouble");
  all_states("BM_GeneratedValueBatchDouble",
             [v = std::vector<double>(kStates)](const States& s) mutable {
               lkbench_d_value_batch(kStates, s.delta.data(), s.omega.data(), v.data());
               benchmark::DoNotOptimize(v.data());
             });
  all_states("BM_GeneratedGradientBatchDouble", [g1 = std::vector<double>(kStates),
                                                 g2 = std::vector<double>(kStates)](
                                                    const States& s) mutable {
    lkbench_d_gradient_batch(kStates, s.delta.data(), s.omega.data(), g1.data(), g2.data());
    benchmark::DoNotOptimize(g1.data());
    benchmark::DoNotOptimize(g2.data());
  });
  per_state("BM_GeneratedValueFloat", [](const States& s, size_t k) {
    benchmark::DoNotOptimize(lkbench_f_value(s.delta_f[k], s.omega_f[k]));
  });
  per_state("BM_GeneratedGradientFloat", [](const States& s, size_t k) {
    float g[2];
    lkbench_f_gradient(s.delta_f[k], s.omega_f[k], g);
    keep(g);
  });
  return true;
}();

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

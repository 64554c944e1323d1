// Timings of ATRM (SPEC §4, `lyapkit atrm`): the closed form of eq. (16) alone, and three
// expansions (degrees 4, 8, 12) with the t_s search and the final level checks; for n = 3 (the
// LPF PLL of models/gfl_pll_lpf.toml) the closed form and the model file's expansions. Benchmarks
// only: nothing here fails a build.
#include <benchmark/benchmark.h>

#include "apps/bench/fixtures.h"
#include "solvers/methods/atrm.h"
#include "symbolic/atrm.h"
#include "symbolic/dynamics.h"

namespace {

// Per iteration: B exactly at `degree` and its closed-form Solution from p0, then p(t) at the
// 100 times t = k·dt.
// p0 is the sound start xᵀPx (AᵀP + PA = −I) of the system's linear part.
void time_closed_form(benchmark::State& state, const lyapkit::TaylorSystem& system, int degree,
                      double dt) {
  const Eigen::MatrixXd A = system.linear_part();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(A.rows(), A.cols());
  const Eigen::VectorXd p0 = lyapkit::AtrmLayout(static_cast<int>(A.rows()), degree)
                                 .pack(lyapkit::quadratic_lyapunov(A, I));
  for (auto _ : state) {
    const lyapkit::AtrmMatrix B = lyapkit::atrm_matrix_exact(system, degree);
    const lyapkit::AtrmSolution sol(B, A, p0);
    double sum = 0;
    for (int k = 0; k < 100; ++k) sum += sol.coefficients(dt * k)[0];
    benchmark::DoNotOptimize(sum);
  }
}

// Per iteration: run(), its result kept.
template <class Run>
void time_runs(benchmark::State& state, Run run) {
  for (auto _ : state) {
    auto r = run();
    benchmark::DoNotOptimize(r);
  }
}

// The built-in's expansions 4, 8, 12.
lyapkit::AtrmOptions three_expansions() {
  lyapkit::AtrmOptions o;
  o.degrees = {4, 8, 12};
  return o;
}

// B exactly and its closed-form solution at degree range(0), then p(t) at 100 times.
void BM_AtrmClosedForm(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const lyapkit::StageModel stage =
      lyapkit::make_stage(lyapkit::Params{}, lyapkit::Stage::kPostFault);
  time_closed_form(state, lyapkit::taylor_gfl(stage, *stage.sep_delta(), {degree - 1}), degree,
                   0.002);
}
BENCHMARK(BM_AtrmClosedForm)
    ->ArgName("N")
    ->ArgsProduct({{4, 8, 12, 22}})
    ->Unit(benchmark::kMillisecond);

// Three expansions 4, 8, 12: closed forms, t_s searches, final checks and areas (no CCT).
void BM_AtrmThreeExpansions(benchmark::State& state) {
  const lyapkit::FaultScenario& scenario = lyapkit::bench::builtin_scenario();
  lyapkit::AtrmOptions o = three_expansions();
  o.estimate_cct = false;
  o.adaptive = state.range(0) != 0;
  time_runs(state, [&] { return lyapkit::atrm(scenario, o); });
}
BENCHMARK(BM_AtrmThreeExpansions)
    ->ArgName("adaptive")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

// The same with the estimated CCT of every expansion and the real CCT (what the CLI does).
void BM_AtrmThreeExpansionsWithCct(benchmark::State& state) {
  const lyapkit::FaultScenario& scenario = lyapkit::bench::builtin_scenario();
  const lyapkit::AtrmOptions o = three_expansions();
  time_runs(state, [&] { return lyapkit::atrm(scenario, o); });
}
BENCHMARK(BM_AtrmThreeExpansionsWithCct)->Unit(benchmark::kMillisecond);

// n = 3: B exactly and its closed form at degree range(0) (Taylor data given), then p(t) at 100
// times.
void BM_AtrmNClosedForm(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  time_closed_form(state, lyapkit::bench::model_file("gfl_pll_lpf").taylor({degree - 1}), degree,
                   0.0002);
}
BENCHMARK(BM_AtrmNClosedForm)
    ->ArgName("N")
    ->ArgsProduct({{4, 6, 8, 10, 14}})
    ->Unit(benchmark::kMillisecond);

// n = 3: atrm with the default expansions 4, 6, 8, 10 (Taylor expansion, closed forms, t_s
// searches, level checks) and the coverage of the reference domain, without eCCTs or the proof.
void BM_AtrmNDefaultExpansions(benchmark::State& state) {
  const lyapkit::ModelFile& model = lyapkit::bench::model_file("gfl_pll_lpf");
  lyapkit::AtrmOptions o;
  o.estimate_cct = false;
  o.certify = false;
  time_runs(state, [&] { return lyapkit::atrm(model.scenario(), o); });
}
BENCHMARK(BM_AtrmNDefaultExpansions)->Unit(benchmark::kMillisecond);

}  // namespace

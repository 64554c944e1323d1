// Timings of ATRM (SPEC §4, `lyapkit atrm`): the closed form of eq. (16) alone, and three
// expansions (degrees 4, 8, 12) with the t_s search and the final level checks; for n = 3 (the
// LPF PLL of models/gfl_pll_lpf.toml) the closed form and atrm_n's expansions. Benchmarks only:
// nothing here fails a build.
#include <benchmark/benchmark.h>

#include "lib/model.h"
#include "solvers/atrm.h"
#include "solvers/atrm_n.h"
#include "symbolic/atrm.h"
#include "symbolic/atrm_n.h"
#include "symbolic/dynamics.h"

namespace {

// B exactly and its closed-form solution at degree range(0), then p(t) at 100 times.
void BM_AtrmClosedForm(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const lyapkit::StageModel stage =
      lyapkit::make_stage(lyapkit::Params{}, lyapkit::Stage::kPostFault);
  const lyapkit::TaylorSystem system = lyapkit::taylor_gfl(stage, *stage.sep_delta(), {degree - 1});
  const Eigen::Matrix2d A = system.linear_part();
  const Eigen::VectorXd p0 =
      lyapkit::atrm_pack(lyapkit::quadratic_lyapunov(A, Eigen::Matrix2d::Identity()), degree);
  for (auto _ : state) {
    const lyapkit::AtrmMatrix B = lyapkit::atrm_matrix_exact(system, degree);
    const lyapkit::AtrmSolution sol(B, A, p0);
    double sum = 0;
    for (int k = 0; k < 100; ++k) sum += sol.coefficients(0.002 * k)[0];
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_AtrmClosedForm)
    ->ArgName("N")
    ->Arg(4)
    ->Arg(8)
    ->Arg(12)
    ->Arg(22)
    ->Unit(benchmark::kMillisecond);

// Three expansions 4, 8, 12: closed forms, t_s searches, final checks and areas (no CCT).
void BM_AtrmThreeExpansions(benchmark::State& state) {
  const lyapkit::GflModel model{lyapkit::Params{}};
  lyapkit::AtrmOptions o;
  o.degrees = {4, 8, 12};
  o.estimate_cct = false;
  o.adaptive = state.range(0) != 0;
  for (auto _ : state) {
    lyapkit::AtrmResult r = lyapkit::atrm(model, o);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_AtrmThreeExpansions)
    ->ArgName("adaptive")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

// The same with the estimated CCT of every expansion and the real CCT (what the CLI does).
void BM_AtrmThreeExpansionsWithCct(benchmark::State& state) {
  const lyapkit::GflModel model{lyapkit::Params{}};
  lyapkit::AtrmOptions o;
  o.degrees = {4, 8, 12};
  for (auto _ : state) {
    lyapkit::AtrmResult r = lyapkit::atrm(model, o);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_AtrmThreeExpansionsWithCct)->Unit(benchmark::kMillisecond);

lyapkit::ModelFile lpf_model() {
  return lyapkit::ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/gfl_pll_lpf.toml");
}

// n = 3: B exactly and its closed form at degree range(0) (Taylor data given), then p(t) at 100
// times.
void BM_AtrmNClosedForm(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const lyapkit::TaylorSystemN system = lpf_model().taylor({degree - 1});
  const Eigen::MatrixXd A = system.linear_part();
  const lyapkit::AtrmLayoutN layout(3, degree);
  const Eigen::VectorXd p0 =
      layout.pack(lyapkit::quadratic_lyapunov_n(A, Eigen::MatrixXd::Identity(3, 3)));
  for (auto _ : state) {
    const lyapkit::AtrmMatrix B = lyapkit::atrm_matrix_exact(system, degree);
    const lyapkit::AtrmSolutionN sol(B, A, p0);
    double sum = 0;
    for (int k = 0; k < 100; ++k) sum += sol.coefficients(0.0002 * k)[0];
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_AtrmNClosedForm)
    ->ArgName("N")
    ->Arg(4)
    ->Arg(6)
    ->Arg(8)
    ->Arg(10)
    ->Arg(14)
    ->Unit(benchmark::kMillisecond);

// n = 3: atrm_n with the default expansions 4, 6, 8, 10 (Taylor expansion, closed forms, t_s
// searches, level checks), without eCCTs.
void BM_AtrmNDefaultExpansions(benchmark::State& state) {
  const lyapkit::ModelFile model = lpf_model();
  lyapkit::AtrmNOptions o;
  o.estimate_cct = false;
  for (auto _ : state) {
    lyapkit::AtrmNResult r = lyapkit::atrm_n(model, o);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_AtrmNDefaultExpansions)->Unit(benchmark::kMillisecond);

}  // namespace

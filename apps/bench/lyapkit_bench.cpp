// Timings of the numerical kernels behind `lyapkit sd` and `lyapkit cct` on Table VI
// (SPEC §1-3). Benchmarks only: nothing here fails a build.
#include <benchmark/benchmark.h>

#include "apps/bench/fixtures.h"
#include "solvers/domain/omega_cr.h"
#include "solvers/domain/trm.h"
#include "solvers/flow/cct.h"
#include "solvers/flow/classify.h"

namespace {

// Table VI with X_c = range(0) / 100 p.u. (benchmark arguments are integers).
lyapkit::GflModel model_with_xc(const benchmark::State& state) {
  lyapkit::Params params;
  params.Xc = static_cast<double>(state.range(0)) / 100.0;
  return lyapkit::GflModel(params);
}

// The paper's three grid strengths, X_c = 0.24, 0.36, 0.6 p.u. (SPEC §1).
void grid_strengths(benchmark::internal::Benchmark* b) {
  b->ArgName("Xc_x100")->Arg(24)->Arg(36)->Arg(60)->Unit(benchmark::kMillisecond);
}

// TRM boundary: the four stable-manifold branches of the neighbouring UEPs.
void BM_Trm(benchmark::State& state) {
  const lyapkit::FaultScenario scenario = lyapkit::gfl_scenario(model_with_xc(state));
  for (auto _ : state) {
    lyapkit::StabilityDomain domain = lyapkit::trm(scenario);
    benchmark::DoNotOptimize(domain);
  }
}
BENCHMARK(BM_Trm)->Apply(grid_strengths);

// What `lyapkit sd` computes: TRM, then ω_cr from the domain's slices, then its area.
void BM_TrmWithOmegaCr(benchmark::State& state) {
  const lyapkit::FaultScenario scenario = lyapkit::gfl_scenario(model_with_xc(state));
  for (auto _ : state) {
    const lyapkit::StabilityDomain domain = lyapkit::trm(scenario);
    lyapkit::OmegaCrResult cr = lyapkit::omega_cr(domain);
    double area = domain.area();
    benchmark::DoNotOptimize(cr);
    benchmark::DoNotOptimize(area);
  }
}
BENCHMARK(BM_TrmWithOmegaCr)->Apply(grid_strengths);

// Real CCT for R_f = 1 ohm: forward scan and the full bisection to the default tolerance.
void BM_RealCct(benchmark::State& state) {
  const lyapkit::FaultScenario& scenario = lyapkit::bench::builtin_scenario();
  for (auto _ : state) {
    lyapkit::CctResult r = lyapkit::real_cct(scenario);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_RealCct)->Unit(benchmark::kMillisecond);

// One post-fault classification from the state at clearing after range(0) ms of fault
// (200 ms settles on the SEP, 250 ms loses synchronism; the paper's CCT is 223.5 ms).
void BM_Classify(benchmark::State& state) {
  const lyapkit::FaultScenario& scenario = lyapkit::bench::builtin_scenario();
  const double t_c = static_cast<double>(state.range(0)) / 1000.0;
  const Eigen::VectorXd x0 = lyapkit::clearing_state(scenario, t_c);
  const lyapkit::System& post = scenario.stage(lyapkit::Stage::kPostFault);
  bool settled = false;
  for (auto _ : state) {
    lyapkit::Outcome outcome = lyapkit::classify(post, scenario.post_fault_equilibrium(), x0);
    settled = outcome.settled;
    benchmark::DoNotOptimize(outcome);
  }
  state.SetLabel(settled ? "settles" : "LOS");
}
BENCHMARK(BM_Classify)->ArgName("tc_ms")->Arg(200)->Arg(250)->Unit(benchmark::kMicrosecond);

}  // namespace

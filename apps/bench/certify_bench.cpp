// Timings of certified regions (solvers/certify/certify.h, issue 11) on Table VI, Zubov M = 16,
// φ = (1, 0, 0.05): one proof at the default level (the acceptance certificate), certify() with
// the level search, and what `lyapkit certify --method zubov --degree 16 --phi 1,0,0.05` does
// (V and its verified level built, the search, the eCCT; default threads; the target: < 2 s
// wall); what `lyapkit zubov --degree 16 --json` does with its certificate (< 2 s wall); one
// proof of the model file models/smib.toml at its default level (solvers/certify/certify.h).
#include <benchmark/benchmark.h>

#include "apps/bench/fixtures.h"
#include "solvers/certify/certify.h"
#include "solvers/methods/certify_method.h"
#include "solvers/methods/zubov_assessment.h"
#include "solvers/methods/zubov_lyapunov.h"

namespace {

using lyapkit::bench::builtin_scenario;

const lyapkit::ZubovLyapunov& candidate() {
  static const lyapkit::ZubovLyapunov z =
      lyapkit::build_zubov_lyapunov(builtin_scenario(), lyapkit::ZubovLyapunovOptions{}, "bench");
  return z;
}

// state.range(0): threads (CertifyOptions::threads).
void run(benchmark::State& state, bool search) {
  lyapkit::CertifyOptions o;
  o.search = search;
  o.threads = static_cast<int>(state.range(0));
  o.estimate_cct = false;
  long boxes = 0;
  const lyapkit::FaultScenario& scenario = builtin_scenario();
  const lyapkit::Polynomial V = candidate().zu.V;
  for (auto _ : state) {
    const lyapkit::CertifyResult r = lyapkit::certify(scenario, V, *candidate().level.c, o);
    if (!r.certified) state.SkipWithError("not certified");
    boxes = r.best.boxes;
    benchmark::DoNotOptimize(r);
  }
  state.counters["boxes"] = static_cast<double>(boxes);
}

// 1 and 2 threads, wall time.
void one_and_two_threads(benchmark::internal::Benchmark* b) {
  b->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
}

void BM_CertifyZubov16Proof(benchmark::State& state) { run(state, false); }
BENCHMARK(BM_CertifyZubov16Proof)->Apply(one_and_two_threads)->Iterations(3);

void BM_CertifyZubov16WithLevelSearch(benchmark::State& state) { run(state, true); }
BENCHMARK(BM_CertifyZubov16WithLevelSearch)->Apply(one_and_two_threads)->Iterations(1);

void BM_CertifyZubov16Command(benchmark::State& state) {
  long boxes = 0;
  for (auto _ : state) {
    const lyapkit::CertifiedCandidate z = lyapkit::certify_zubov(
        builtin_scenario(), lyapkit::ZubovLyapunovOptions{}, lyapkit::CertifyOptions{});
    if (!z.result.certified || !z.result.ecct) state.SkipWithError("not certified");
    boxes = z.result.best.boxes;
    benchmark::DoNotOptimize(z);
  }
  state.counters["boxes"] = static_cast<double>(boxes);
}
BENCHMARK(BM_CertifyZubov16Command)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

// What `lyapkit zubov --degree 16 --json` does since its figures are the certified level's
// (solvers/methods/zubov_assessment.h): the exact domain's area (coverage), V^(16) and its sampled
// level, the certificate with its level search, and eCCT, area and coverage at both levels. The
// target: < 2 s wall.
void BM_ZubovWithCertificateCommand(benchmark::State& state) {
  for (auto _ : state) {
    const lyapkit::FaultScenario& scenario = builtin_scenario();
    lyapkit::ZubovAssessmentOptions options;
    options.exact = lyapkit::exact_domain_area(scenario);
    const lyapkit::ZubovLyapunov z =
        lyapkit::build_zubov_lyapunov(scenario, lyapkit::ZubovLyapunovOptions{}, "bench");
    const lyapkit::ZubovAssessment a = lyapkit::assess_zubov(scenario, z, options);
    if (!a.certified || !a.certified->e->ecct) state.SkipWithError("not certified");
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_ZubovWithCertificateCommand)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

void BM_CertifySmibModelFileProof(benchmark::State& state) {
  const lyapkit::ModelFile& model = lyapkit::bench::model_file("smib");
  static const lyapkit::ZubovLyapunov z =
      lyapkit::build_zubov_lyapunov(model.scenario(), lyapkit::ZubovLyapunovOptions{}, "bench");
  lyapkit::CertifyOptions o;
  o.search = false;
  o.estimate_cct = false;
  long boxes = 0;
  for (auto _ : state) {
    const lyapkit::CertifyResult r = lyapkit::certify(model.scenario(), z.zu.V, *z.level.c, o);
    if (!r.certified) state.SkipWithError("not certified");
    boxes = r.proof.boxes;
    benchmark::DoNotOptimize(r);
  }
  state.counters["boxes"] = static_cast<double>(boxes);
}
BENCHMARK(BM_CertifySmibModelFileProof)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

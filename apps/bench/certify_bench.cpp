// Timings of certified regions (solvers/certify.h, issue 11) on Table VI, Zubov M = 16,
// φ = (1, 0, 0.05): one proof at the default level (the acceptance certificate), and the whole
// `certify` run with the level search. Benchmarks only; the target is < 2 s for the first.
#include <benchmark/benchmark.h>

#include "solvers/certify.h"
#include "solvers/zubov_lyapunov.h"

namespace {

const lyapkit::GflModel& model() {
  static const lyapkit::GflModel m{lyapkit::Params{}};
  return m;
}

const lyapkit::ZubovLyapunov& candidate() {
  static const lyapkit::ZubovLyapunov z =
      lyapkit::build_zubov_lyapunov(model(), lyapkit::ZubovLyapunovOptions{}, "bench");
  return z;
}

void run(benchmark::State& state, bool search) {
  lyapkit::CertifyOptions o;
  o.search = search;
  o.estimate_cct = false;
  long boxes = 0;
  for (auto _ : state) {
    const lyapkit::CertifyResult r =
        lyapkit::certify(model(), candidate().zu.V, *candidate().level.c, o);
    if (!r.certified) state.SkipWithError("not certified");
    boxes = r.best.boxes;
    benchmark::DoNotOptimize(r);
  }
  state.counters["boxes"] = static_cast<double>(boxes);
}

void BM_CertifyZubov16Proof(benchmark::State& state) { run(state, false); }
BENCHMARK(BM_CertifyZubov16Proof)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_CertifyZubov16WithLevelSearch(benchmark::State& state) { run(state, true); }
BENCHMARK(BM_CertifyZubov16WithLevelSearch)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

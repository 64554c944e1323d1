// Latency of the explorer's /api/zubov (issue 13) against a `lyapkit serve` child process, for
// M = 8, 16, 20, 24 on Table VI, with the exact construction (the CLI's default) and the double one
// the page asks for (`double`, the CLI's --double): cold (a query never asked before at a
// parameter point visited before, as after a slider move: fork, construction, level, eCCT, area,
// region; the exact domain's area is the one recorded for the point), first visit (a new
// parameter point: the exact domain's area too) and cached (the same query again).
// Benchmarks only.
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>

#include "apps/explorer/serve_process.h"

namespace {

lyapkit::explorer::ServeProcess& server() {
  static lyapkit::explorer::ServeProcess s(LYAPKIT_BIN);
  if (s.port() == 0) throw std::runtime_error("explorer_bench: lyapkit serve did not start");
  return s;
}

// The page's query for degree M (range 0) in exact (range 1 = 0) or double (1) arithmetic. A
// different fault resistance per variant is a new query at the same parameter point (the
// post-fault domain does not depend on it); a different X_c, with `new_point`, a new point.
std::string zubov_query(const benchmark::State& state, int variant, bool new_point = false) {
  return "/api/zubov?degree=" + std::to_string(state.range(0)) +
         "&phi=1,0,0.05&rf=" + std::to_string(1.0 + 1e-6 * variant) +
         (new_point ? "&set=Xc=" + std::to_string(0.36 + 1e-6 * variant) : "") +
         (state.range(1) ? "&double=" : "");
}

void get(httplib::Client& client, const std::string& query, benchmark::State& state) {
  const auto res = client.Get(query);
  if (!res || res->status != 200) state.SkipWithError("the request failed");
}

// The page's queries, M = 8, 16, 20, 24 in exact and double arithmetic; wall time.
void page_queries(benchmark::internal::Benchmark* b) {
  b->ArgNames({"M", "double"})
      ->ArgsProduct({{8, 16, 20, 24}, {0, 1}})
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

// A query never asked before per iteration (the caller's `variant` counts them): at the
// parameter point visited before, or with `new_point` at a new one.
void new_queries(benchmark::State& state, int& variant, bool new_point) {
  auto client = server().client();
  for (auto _ : state) get(client, zubov_query(state, ++variant, new_point), state);
}

void BM_ApiZubovCold(benchmark::State& state) {
  static int variant = 0;
  new_queries(state, variant, false);
}
BENCHMARK(BM_ApiZubovCold)->Apply(page_queries)->Iterations(5);

void BM_ApiZubovFirstVisit(benchmark::State& state) {
  static int variant = 0;
  new_queries(state, variant, true);
}
BENCHMARK(BM_ApiZubovFirstVisit)->Apply(page_queries)->Iterations(5);

void BM_ApiZubovCached(benchmark::State& state) {
  auto client = server().client();
  const std::string query = zubov_query(state, 0);
  get(client, query, state);  // computed once, before the timing
  for (auto _ : state) get(client, query, state);
}
BENCHMARK(BM_ApiZubovCached)->Apply(page_queries);

}  // namespace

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

void BM_ApiZubovCold(benchmark::State& state) {
  auto client = server().client();
  static int variant = 0;
  for (auto _ : state) get(client, zubov_query(state, ++variant), state);
}
BENCHMARK(BM_ApiZubovCold)
    ->ArgNames({"M", "double"})
    ->ArgsProduct({{8, 16, 20, 24}, {0, 1}})
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_ApiZubovFirstVisit(benchmark::State& state) {
  auto client = server().client();
  static int variant = 0;
  for (auto _ : state) get(client, zubov_query(state, ++variant, true), state);
}
BENCHMARK(BM_ApiZubovFirstVisit)
    ->ArgNames({"M", "double"})
    ->ArgsProduct({{8, 16, 20, 24}, {0, 1}})
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_ApiZubovCached(benchmark::State& state) {
  auto client = server().client();
  const std::string query = zubov_query(state, 0);
  get(client, query, state);  // computed once, before the timing
  for (auto _ : state) get(client, query, state);
}
BENCHMARK(BM_ApiZubovCached)
    ->ArgNames({"M", "double"})
    ->ArgsProduct({{8, 16, 20, 24}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

// Timings of the multi-machine case (SPEC §6, `lyapkit network`): the WSCC 9-bus load flow, and
// one 5 s phasor simulation with the fault at bus 7 and each reset control (target: < 0.5 s).
// Benchmarks only: nothing here fails a build.
#include <benchmark/benchmark.h>

#include "solvers/network/case_file.h"
#include "solvers/network/multi_machine.h"

namespace {

const lyapkit::PowerCase& wscc9() {
  static const lyapkit::PowerCase pc =
      lyapkit::read_matpower_case(LYAPKIT_SOURCE_DIR "/networks/wscc9.m");
  return pc;
}

// Case file to initialised study: network modification, Newton–Raphson load flow, machines.
void BM_NetworkStudy(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(lyapkit::prepare_study(wscc9(), {}));
}
BENCHMARK(BM_NetworkStudy)->Unit(benchmark::kMicrosecond);

// One 5 s simulation (dt = 1e-4 s, RK4, one sparse solve per derivative evaluation).
void BM_NetworkSimulation5s(benchmark::State& state) {
  const lyapkit::StudyOptions so;
  const lyapkit::NetworkStudy study = lyapkit::prepare_study(wscc9(), so);
  lyapkit::MultiMachineOptions mo;
  mo.reset.mode = static_cast<lyapkit::ResetMode>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(lyapkit::simulate_multi_machine(study, mo));
  state.SetLabel(lyapkit::reset_mode_name(mo.reset.mode));
}
BENCHMARK(BM_NetworkSimulation5s)
    ->Arg(static_cast<int>(lyapkit::ResetMode::kNone))
    ->Arg(static_cast<int>(lyapkit::ResetMode::kOmegaDelta))
    ->Unit(benchmark::kMillisecond);

}  // namespace

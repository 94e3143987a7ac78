// The C++ side of the Python module's overhead (issue 17): what wip.rh() and wip.simulate() compute,
// called directly; python/bench/overhead.py times the Python calls with the same inputs.
// Run: build/bench/python_overhead_benchmark, then PYTHONPATH=build/python python3 python/bench/overhead.py
#include <benchmark/benchmark.h>

#include "wip/linearize.h"
#include "wip/routh_hurwitz.h"
#include "wip/simulate.h"

namespace {

// wip rh's work at the defaults (the paper's PID gains on flat ground): linearization, Routh
// array, closed-form conditions.
void BM_Rh(benchmark::State& state) {
  const wip::Model m(wip::Params(10.0, 0.2), wip::Preset::kPaper);
  const wip::Controller c = wip::ControllerWith(wip::kPaperPidGains);
  for (auto _ : state) {
    const wip::Linearization l = wip::Linearize(m, c);
    benchmark::DoNotOptimize(wip::RouthHurwitz(l.coefficients));
    benchmark::DoNotOptimize(wip::PidStabilityConditions(m, c.gains));
  }
}
BENCHMARK(BM_Rh);

// wip simulate's defaults: alpha0 = 0.5, tau = 20, dopri5, rtol 1e-10; dt_out as the argument.
void BM_Trajectory(benchmark::State& state) {
  const wip::Model m(wip::Params(10.0, 0.2), wip::Preset::kPaper);
  const wip::Controller c = wip::ControllerWith(wip::kPaperPdGains);
  wip::SimulateOptions o;
  o.dt_out = state.range(0) == 0 ? 0.0 : 0.01;
  const wip::State initial{0.5, 0.0, 0.0, 0.0, 0.0};
  for (auto _ : state) benchmark::DoNotOptimize(wip::Simulate(m, c, initial, o));
}
BENCHMARK(BM_Trajectory)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();

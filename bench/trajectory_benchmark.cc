// One right-hand-side evaluation and one adaptive trajectory, the library against the hand loop.
// Run: build/bench/trajectory_benchmark (see README, "Benchmarks").
#include <benchmark/benchmark.h>

#include "hand_loop.h"
#include "wip/dynamics.h"
#include "wip/simulate.h"

namespace {

using wip::Controller;
using wip::Model;

const Model& PaperFlat() {
  static const Model m(wip::Params(10.0, 0.2), wip::Preset::kPaper);
  return m;
}

Controller Pd() {
  Controller c;
  c.gains = {1.5, 0.05, 0.0, 0.0};
  return c;
}

void BM_LibraryFullRhs(benchmark::State& state) {
  const wip::Flow flow = wip::Flow::Of(PaperFlat(), Pd());
  std::array<double, 5> y{0.3, -0.2, 1.0, 0.5, 0.1}, f{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(y);
    wip::FullRhs(flow, y.data(), f.data());
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_LibraryFullRhs);

void BM_HandFullRhs(benchmark::State& state) {
  std::array<double, 5> y{0.3, -0.2, 1.0, 0.5, 0.1}, f{};
  volatile double v_zeta = 10.0, v_rho = 0.2, v_k1 = 1.5, v_k2 = 0.05;
  const double zeta = v_zeta, rho = v_rho, k1 = v_k1, k2 = v_k2;
  for (auto _ : state) {
    benchmark::DoNotOptimize(y);
    wip::bench::HandRhs(zeta, rho, k1, k2, y.data(), f.data());
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_HandFullRhs);

// The acceptance trajectory: PD from alpha = 0.5 over tau = 20 at rtol 1e-10 (the default).
void BM_LibraryTrajectory(benchmark::State& state) {
  const Controller c = Pd();
  wip::SimulateOptions o;
  o.tau_end = 20.0;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  wip::State s0;
  s0.alpha = 0.5;
  long evaluations = 0;
  for (auto _ : state) {
    const auto s = wip::Simulate(PaperFlat(), c, s0, o);
    evaluations = s.rhs_evaluations;
    benchmark::DoNotOptimize(s.final.alpha);
  }
  state.counters["rhs_evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_LibraryTrajectory)->Unit(benchmark::kMicrosecond);

// Parameters are run-time values, as in any real program (a literal zeta would let the compiler
// fold divisions that no user's loop could fold).
struct RuntimeParams {
  double zeta = 10.0, rho = 0.2, k1 = 1.5, k2 = 0.05;
};
RuntimeParams Runtime() {
  volatile double zeta = 10.0, rho = 0.2, k1 = 1.5, k2 = 0.05;
  return {zeta, rho, k1, k2};
}

void BM_HandLoopTrajectory(benchmark::State& state) {
  long evaluations = 0;
  const RuntimeParams p = Runtime();
  for (auto _ : state) {
    const auto r = wip::bench::HandDopri5<5>(
        [&p](const double* y, double* f) { wip::bench::HandRhs(p.zeta, p.rho, p.k1, p.k2, y, f); },
        {0.5, 0.0, 0.0, 0.0, 0.0}, 20.0, 1e-10, 1e-12);
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r.y[0]);
  }
  state.counters["rhs_evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_HandLoopTrajectory)->Unit(benchmark::kMicrosecond);

// The hand loop driving the library's right-hand side: separates the cost of the equations from
// the cost of the stepping machinery.
void BM_HandLoopLibraryRhs(benchmark::State& state) {
  const wip::Flow flow = wip::Flow::Of(PaperFlat(), Pd());
  for (auto _ : state) {
    const auto r = wip::bench::HandDopri5<5>(
        [&flow](const double* y, double* f) { wip::FullRhs(flow, y, f); },
        {0.5, 0.0, 0.0, 0.0, 0.0}, 20.0, 1e-10, 1e-12);
    benchmark::DoNotOptimize(r.y[0]);
  }
}
BENCHMARK(BM_HandLoopLibraryRhs)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

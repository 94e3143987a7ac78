// The basin workload of `wip basin --grid 200x200 --alpha -1.5:1.5 --alpha-dot -1.5:1.5 --tau 200`
// at rtol 1e-8 (zeta = 10, rho = 0.2, k1 = 1.5, k2 = 0.05, flat ground): the library on 1 and 2
// threads against a minimal hand-written Dormand-Prince loop for the same equations; and the same
// grid under the digital controller (T = 0.05), the lanes against the scalar engine and a hand loop.
// The grid side is the benchmark argument (200 for the workload).
#include <benchmark/benchmark.h>

#include <cmath>

#include "../lib/src/ensemble/ensemble_testing.h"
#include "hand_loop.h"
#include "wip/basin.h"
#include "wip/ensemble.h"
#include "wip/stability_map.h"

namespace {

wip::BasinOptions Options(int n, int threads) {
  wip::BasinOptions o;
  o.alpha_points = o.alpha_dot_points = n;
  o.fate.tau_end = 200.0;
  o.fate.rtol = 1e-8;
  o.fate.atol = 1e-10;
  o.threads = threads;
  return o;
}

// The engines and instruction sets the third argument picks: 0 the scalar engine (libm), then the
// SIMD lanes on the machine's best instruction set, or forced to AVX-512, AVX2, SSE4, SSSE3, or
// Highway's one-lane scalar fallback (x86-64 baseline code: Highway 1.0 has no SSE2 target). The
// default build reaches them all by run-time dispatch; a set the machine lacks is skipped.
constexpr const char* kTargets[] = {"", "best", "avx512", "avx2", "sse4", "ssse3", "scalar"};

void BM_LibraryBasin(benchmark::State& state) {
  const wip::Model m(wip::Params(10.0, 0.2), wip::Preset::kPaper);
  wip::Controller c;
  c.gains = {1.5, 0.05, 0.0, 0.0};
  auto o = Options(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  o.exact = false;  // the grid alone: the exact boundary is BM_ExactBasin
  const int target = static_cast<int>(state.range(2));
  o.engine = target == 0 ? wip::Engine::kScalar : wip::Engine::kSimd;
  try {
    wip::detail::SetEnsembleTarget(target >= 2 ? kTargets[target] : "");
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  long caught = 0;
  for (auto _ : state) {
    const auto s = wip::Basin(m, c, o);
    caught = s.caught;
  }
  wip::detail::SetEnsembleTarget("");
  state.SetLabel(target == 0 ? "scalar engine" : std::string("simd ") + kTargets[target]);
  state.counters["caught"] = static_cast<double>(caught);
}
BENCHMARK(BM_LibraryBasin)
    ->ArgsProduct({{50, 200}, {1, 2}, {0, 1}})
    ->Args({200, 1, 2})->Args({200, 1, 3})->Args({200, 1, 4})->Args({200, 1, 5})->Args({200, 1, 6})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// Issue 14's map workload: a 20 x 20 basin-area map over (k1, k3) of the PID flow, 100 x 100
// basins (tau 200, rtol 1e-8) at every point (the flow is 3-D: no exact basin, every point a
// grid), on the scalar engine or the SIMD lanes, 1 or 2 threads.
void BM_BasinAreaMap(benchmark::State& state) {
  const wip::Model m(wip::Params(10.0, 0.2), wip::Preset::kPaper);
  wip::Controller c;
  c.gains = {1.5, 0.2, 0.05, 0.0};
  wip::MapOptions o;
  o.x = {wip::Parameter::kK1, 1.3, 3.0, 20};
  o.y = {wip::Parameter::kK3, 0.01, 0.3, 20};
  o.metric = wip::MapMetric::kBasinArea;
  o.basin = Options(100, 1);
  o.basin.engine = state.range(1) == 0 ? wip::Engine::kScalar : wip::Engine::kSimd;
  o.threads = static_cast<int>(state.range(0));
  double total = 0.0;
  for (auto _ : state) {
    const auto s = wip::StabilityMap(m, c, o);
    total = 0.0;
    for (double a : s.basin_area) total += a;
  }
  state.SetLabel(state.range(1) == 0 ? "scalar" : "simd");
  state.counters["area_sum"] = total;
}
BENCHMARK(BM_BasinAreaMap)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)
    ->UseRealTime()->Iterations(1);

// The exact damped basin's boundary (stable manifolds, Green's theorem) for the same window.
void BM_ExactBasin(benchmark::State& state) {
  const wip::Model m(wip::Params(10.0, 0.2), wip::Preset::kPaper);
  wip::Controller c;
  c.gains = {1.5, 0.05, 0.0, 0.0};
  const auto o = Options(200, 1);
  double area = 0.0;
  for (auto _ : state) area = wip::ExactBasin(m, c, o).area;
  state.counters["area"] = area;
}
BENCHMARK(BM_ExactBasin)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_HandLoopBasin(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  // Run-time parameters, as in any real program (read through volatile so the compiler cannot fold
  // them into constants).
  volatile double v_zeta = 10.0, v_rho = 0.2, v_k1 = 1.5, v_k2 = 0.05;
  const double zeta = v_zeta, rho = v_rho, k1 = v_k1, k2 = v_k2;
  long caught = 0;
  for (auto _ : state) {
    caught = 0;
    for (int row = 0; row < n; ++row) {
      for (int col = 0; col < n; ++col) {
        const double a0 = -1.5 + 3.0 * (col + 0.5) / n, ad0 = -1.5 + 3.0 * (row + 0.5) / n;
        bool is_caught = false;
        auto stop = [&](const std::array<double, 2>& y) {
          if (!(std::fabs(y[0]) < M_PI / 2)) return true;
          if (y[0] * y[0] + y[1] * y[1] < 1e-6) return is_caught = true;
          return false;
        };
        wip::bench::HandDopri5<2>(
            [&](const double* y, double* f) { wip::bench::HandReducedRhs(zeta, rho, k1, k2, y, f); },
            {a0, ad0}, 200.0, 1e-8, 1e-10, 1e-2, stop);
        caught += is_caught;
      }
    }
  }
  state.counters["caught"] = static_cast<double>(caught);
}
BENCHMARK(BM_HandLoopBasin)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond)->UseRealTime()
    ->Iterations(1);

// Issue 27's sampled workload: W1 (200 x 200, tau 200, rtol 1e-8) under the digital PD law at
// T = 0.05 with no delay, on one thread: the scalar engine (0) or the SIMD lanes (1).
void BM_SampledBasin(benchmark::State& state) {
  const wip::Model m(wip::Params(10.0, 0.2), wip::Preset::kPaper);
  wip::Controller c;
  c.gains = {1.5, 0.05, 0.0, 0.0};
  auto o = Options(static_cast<int>(state.range(0)), 1);
  o.digital.sample_period = 0.05;
  o.engine = state.range(1) == 0 ? wip::Engine::kScalar : wip::Engine::kSimd;
  long caught = 0;
  for (auto _ : state) caught = wip::Basin(m, c, o).caught;
  state.SetLabel(state.range(1) == 0 ? "scalar engine" : "simd");
  state.counters["caught"] = static_cast<double>(caught);
}
BENCHMARK(BM_SampledBasin)->ArgsProduct({{50, 200}, {0, 1}})->Unit(benchmark::kMillisecond)
    ->UseRealTime()->Iterations(1);

// The same by hand: each trajectory integrated period by period under the command held from its
// sample (the hand Dormand-Prince loop restarted at each instant), caught or fallen at step ends.
void BM_HandLoopSampledBasin(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  volatile double v_zeta = 10.0, v_rho = 0.2, v_k1 = 1.5, v_k2 = 0.05, v_T = 0.05;
  const double zeta = v_zeta, rho = v_rho, k1 = v_k1, k2 = v_k2, T = v_T;
  long caught = 0;
  for (auto _ : state) {
    caught = 0;
    for (int row = 0; row < n; ++row) {
      for (int col = 0; col < n; ++col) {
        std::array<double, 2> y = {-1.5 + 3.0 * (col + 0.5) / n, -1.5 + 3.0 * (row + 0.5) / n};
        bool done = false;
        for (int k = 0; k * T < 200.0 && !done; ++k) {
          const double u = k1 * y[0] + k2 * y[1];  // the command of this sample, held
          auto stop = [&](const std::array<double, 2>& x) {
            if (!(std::fabs(x[0]) < M_PI / 2)) return done = true;
            if (x[0] * x[0] + x[1] * x[1] < 1e-6) return done = true, caught += 1, true;
            return false;
          };
          y = wip::bench::HandDopri5<2>(
                  [&](const double* x, double* f) {
                    const double s = std::sin(x[0]), co = std::cos(x[0]);
                    const double fa = co / rho + rho * (1.0 + 2.0 / zeta);
                    f[0] = x[1];
                    f[1] = ((zeta + 2.0) * s - zeta * x[1] * x[1] * s * co - 2.0 * fa * u) /
                           (2.0 + zeta * s * s);
                  },
                  y, T, 1e-8, 1e-10, T, stop)
                  .y;
        }
      }
    }
  }
  state.counters["caught"] = static_cast<double>(caught);
}
BENCHMARK(BM_HandLoopSampledBasin)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();

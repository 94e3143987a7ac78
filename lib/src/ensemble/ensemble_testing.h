// The ensemble engine's hooks for its tests and benchmarks (tests/ensemble_test.cc,
// bench/basin_benchmark.cc), a private header: not installed with ensemble.h.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "wip/control.h"
#include "wip/ensemble.h"
#include "wip/model.h"
#include "wip/simulate.h"

namespace wip {

// One attempted step of a trajectory: where it started, its size, whether it was accepted.
struct StepRecord {
  double t = 0.0, dt = 0.0;
  bool accepted = false;
};

namespace detail {
// How the trajectory of initial[0] is batched (tests): with initial[1..] in full batches of lanes,
// alone in a one-lane batch of the same instruction set (the same vector math), or on libm.
enum class Batching { kLanes, kOneLane, kLibm };
// The fates of `initial` under a batching, and the attempted steps of initial[0].
std::vector<FateResult> ClassifyEnsembleTraced(const Model& model, const Controller& controller,
                                               const std::vector<std::array<double, 2>>& initial,
                                               const FateOptions& options, Batching batching,
                                               std::vector<StepRecord>* trace);
// alpha'' of the reduced flow at each (alpha, alpha', A) evaluated on the SIMD lanes.
std::vector<double> EnsembleAlphaDdot(const Model& model, const Controller& controller,
                                      const std::vector<std::array<double, 3>>& states);
// Restricts the SIMD engine to one instruction set ("avx512", "avx2", "sse4", "ssse3", or a
// portable fallback, "emu128" or "scalar": GCC 12 builds "scalar") or lifts the restriction (""):
// for benchmarks and tests on one machine. Refuses (invalid_argument "simd") a name that is unknown
// or not supported here, keeping the restriction in force. Process-wide and not thread-safe: not
// while an ensemble runs.
void SetEnsembleTarget(const std::string& name);
}  // namespace detail

}  // namespace wip

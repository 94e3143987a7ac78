// The ensemble engine: the fates of many initial states of the reduced flow at once, one trajectory
// per SIMD lane (Highway, dispatched at run time to the best instruction set of the machine: SSE4,
// AVX2, AVX-512), each lane with its own adaptive step, masked accept/reject and classification,
// and refilled from the work list as soon as it is decided. Basin, StabilityMap's basin-area metric
// and tuning's basin objective run on it; ClassifyInitialState is the scalar reference it agrees
// with (same steps up to the last bits of the vector sin, cos and pow).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "wip/control.h"
#include "wip/enum_names.h"
#include "wip/model.h"
#include "wip/simulate.h"

namespace wip {

// Which engine classifies an ensemble: the SIMD lanes, or the scalar engine on libm one trajectory
// at a time (the reference; the same loop on double).
enum class Engine { kSimd, kScalar };
// "ensemble" is CLI.md's name for the lanes (the one printed); "simd", round 2's, is an alias.
inline constexpr EnumName<Engine> kEngineNames[] = {
    {Engine::kSimd, "ensemble"},
    {Engine::kScalar, "scalar"},
    {Engine::kSimd, "simd"},
};
std::string_view ToString(Engine engine);

// The fates of (alpha0, alpha0') for each initial state, in order, by the criteria of
// ClassifyInitialState (straight rigid path; options.target_alpha is the equilibrium that catches).
// Runs on the calling thread; callers split larger ensembles over threads (ParallelFor).
std::vector<FateResult> ClassifyEnsemble(const Model& model, const Controller& controller,
                                         const std::vector<std::array<double, 2>>& initial,
                                         const FateOptions& options, Engine engine = Engine::kSimd);

// The instruction set the SIMD engine runs on here ("AVX3" is AVX-512, "AVX2", "SSE4", "SSSE3",
// "SCALAR" for Highway's portable fallback), and its lanes of double.
std::string EnsembleTarget();
int EnsembleLanes();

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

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
#include "wip/digital.h"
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

// The fates under the digital controller (digital.h's semantics; T = 0: the continuous law above):
// every lane holds its command between instants and stops exactly at its sampling instants k T and
// landing instants k T + D (each trajectory in its own time from 0), its reduced (alpha, alpha')
// state integrated under the held torque, the integral, filter and previous angle being the
// controller's (lib/src/ensemble/sampled.h). The digital controller is validated with the gains.
std::vector<FateResult> ClassifyEnsemble(const Model& model, const Controller& controller,
                                         const DigitalController& digital,
                                         const std::vector<std::array<double, 2>>& initial,
                                         const FateOptions& options, Engine engine = Engine::kSimd);

// The instruction set the SIMD engine runs on here ("AVX3" is AVX-512, "AVX2", "SSE4", "SSSE3",
// "SCALAR" for Highway's portable fallback), and its lanes of double.
std::string EnsembleTarget();
int EnsembleLanes();

}  // namespace wip

#include "wip/ensemble.h"

#include <cctype>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../lib/src/ensemble/ensemble_testing.h"
#include "test_utilities/controllers.h"
#include "test_utilities/reference.h"
#include "wip/basin.h"
#include "wip/dynamics.h"
#include "wip/error.h"

namespace wip {
namespace {

using testing::Pd;
using testing::Pid;

const Params kParams(reference::kZeta, reference::kRho);

// The W1 fate settings of issue 14: tau 200, rtol 1e-8 (atol 1e-10), the upright as target.
FateOptions W1Fate() {
  FateOptions o;
  o.tau_end = 200.0;
  o.rtol = 1e-8;
  return o;
}

// n x n cell centres of the W1 window [-1.5, 1.5]^2.
std::vector<std::array<double, 2>> Cells(int n) {
  std::vector<std::array<double, 2>> cells;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) cells.push_back({-1.5 + 3.0 * (i + 0.5) / n, -1.5 + 3.0 * (j + 0.5) / n});
  return cells;
}

void ExpectSameResults(const std::vector<FateResult>& a, const std::vector<FateResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].fate, b[i].fate) << "cell " << i;
    ASSERT_EQ(a[i].tau, b[i].tau) << "cell " << i;
    ASSERT_EQ(a[i].steps, b[i].steps) << "cell " << i;
    ASSERT_EQ(a[i].rhs_evaluations, b[i].rhs_evaluations) << "cell " << i;
  }
}

// The cases the tests run both engines on: W1 (caught and fell), a horizon of tau 3 (most cells
// undecided, the last step clipped to the end), an incline, PID, and a stiff law whose steps
// shrink to the underflow rule.
struct Case {
  Model model;
  Controller controller;
  FateOptions fate;
};
std::vector<Case> Cases() {
  const Model flat(kParams, Preset::kPaper), incline(kParams, Preset::kPaper, Incline{0.2});
  FateOptions short_horizon = W1Fate();
  short_horizon.tau_end = 3.0;
  FateOptions tight = W1Fate();
  tight.rtol = 1e-15;
  tight.atol = 1e-300;
  tight.tau_end = 5.0;
  return {{flat, Pd(1.5, 0.05), W1Fate()},       {flat, Pid(1.5, 0.2, 0.05), W1Fate()},
          {flat, Pd(1.5, 0.05), short_horizon},  {incline, Pd(1.5, 0.05), W1Fate()},
          {flat, Pd(-1e4, -100.0), tight}};
}

TEST(Ensemble, OnLibmTheMaskedLoopDecidesExactlyAsTheScalarEngine) {
  // The ensemble loop on double is detail::Integrate's loop (adaptive.h) under masks: every cell
  // has the fate, decision time, steps and evaluations of ClassifyInitialState, to the last bit.
  const std::vector<std::array<double, 2>> cells = Cells(30);
  std::array<long, 3> fates{};
  for (const Case& k : Cases()) {
    std::vector<FateResult> scalar;
    for (const auto& x : cells) scalar.push_back(ClassifyInitialState(k.model, k.controller, x[0], x[1], k.fate));
    ExpectSameResults(ClassifyEnsemble(k.model, k.controller, cells, k.fate, Engine::kScalar), scalar);
    for (const FateResult& r : scalar) ++fates[static_cast<int>(r.fate)];
  }
  for (long f : fates) EXPECT_GT(f, 100);  // caught, fell and undecided cells all compared
}

TEST(Ensemble, ALaneOfAFullBatchIsBitIdenticalToAOneLaneBatch) {
  // Lanes do not see each other: a trajectory batched with others (and refilled lanes beside it)
  // takes the very steps it takes alone in a one-lane batch of the same vector math.
  for (const Case& k : Cases()) {
    const std::vector<std::array<double, 2>> cells = Cells(20);
    std::vector<StepRecord> batched, alone;
    const auto a = detail::ClassifyEnsembleTraced(k.model, k.controller, cells, k.fate, detail::Batching::kLanes, &batched);
    const auto b = detail::ClassifyEnsembleTraced(k.model, k.controller, cells, k.fate, detail::Batching::kOneLane, &alone);
    ExpectSameResults(a, b);
    ASSERT_EQ(batched.size(), alone.size());
    for (size_t i = 0; i < batched.size(); ++i) {
      EXPECT_EQ(batched[i].t, alone[i].t);
      EXPECT_EQ(batched[i].dt, alone[i].dt);
      EXPECT_EQ(batched[i].accepted, alone[i].accepted);
    }
  }
}

TEST(Ensemble, AnEmptyEnsembleHasNoFates) {
  const Model m(kParams, Preset::kPaper);
  for (auto batching : {detail::Batching::kLanes, detail::Batching::kOneLane, detail::Batching::kLibm}) {
    EXPECT_TRUE(detail::ClassifyEnsembleTraced(m, Pd(1.5, 0.05), {}, W1Fate(), batching, nullptr).empty());
  }
}

TEST(Ensemble, AgainstLibmALaneTakesTheSameStepsWithSizesWithinTenToTheMinusSeven) {
  // The vector sin, cos, exp and log differ from libm's in the last bits. The step sequence of a
  // trajectory (accepted and rejected) is the same; the sizes are not equal to 1e-12 (issue 14's
  // figure): the error estimate dt sum (b_i - b*_i) k_i cancels its terms to ~1e-8 of their size,
  // so a last-bit difference in the k_i moves it by ~1e-7 relative and dt = 0.9 dt err^(-1/5) by
  // ~3e-8 (measured: 3.1e-8 at the second step from (0.3, 0), 4e-10 elsewhere).
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(1.5, 0.05);
  const std::vector<std::array<double, 2>> starts{{0.3, 0.0}, {-0.9, 0.7}, {1.2, -1.3}, {0.05, 1.0}};
  for (const auto& x0 : starts) {
    std::vector<StepRecord> lanes, libm;
    const auto a = detail::ClassifyEnsembleTraced(m, c, {x0}, W1Fate(), detail::Batching::kLanes, &lanes);
    const auto b = detail::ClassifyEnsembleTraced(m, c, {x0}, W1Fate(), detail::Batching::kLibm, &libm);
    EXPECT_EQ(a[0].fate, b[0].fate);
    EXPECT_EQ(a[0].steps, b[0].steps);
    EXPECT_NEAR(a[0].tau, b[0].tau, 1e-9 * b[0].tau);
    ASSERT_EQ(lanes.size(), libm.size()) << x0[0] << ", " << x0[1];
    double worst = 0.0;
    for (size_t i = 0; i < lanes.size(); ++i) {
      ASSERT_EQ(lanes[i].accepted, libm[i].accepted) << "attempt " << i;
      worst = std::max(worst, std::fabs(lanes[i].dt - libm[i].dt) / libm[i].dt);
    }
    EXPECT_LE(worst, 1e-7) << x0[0] << ", " << x0[1] << ": " << lanes.size() << " attempts";
    EXPECT_GT(lanes.size(), 40u);
  }
}

TEST(Ensemble, W1IsClassifiedAsByTheScalarEngineExceptAtTheBoundary) {
  // Issue 14: the 200 x 200 basin (tau 200, rtol 1e-8) through the SIMD lanes and the scalar
  // engine. A cell could differ only where its trajectory ends within the tolerance of the
  // boundary; on this grid none does (measured: 0 of 40000 cells differ), so every cell's fate
  // must be the scalar engine's and the counts with it. A tolerance here once allowed 40 cells,
  // which hid any lane error that flips fewer.
  const Model m(kParams, Preset::kPaper);
  BasinOptions o;
#if defined(__SANITIZE_ADDRESS__)
  o.alpha_points = o.alpha_dot_points = 80;  // the instrumented lanes are not inlined: slow
#else
  o.alpha_points = o.alpha_dot_points = 200;
#endif
  o.fate = W1Fate();
  o.exact = false;
  const BasinSummary simd = Basin(m, Pd(1.5, 0.05), o);
  o.engine = Engine::kScalar;
  const BasinSummary scalar = Basin(m, Pd(1.5, 0.05), o);
  ASSERT_EQ(simd.fates.size(), scalar.fates.size());
  long differ = 0;
  for (size_t i = 0; i < simd.fates.size(); ++i) {
    if (simd.fates[i] != scalar.fates[i] && differ++ < 5) ADD_FAILURE() << "cell " << i << " differs";
  }
  EXPECT_EQ(differ, 0) << "cells classified differently";
  EXPECT_EQ(simd.caught, scalar.caught);
  EXPECT_EQ(simd.fell, scalar.fell);
  EXPECT_GT(simd.caught, 0);
  EXPECT_GT(simd.fell, 0);
}

TEST(Ensemble, EveryInstructionSetOfTheMachineClassifiesAlike) {
  // The default build dispatches at run time; each instruction set the machine has, forced in
  // turn, classifies a 60 x 60 W1 grid exactly as the scalar engine does (no cell of it ends
  // within the tolerance of the boundary: measured 0 differing cells on AVX3, AVX2, SSE4, SSSE3
  // and the scalar target, where 4 were allowed).
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(1.5, 0.05);
  const std::vector<std::array<double, 2>> cells = Cells(60);
  const auto scalar = ClassifyEnsemble(m, c, cells, W1Fate(), Engine::kScalar);
  int tried = 0;
  for (const char* target : {"avx512", "avx2", "sse4", "ssse3", "emu128", "scalar"}) {
    try {
      detail::SetEnsembleTarget(target);
    } catch (const invalid_argument&) {
      continue;  // not on this machine
    }
    ++tried;
    std::string upper(target);
    for (char& ch : upper) ch = static_cast<char>(std::toupper(ch));
    EXPECT_EQ(EnsembleTarget(), upper == "AVX512" ? "AVX3" : upper);  // the restriction took effect
    EXPECT_THROW(detail::SetEnsembleTarget("neon"), invalid_argument);
    EXPECT_EQ(EnsembleTarget(), upper == "AVX512" ? "AVX3" : upper);  // and a refusal kept it
    const auto lanes = ClassifyEnsemble(m, c, cells, W1Fate(), Engine::kSimd);
    ASSERT_EQ(lanes.size(), scalar.size());
    long differ = 0;
    for (size_t i = 0; i < cells.size(); ++i) differ += lanes[i].fate != scalar[i].fate;
    EXPECT_EQ(differ, 0) << target << " (" << EnsembleTarget() << ", " << EnsembleLanes() << " lanes)";
  }
  detail::SetEnsembleTarget("");
#if defined(__SANITIZE_ADDRESS__)
  EXPECT_GE(tried, 1);  // that build has the baseline instruction set only
#else
  EXPECT_GE(tried, 2);  // any x86-64 machine has SSSE3 and SSE4 besides its best
#endif
}

TEST(Ensemble, TheLanesRightHandSideIsTheLibrarysTemplatedFlow) {
  // dynamics.h's ReducedAlphaDdot instantiated on the lanes: the same values as on double up to
  // the vector sin and cos (a few ulp), on flat ground, an incline, with PID and a torque limit.
  Controller saturated = Pid(1.5, 0.2, 0.05);
  saturated.torque_limit = 0.3;
  const Model flat(kParams, Preset::kPhysical), incline(kParams, Preset::kPaper, Incline{0.3});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (const auto& [model, c] : {std::pair{flat, Pid(1.5, 0.2, 0.05)}, std::pair{incline, Pd(1.5, 0.05)},
                                 std::pair{flat, saturated}}) {
    std::vector<std::array<double, 3>> states(101);
    for (auto& s : states) s = {u(rng), u(rng), u(rng)};
    const std::vector<double> lanes = detail::EnsembleAlphaDdot(model, c, states);
    bool clamped = false;
    for (size_t i = 0; i < states.size(); ++i) {
      const double scalar = ReducedAlphaDdot(model, c, states[i][0], states[i][1], states[i][2]);
      EXPECT_NEAR(lanes[i], scalar, 1e-14 * (1.0 + std::fabs(scalar))) << i;
      clamped |= std::fabs(Torque(c, states[i][0], states[i][1], states[i][2])) == 0.3;
    }
    if (c.torque_limit) {
      EXPECT_TRUE(clamped);
    }
  }
}

TEST(Ensemble, AnUnknownInstructionSetIsRefusedByName) {
  try {
    detail::SetEnsembleTarget("neon");
    FAIL() << "accepted";
  } catch (const invalid_argument& e) {
    EXPECT_EQ(e.field(), "simd");
    EXPECT_NE(std::string(e.what()).find("avx2"), std::string::npos);
  }
  EXPECT_FALSE(EnsembleTarget().empty());
  EXPECT_GE(EnsembleLanes(), 1);
}

TEST(Ensemble, ACurvedPathIsRefusedAsByTheScalarEngine) {
  const Model curve(kParams, Preset::kPaper, BumpsCurve(0.05, 2.0));
  EXPECT_THROW(ClassifyEnsemble(curve, Pd(1.5, 0.05), {{0.1, 0.0}}, W1Fate()), invalid_argument);
}

}  // namespace
}  // namespace wip

#include "wip/separatrix.h"

#include <array>
#include <cmath>

#include "test_utilities/golden.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/invariants.h"

namespace wip {
namespace {

using testing::GoldenSmooth;
using testing::PresetOfReference;

const Params kParams(reference::kZeta, reference::kRho);
constexpr double kAreaTol = 1e-8;  // golden areas: mpmath tanh-sinh at 30 digits

Gains P(double k1) { return {k1, 0.0, 0.0, 0.0}; }

// The two constructions agree and every traced point lies on the saddle's level.
void ExpectConstructionsAgree(const SeparatrixSummary& s) {
  EXPECT_NEAR(s.area_trajectory, s.area, kAreaTol);
  EXPECT_LT(s.level_drift, 1e-9);
  EXPECT_LT(s.agreement, 1e-8);
  EXPECT_GT(s.trajectory.size(), 100u);
}

TEST(Separatrix, FlatGroundHeteroclinicPairMatchesReference) {
  for (const char* name : {"P", "B"}) {
    for (const auto& c : GoldenSmooth()["horizontal_PD"][name]["cases"]) {
      if (!c.contains("separatrix")) continue;
      const auto& ref = c["separatrix"];
      const SeparatrixSummary s =
          TraceSeparatrix(Model(kParams, PresetOfReference(name)), P(c["k1"]));
      SCOPED_TRACE(::testing::Message() << name << " k1 " << c["k1"]);
      ASSERT_EQ(s.kind, SeparatrixKind::kHeteroclinic);
      EXPECT_NEAR(s.level, ref["E_separatrix"].get<double>(), 1e-10);
      EXPECT_NEAR(s.area, ref["area_quadrature"].get<double>(), kAreaTol);
      EXPECT_NEAR(s.alpha_dot_max, ref["max_abs_alphadot"].get<double>(), 1e-9);
      ASSERT_EQ(s.saddles.size(), 2u);
      EXPECT_NEAR(s.saddles[1], -s.saddles[0], 1e-12);  // symmetry alpha -> -alpha
      ExpectConstructionsAgree(s);
    }
  }
}

TEST(Separatrix, InclineSmallerHomoclinicLoopMatchesReference) {
  for (const char* name : {"P", "B"}) {
    const auto& block = GoldenSmooth()["inclined_PD"][name];
    for (const auto& c : block["cases"]) {
      if (!c.contains("separatrix")) continue;
      const auto& ref = c["separatrix"];
      const SeparatrixSummary s = TraceSeparatrix(
          Model(kParams, PresetOfReference(name), Incline{block["eps"].get<double>()}), P(c["k1"]));
      SCOPED_TRACE(::testing::Message() << name << " k1 " << c["k1"]);
      ASSERT_EQ(s.kind, SeparatrixKind::kHomoclinic);
      EXPECT_NEAR(s.level, ref["E_loop"].get<double>(), 1e-10);
      EXPECT_NEAR(s.saddles[0], ref["loop_saddle_alpha"].get<double>(), 1e-10);
      EXPECT_NEAR(s.center, ref["alpha_center"].get<double>(), 1e-10);
      EXPECT_NEAR(s.area, ref["area_quadrature"].get<double>(), kAreaTol);
      EXPECT_NEAR(s.alpha_dot_max, ref["max_abs_alphadot"].get<double>(), 1e-9);
      EXPECT_NEAR(s.alpha_range[0], ref["loop_alpha_range"][0].get<double>(), 1e-10);
      EXPECT_NEAR(s.alpha_range[1], ref["loop_alpha_range"][1].get<double>(), 1e-10);
      ExpectConstructionsAgree(s);
      // The other saddle's loop closes only outside (-pi, pi).
      const SeparatrixLoop& larger = s.loops[s.loops[0].bounds_region ? 1 : 0];
      EXPECT_TRUE(larger.closes);
      EXPECT_FALSE(larger.closes_in_range);
      EXPECT_NEAR(larger.turning_point, ref["larger_loop"]["turning_point"].get<double>(), 1e-9);
      EXPECT_NEAR(larger.area, ref["larger_loop"]["area_quadrature"].get<double>(), 1e-7);
    }
  }
}

TEST(Separatrix, AreaAgainstInclineMatchesTheReferenceTable) {
  // golden_smooth.json eps_table_k1_1p5.{P,B}.rows, B up to the saddle-node.
  for (const char* name : {"P", "B"}) {
    for (const auto& row : GoldenSmooth()["eps_table_k1_1p5"][name]["rows"]) {
      const double eps = row["eps"];
      const SeparatrixSummary s =
          TraceSeparatrix(Model(kParams, PresetOfReference(name), Incline{eps}), P(1.5));
      SCOPED_TRACE(::testing::Message() << name << " eps " << eps);
      ASSERT_TRUE(s.found());
      EXPECT_NEAR(s.area, row["area_quadrature"].get<double>(), kAreaTol);
      EXPECT_NEAR(s.level, row["E_loop"].get<double>(), 1e-10);
      EXPECT_NEAR(s.alpha_dot_max, row["max_abs_alphadot"].get<double>(), 1e-9);
    }
  }
}

TEST(Separatrix, EveryCurvePointLiesOnTheSaddlesLevel) {
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  const SeparatrixSummary s = TraceSeparatrix(m, P(1.5));
  for (const auto& p : s.curve) {
    EXPECT_NEAR(ConservationLaw(m, P(1.5), p[0], p[1]), s.level, 1e-11);
  }
}

TEST(Separatrix, NoneBelowTheThreshold) {
  const SeparatrixSummary s = TraceSeparatrix(Model(kParams, Preset::kPaper), P(0.3));
  EXPECT_FALSE(s.found());
  EXPECT_EQ(s.kind, SeparatrixKind::kNone);
  const SeparatrixSummary a = TraceSeparatrix(Model(kParams, Preset::kPhysical), P(1.5));
  EXPECT_FALSE(a.found());  // physical needs k1 > 4.84
}

TEST(StableBranch, ManySamplesAreThinnedAndTheGreenIntegralDoesNotDependOnThem) {
  // The Green integral is a state of the integration: sampled every 1e-5 (thinned to at most 2e5
  // samples, the spacing doubled) or every 1e-2, the branch takes the same steps and ends with
  // the same integral at the same escape.
  const Model m(kParams, Preset::kPaper);
  Controller c;
  c.gains = {1.5, 0.05, 0.0, 0.0};
  const double saddle = 0.8516558178612158;  // ERRATA.md 2.3: the paper's saddle at k1 = 1.5
  const std::array<double, 2> direction{-M_SQRT1_2, M_SQRT1_2};
  SeparatrixOptions fine, coarse;
  fine.sample_spacing = 1e-5;
  coarse.sample_spacing = 1e-2;
  const StableBranch a = TraceStableBranch(m, c, saddle, direction, {-1.6, 1.6}, 200.0, fine);
  const StableBranch b = TraceStableBranch(m, c, saddle, direction, {-1.6, 1.6}, 200.0, coarse);
  ASSERT_TRUE(a.escaped && b.escaped);
  EXPECT_GT(a.tau, 2.0);  // 2e5 samples of 1e-5
  EXPECT_EQ(a.tau, b.tau);
  EXPECT_EQ(a.green.back(), b.green.back());
  EXPECT_EQ(a.points.back(), b.points.back());
  EXPECT_LE(a.points.size(), 200003u);
  EXPECT_EQ(a.points.size(), a.green.size());
  for (size_t i = 1; i < a.points.size(); ++i) {
    ASSERT_LT(std::hypot(a.points[i][0] - a.points[i - 1][0], a.points[i][1] - a.points[i - 1][1]), 0.05) << i;
  }
}

}  // namespace
}  // namespace wip

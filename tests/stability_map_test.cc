#include "wip/stability_map.h"

#include <cmath>

#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/routh_hurwitz.h"

namespace wip {
namespace {

const Params kParams(reference::kZeta, reference::kRho);

MapOptions K2K3(int n) {
  MapOptions o;
  o.x = {Parameter::kK2, 0.01, 1.0, n};
  o.y = {Parameter::kK3, 0.01, 1.0, n};
  return o;
}

Controller Pid() {
  Controller c;
  c.gains = {1.5, 0.2, 0.05, 0.0};
  return c;
}

TEST(StabilityMap, TracedBoundaryIsTheExactK3MaxLine) {
  const Model m(kParams, Preset::kPaper);
  const MapSummary s = StabilityMap(m, Pid(), K2K3(41));
  ASSERT_GT(s.boundary.size(), 20u);
  for (const auto& p : s.boundary) {
    // k3 = k2 (k1 S - zeta/2 - 1) = 1.86 k2 (ERRATA row 51); the root finder is exact to 1e-9.
    EXPECT_NEAR(p[1], 1.86 * p[0], 1e-8) << p[0] << ", " << p[1];
  }
}

TEST(StabilityMap, HurwitzCellsAgreeWithTheClosedFormAndTheSpectralAbscissa) {
  const Model m(kParams, Preset::kPaper);
  const MapSummary s = StabilityMap(m, Pid(), K2K3(30));
  int stable = 0;
  for (size_t iy = 0; iy < s.ys.size(); ++iy) {
    for (size_t ix = 0; ix < s.xs.size(); ++ix) {
      const size_t k = iy * s.xs.size() + ix;
      const bool closed = PidStabilityConditions(m, {1.5, s.xs[ix], s.ys[iy], 0.0}).hurwitz;
      if (std::fabs(s.ys[iy] - 1.86 * s.xs[ix]) < 1e-9) continue;
      EXPECT_EQ(s.hurwitz[k] == 1, closed);
      EXPECT_EQ(s.spectral_abscissa[k] < 0, closed);
      stable += s.hurwitz[k];
    }
  }
  EXPECT_NEAR(s.stable_fraction, stable / 900.0, 1e-12);
}

TEST(StabilityMap, ResultsDoNotDependOnTheThreadCount) {
  const Model m(kParams, Preset::kPaper);
  MapOptions o = K2K3(20);
  o.threads = 1;
  const MapSummary a = StabilityMap(m, Pid(), o);
  o.threads = 2;
  const MapSummary b = StabilityMap(m, Pid(), o);
  EXPECT_EQ(a.spectral_abscissa, b.spectral_abscissa);
  EXPECT_EQ(a.hurwitz, b.hurwitz);
}

TEST(StabilityMap, DefaultsAreTheK2K3PlaneWithACoarseBasinPerPoint) {
  MapOptions o;
  o.metric = MapMetric::kBasinArea;
  EXPECT_NO_THROW(o.Validate());
  EXPECT_EQ(o.x.parameter, Parameter::kK2);
  EXPECT_EQ(o.y.parameter, Parameter::kK3);
  EXPECT_EQ(o.x.points, 100);
  EXPECT_EQ(o.y.points, 100);
  EXPECT_EQ(o.basin.alpha_points, 50);
  EXPECT_EQ(o.basin.alpha_dot_points, 50);
  EXPECT_EQ(o.basin.fate.tau_end, 200.0);
}

TEST(StabilityMap, OnFlatGroundWithPdTheBasinAreaIsTheExactBasinsWithinLTimesHOfAGrid) {
  const Model m(kParams, Preset::kPaper);
  Controller pd;
  pd.gains = {1.5, 0.05, 0.0, 0.0};
  // Issue 14: 20 map points over (k1, k2), each against a 200 x 200 grid of W1's fate (tau 200,
  // rtol 1e-8) on the ensemble engine: the grid's caught area is within L h of the exact one.
#if defined(__SANITIZE_ADDRESS__)
  const int n = 100, stride = 4;  // the instrumented engine is slow: 5 points of 100 x 100
#else
  const int n = 200, stride = 1;
#endif
  MapOptions o;
  o.x = {Parameter::kK1, 1.3, 3.0, 5};
  o.y = {Parameter::kK2, 0.03, 0.6, 4};
  o.metric = MapMetric::kBasinArea;
  const MapSummary s = StabilityMap(m, pd, o);
  EXPECT_EQ(s.basin_exact_points, 20);
  for (size_t k = 0; k < 20; k += stride) {
    Controller c = pd;
    c.gains.k1 = s.xs[k % 5];
    c.gains.k2 = s.ys[k / 5];
    BasinOptions bo = o.basin;
    bo.alpha_points = bo.alpha_dot_points = n;
    bo.fate.rtol = 1e-8;
    const BasinSummary b = Basin(m, c, bo);
    ASSERT_TRUE(b.exact) << b.exact_message;
    EXPECT_EQ(s.basin_area[k], b.exact_area);
    EXPECT_LE(std::fabs(b.caught_area - b.exact_area), b.grid_error_bound)
        << "k1 " << c.gains.k1 << ", k2 " << c.gains.k2 << ": grid " << b.caught_area;
  }
}

TEST(StabilityMap, TheExactBasinAreaAtAMapPointAgreesWithTheIndependentReferenceTo1e9) {
  // Issue 30: the map's exact areas are the Green integral carried with the manifolds, within
  // 1e-10 of tests/data/reference/exact_basin_area.py (the chords' shoelace was off by 2e-7, 5e-7).
  const Model m(kParams, Preset::kPaper);
  Controller pd;
  pd.gains = {1.5, 0.05, 0.0, 0.0};
  MapOptions o;
  o.x = {Parameter::kK1, 1.5, 2.5, 2};
  o.y = {Parameter::kK2, 0.05, 0.3, 2};
  o.metric = MapMetric::kBasinArea;
  const MapSummary s = StabilityMap(m, pd, o);
  ASSERT_EQ(s.basin_exact_points, 4);
  EXPECT_NEAR(s.basin_area[0], reference::kExactAreaW1, 1e-9);             // k1 1.5, k2 0.05
  EXPECT_NEAR(s.basin_area[3], reference::kExactAreaK1_2p5K2_0p3, 1e-9);  // k1 2.5, k2 0.3
}

TEST(StabilityMap, AxisSpecsAreValidated) {
  const MapAxis a = ParseMapAxis("x", "k1:0.5:3:11");
  EXPECT_EQ(a.parameter, Parameter::kK1);
  EXPECT_EQ(a.points, 11);
  EXPECT_INVALID_ARGUMENT(ParseMapAxis("x", "k1:0.5:3"), "x", "NAME:LO:HI:N");
  EXPECT_INVALID_ARGUMENT(ParseMapAxis("y", "k1:3:0.5:10"), "y", "NAME:LO:HI:N");
  EXPECT_INVALID_ARGUMENT(ParseMapAxis("x", "kk:0:1:10"), "x", "k1, k2");  // issue 12: names --x
  EXPECT_INVALID_ARGUMENT(ParseMapMetric("speed"), "metric", "spectral_abscissa");
}

}  // namespace
}  // namespace wip

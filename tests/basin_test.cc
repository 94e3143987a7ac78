#include "wip/basin.h"

#include <array>
#include <cmath>
#include <vector>

#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/invariants.h"
#include "wip/parse.h"
#include "wip/separatrix.h"
#include "wip/simulate.h"

namespace wip {
namespace {

using testing::Pd;

const Params kParams(reference::kZeta, reference::kRho);


// Points strictly inside the separatrix: the level set E = E_c + f (E_s - E_c), f < 1.
std::vector<std::array<double, 2>> InsidePoints(const Model& m, const Gains& g, double fraction) {
  const SeparatrixSummary s = TraceSeparatrix(m, g);
  const double e_center = ConservationLaw(m, g, s.center, 0.0);
  const double level = e_center + fraction * (s.level - e_center);
  std::vector<std::array<double, 2>> points;
  for (double a = s.alpha_range[0]; a <= s.alpha_range[1]; a += 0.02) {
    const double v = LevelSetSpeed(m, g, level, a);
    if (v >= 0) {
      points.push_back({a, v});
      points.push_back({a, -v});
    }
  }
  return points;
}

TEST(Basin, StatesInsideTheSeparatrixAreCaughtForPositiveK2) {
  // The paper's claim (sections 4-5): the conservation-law region is caught when k2 > 0.
  for (double eps : {0.0, 0.2}) {
    const Model m(kParams, Preset::kPaper, Incline{eps});
    const Controller c = Pd(1.5, 0.05);
    FateOptions o;
    o.tau_end = 400.0;
    o.target_alpha = NearestEquilibrium(m, c.gains);
    const auto points = InsidePoints(m, c.gains, 0.98);
    ASSERT_GT(points.size(), 20u);
    for (const auto& p : points) {
      EXPECT_EQ(ClassifyInitialState(m, c, p[0], p[1], o).fate, Fate::kCaught)
          << "eps " << eps << " at (" << p[0] << ", " << p[1] << ")";
    }
  }
}

TEST(Basin, WithoutDampingStatesJustInsideStayInsideAndJustOutsideFall) {
  const Model m(kParams, Preset::kPaper);
  const Gains g{1.5, 0.0, 0.0, 0.0};
  const SeparatrixSummary s = TraceSeparatrix(m, g);
  Controller c;
  c.gains = g;
  SimulateOptions o;
  o.method = Method::kRk78;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.tau_end = 200.0;
  o.dt_out = 0.1;
  State inside;
  inside.alpha_dot = 0.99 * s.alpha_dot_max;
  const SimulateSummary in = Simulate(m, c, inside, o);
  EXPECT_EQ(in.termination, Termination::kReachedEnd);
  for (const Sample& p : in.trajectory) {
    EXPECT_LT(std::fabs(p.state.alpha), s.saddles[1]);  // bounded by the saddles
  }
  State outside;
  outside.alpha_dot = 1.01 * s.alpha_dot_max;
  EXPECT_EQ(Simulate(m, c, outside, o).termination, Termination::kFell);
}

TEST(Basin, ResultsAreIdenticalForOneAndTwoThreads) {
  const Model m(kParams, Preset::kPaper);
  BasinOptions o;
  o.alpha_points = 24;
  o.alpha_dot_points = 20;
  o.fate.tau_end = 150.0;
  o.threads = 1;
  const BasinSummary one = Basin(m, Pd(1.5, 0.05), o);
  o.threads = 2;
  const BasinSummary two = Basin(m, Pd(1.5, 0.05), o);
  EXPECT_EQ(one.fates, two.fates);
  EXPECT_EQ(one.rhs_evaluations, two.rhs_evaluations);
  EXPECT_GT(one.caught, 0);
  EXPECT_GT(one.fell, 0);
}

TEST(Basin, EveryCellInsideTheSeparatrixIsCaught) {
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(1.5, 0.05);
  BasinOptions o;
  o.alpha_points = 30;
  o.alpha_dot_points = 30;
  o.fate.tau_end = 300.0;
  const BasinSummary s = Basin(m, c, o);
  const SeparatrixSummary sep = TraceSeparatrix(m, c.gains);
  EXPECT_NEAR(s.separatrix_area, sep.area, 1e-12);
  int inside = 0;
  for (int row = 0; row < o.alpha_dot_points; ++row) {
    for (int col = 0; col < o.alpha_points; ++col) {
      const double a = s.alphas[col], ad = s.alpha_dots[row];
      if (ConservationLaw(m, c.gains, a, ad) < sep.level && std::fabs(a) < sep.saddles[1]) {
        ++inside;
        EXPECT_EQ(s.at(row, col), Fate::kCaught) << a << ", " << ad;
      }
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GE(s.caught_area, 0.9 * sep.area);
}

// The W1 settings of issue 14 (tau 200, rtol 1e-8, the default window) at n x n cells.
BasinOptions W1Grid(int n) {
  BasinOptions o;
  o.alpha_points = o.alpha_dot_points = n;
  o.fate.tau_end = 200.0;
  o.fate.rtol = 1e-8;
  return o;
}

TEST(ExactBasin, GridsOf100To1000CellsAgreeWithTheExactAreaWithinLTimesH) {
  // |A_grid - A_exact| <= L h (issue 14 item 3); 1000^2 cells take 3 s on the ensemble engine's
  // lanes; the sanitizer build, whose engine is neither vectorised nor inlined, stops at 200^2.
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(1.5, 0.05);
#if defined(__SANITIZE_ADDRESS__)
  const std::vector<int> sizes = {100, 200};
#else
  const std::vector<int> sizes = {100, 200, 400, 1000};
#endif
  for (int n : sizes) {
    const BasinSummary s = Basin(m, c, W1Grid(n));
    ASSERT_TRUE(s.exact) << s.exact_message;
    EXPECT_GT(s.boundary_length, 1.0);
    EXPECT_NEAR(s.grid_error_bound, s.boundary_length * std::hypot(3.0 / n, 3.0 / n), 1e-12);
    EXPECT_LE(std::fabs(s.caught_area - s.exact_area), s.grid_error_bound)
        << n << ": grid " << s.caught_area << ", exact " << s.exact_area;
  }
}

struct ExactCase {
  const char* name;
  Model model;
  Controller controller;
  std::array<double, 4> window;  // alpha lo, hi, alpha' lo, hi
  double reference;
};

std::vector<ExactCase> ExactCases() {
  return {{"W1", Model(kParams, Preset::kPaper), Pd(1.5, 0.05), {-1.5, 1.5, -1.5, 1.5},
           reference::kExactAreaW1},
          {"k1 2.5, k2 0.3", Model(kParams, Preset::kPaper), Pd(2.5, 0.3), {-1.5, 1.5, -1.5, 1.5},
           reference::kExactAreaK1_2p5K2_0p3},
          {"incline 0.2", Model(kParams, Preset::kPaper, Incline{0.2}), Pd(1.5, 0.05),
           {-1.5, 1.5, -1.5, 1.5}, reference::kExactAreaIncline0p2},
          {"physical-l", Model(kParams, Preset::kPhysicalL), Pd(1.5, 0.1), {-1.2, 1.4, -2.0, 1.0},
           reference::kExactAreaPhysicalLAsym}};
}

BasinOptions CaseWindow(const ExactCase& c, double rtol) {
  BasinOptions o = W1Grid(10);
  o.alpha_lo = c.window[0];
  o.alpha_hi = c.window[1];
  o.alpha_dot_lo = c.window[2];
  o.alpha_dot_hi = c.window[3];
  o.fate.rtol = rtol;
  return o;
}

TEST(ExactBasin, AreaAgreesWithTheIndependentReferenceTo1e9AndItsErrorEstimateBoundsTheError) {
  // Issue 30: the chords' shoelace was off by 2e-7 to 7e-7 on these four; the Green integral
  // carried with the manifolds is within 1e-10 at the default rtol 1e-8 (manifolds at 1e-10).
  for (const ExactCase& c : ExactCases()) {
    const ExactBasinSummary e = ExactBasin(c.model, c.controller, CaseWindow(c, 1e-8));
    ASSERT_TRUE(e.closed) << c.name << ": " << e.message;
    EXPECT_NEAR(e.area, c.reference, 1e-9) << c.name;
    EXPECT_GE(e.area_error, std::fabs(e.area - c.reference)) << c.name;
    EXPECT_LT(e.area_error, 1e-8) << c.name;
  }
}

TEST(ExactBasin, AreaTightensWithTheGridsRtol) {
  // --rtol 1e-10 traces the manifolds at 1e-12: the area is within 1e-11 (measured <= 1.4e-12).
  for (const ExactCase& c : ExactCases()) {
    const ExactBasinSummary e = ExactBasin(c.model, c.controller, CaseWindow(c, 1e-10));
    ASSERT_TRUE(e.closed) << c.name << ": " << e.message;
    EXPECT_NEAR(e.area, c.reference, 1e-11) << c.name;
    EXPECT_GE(e.area_error, std::fabs(e.area - c.reference)) << c.name;
  }
}

TEST(ExactBasin, TheAreaIsPrintedToTheDigitsItsErrorLeavesCorrect) {
  // The last decimal d is the finest with error <= 10^-d / 2.
  EXPECT_EQ(FormatWithError(2.105671124, 3e-9), "2.10567112");
  EXPECT_EQ(FormatWithError(2.1056710773182594, 1.1e-10), "2.105671077");
  EXPECT_EQ(FormatWithError(2.1056710773182594, 4e-10), "2.105671077");
  EXPECT_EQ(FormatWithError(2.1056710773182594, 6e-10), "2.10567108");
  EXPECT_EQ(FormatWithError(6.87, 0.3), "7");
  EXPECT_EQ(FormatWithError(2.1056710773182594, 1e-30), "2.10567107731826");  // 15 digits at most
  EXPECT_EQ(FormatWithError(0.25, 0.0), "0.25");  // no estimate: the round-trip form
  ExactBasinSummary e;
  e.area = 2.1056710773182594;
  e.area_error = 1.1e-10;
  EXPECT_EQ(ExactAreaText(e), "2.105671077 +- 1e-10");
}

TEST(ExactBasin, ContainsTheSeparatrixRegionAndLiesInTheWindow) {
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(1.5, 0.05);
  const ExactBasinSummary e = ExactBasin(m, c, W1Grid(10));
  ASSERT_TRUE(e.closed) << e.message;
  EXPECT_EQ(e.saddles.size(), 2u);
  EXPECT_GT(e.area, TraceSeparatrix(m, c.gains).area);  // damping catches more than k2 = 0
  EXPECT_LT(e.area, 9.0);
}

TEST(ExactBasin, OnFlatGroundTheHalvesAlphaBelowAndAboveZeroAreEqual) {
  // The flat reduced flow is odd under (alpha, alpha') -> (-alpha, -alpha'), so is its basin: the
  // windows alpha < 0 and alpha > 0 hold equal areas, which add up to the whole window's.
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(1.5, 0.05);
  BasinOptions o = W1Grid(10);
  const ExactBasinSummary whole = ExactBasin(m, c, o);
  o.alpha_hi = 0.0;
  const ExactBasinSummary left = ExactBasin(m, c, o);
  o.alpha_lo = 0.0;
  o.alpha_hi = 1.5;
  const ExactBasinSummary right = ExactBasin(m, c, o);
  ASSERT_TRUE(whole.closed && left.closed && right.closed)
      << whole.message << " / " << left.message << " / " << right.message;
  EXPECT_NEAR(left.area, right.area, 1e-9);
  EXPECT_NEAR(left.area + right.area, whole.area, 1e-9);
  EXPECT_NEAR(whole.area, reference::kExactAreaW1, 1e-9);
}

TEST(ExactBasin, OnAnInclineOnlyTheLowerSaddleBoundsAndTheGridAgreesWithinLTimesH) {
  // At eps = 0.2 the higher saddle's inward branch crosses over the lower saddle and falls: only
  // the lower saddle's stable manifold bounds the basin.
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  const Controller c = Pd(1.5, 0.05);
  const ExactBasinSummary e = ExactBasin(m, c, W1Grid(10));
  ASSERT_TRUE(e.closed) << e.message;
  ASSERT_EQ(e.saddles.size(), 1u);
  EXPECT_LT(e.saddles[0], 0.0);
  const BasinSummary s = Basin(m, c, W1Grid(200));
  ASSERT_TRUE(s.exact) << s.exact_message;
  EXPECT_LE(std::fabs(s.caught_area - s.exact_area), s.grid_error_bound)
      << "grid " << s.caught_area << ", exact " << s.exact_area;
}

TEST(ExactBasin, PidAndUndampedFlowsAreRefusedWithTheReason) {
  const Model m(kParams, Preset::kPaper);
  const ExactBasinSummary pid = ExactBasin(m, testing::Pid(1.5, 0.2, 0.05), W1Grid(10));
  EXPECT_FALSE(pid.closed);
  EXPECT_THAT(pid.message, ::testing::HasSubstr("3-D"));
  const ExactBasinSummary undamped = ExactBasin(m, Pd(1.5, 0.0), W1Grid(10));
  EXPECT_FALSE(undamped.closed);
  EXPECT_THAT(undamped.message, ::testing::HasSubstr("k2 <= 0"));
  BasinOptions o = W1Grid(4);
  o.fate.tau_end = 5.0;
  const BasinSummary s = Basin(m, testing::Pid(1.5, 0.2, 0.05), o);
  EXPECT_FALSE(s.exact);
  EXPECT_EQ(s.exact_message, pid.message);
}

TEST(Basin, BadGridNamesTheOption) {
  BasinOptions o;
  o.alpha_points = 0;
  EXPECT_INVALID_ARGUMENT(Basin(Model(kParams, Preset::kPaper), Pd(1.5, 0.05), o), "grid",
                          "grid = 0", "[1, 10000]");
}

}  // namespace
}  // namespace wip

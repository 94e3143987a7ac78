#include "wip/sweep.h"

#include <cmath>

#include "test_utilities/golden.h"
#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"

namespace wip {
namespace {

using testing::Pd;

using testing::GoldenSmooth;
const Params kParams(reference::kZeta, reference::kRho);


TEST(Sweep, AreaAgainstEpsMatchesTheReferenceTableAndFindsTheSaddleNode) {
  // golden_smooth.json eps_table_k1_1p5.B: rows at eps = 0, 0.05, 0.1, 0.2; eps_max.
  SweepOptions o;
  o.parameter = Parameter::kEps;
  o.quantity = SweepQuantity::kArea;
  o.from = 0.0;
  o.to = 0.25;
  o.steps = 6;  // 0, 0.05, ..., 0.25
  const SweepSummary s = Sweep(Model(kParams, Preset::kPhysicalL), Pd(1.5, 0.0), o);
  const auto& rows = GoldenSmooth()["eps_table_k1_1p5"]["B"]["rows"];
  EXPECT_NEAR(s.rows[0].area, rows[0]["area_quadrature"].get<double>(), 1e-8);
  EXPECT_NEAR(s.rows[1].area, rows[1]["area_quadrature"].get<double>(), 1e-8);
  EXPECT_NEAR(s.rows[2].area, rows[2]["area_quadrature"].get<double>(), 1e-8);
  EXPECT_NEAR(s.rows[4].area, rows[3]["area_quadrature"].get<double>(), 1e-8);
  EXPECT_EQ(s.rows[0].kind, SeparatrixKind::kHeteroclinic);
  EXPECT_EQ(s.rows[4].kind, SeparatrixKind::kHomoclinic);
  EXPECT_EQ(s.rows[5].kind, SeparatrixKind::kNone);  // past the fold
  ASSERT_EQ(s.folds.size(), 1u);
  EXPECT_NEAR(s.folds[0].parameter, GoldenSmooth()["eps_table_k1_1p5"]["B"]["eps_max"].get<double>(),
              1e-10);
}

TEST(Sweep, PitchforkAtTheThresholdIsLocatedExactlyInK1) {
  for (Preset p : {Preset::kPaper, Preset::kPhysicalL}) {
    const Model m(kParams, p);
    SweepOptions o;
    o.parameter = Parameter::kK1;
    o.from = 0.5;
    o.to = 2.0;
    o.steps = 16;
    const SweepSummary s = Sweep(m, Pd(1.5, 0.05), o);
    ASSERT_EQ(s.folds.size(), 1u) << ToString(p);
    EXPECT_NEAR(s.folds[0].parameter, K1Threshold(m), 1e-10);
    EXPECT_NEAR(s.folds[0].alpha, 0.0, 1e-6);
  }
}

TEST(Sweep, ThresholdRowsGiveK1StarInclineFoldAndEpsMax) {
  SweepOptions o;
  o.parameter = Parameter::kEps;
  o.quantity = SweepQuantity::kThreshold;
  o.from = 0.2;
  o.to = 0.2;
  o.steps = 2;
  const SweepSummary s = Sweep(Model(kParams, Preset::kPaper), Pd(1.5, 0.0), o);
  EXPECT_NEAR(s.rows[0].k1_threshold, reference::kPaperK1Threshold, 1e-14);
  ASSERT_TRUE(s.rows[0].has_k1_fold);
  EXPECT_NEAR(s.rows[0].k1_fold,
              GoldenSmooth()["inclined_PD"]["P"]["k1_saddle_node"]["k1"].get<double>(), 1e-10);
  EXPECT_FALSE(s.rows[0].has_eps_max);  // ERRATA row 36: none for the paper preset
  const SweepSummary b = Sweep(Model(kParams, Preset::kPhysicalL), Pd(1.5, 0.0), o);
  ASSERT_TRUE(b.rows[0].has_eps_max);
  EXPECT_NEAR(b.rows[0].eps_max, GoldenSmooth()["eps_table_k1_1p5"]["B"]["eps_max"].get<double>(),
              1e-10);
}

TEST(Sweep, ResultsDoNotDependOnTheThreadCount) {
  SweepOptions o;
  o.parameter = Parameter::kZeta;
  o.quantity = SweepQuantity::kArea;
  o.from = 5.0;
  o.to = 15.0;
  o.steps = 9;
  o.threads = 1;
  const SweepSummary a = Sweep(Model(kParams, Preset::kPaper), Pd(1.5, 0.0), o);
  o.threads = 2;
  const SweepSummary b = Sweep(Model(kParams, Preset::kPaper), Pd(1.5, 0.0), o);
  for (size_t i = 0; i < a.rows.size(); ++i) EXPECT_EQ(a.rows[i].area, b.rows[i].area);
}

TEST(Sweep, BadValuesNameTheField) {
  SweepOptions o;
  o.parameter = Parameter::kZeta;
  o.from = -1.0;
  o.to = 1.0;
  // Issue 12: the option that holds the bad value (from), with zeta's domain.
  EXPECT_INVALID_ARGUMENT(Sweep(Model(kParams, Preset::kPaper), Pd(1.5, 0.0), o), "from",
                          "from = -1", "[0.001, 1000]");
  EXPECT_INVALID_ARGUMENT(ParseParameter("param", "k4"), "param", "k1, k2, k3, h0, eps, zeta, rho");
}

}  // namespace
}  // namespace wip

#include "wip/uneven.h"

#include <cmath>

#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/dynamics.h"
#include "wip/field_mention.h"

namespace wip {
namespace {

using testing::Pd;

const Params kParams(reference::kZeta, reference::kRho);


TEST(UnevenGround, WithoutConstantTorqueTheWheelRestsWhereTheSlopeVanishes) {
  // h0 = 0: sin a = c_a k1 a has only a = 0 (c_a k1 < 1), so h_s = 0 and z(beta*) = 0, i.e.
  // beta* = n pi / wavenumber on z = A sin(w beta).
  const double w = 0.3;
  const Model m(kParams, Preset::kPaper, BumpsCurve(0.05, w));
  UnevenOptions o;
  o.beta_lo = -25.0;
  o.beta_hi = 25.0;
  const UnevenSummary s = AnalyseUnevenGround(m, Pd(1.5, 0.05), o);
  EXPECT_EQ(s.alpha_s, 0.0);
  ASSERT_EQ(s.rest_points.size(), 5u);  // n = -2 .. 2
  for (size_t i = 0; i < s.rest_points.size(); ++i) {
    EXPECT_NEAR(s.rest_points[i].beta, (static_cast<int>(i) - 2) * M_PI / w, 1e-10);
  }
}

TEST(UnevenGround, TiltsAndRestPointsOnBumpsAreCertifiedWithEnclosures) {
  const double w = 0.3;
  const Model m(kParams, Preset::kPaper, BumpsCurve(0.05, w));
  UnevenOptions o;
  o.beta_lo = -25.0;
  o.beta_hi = 25.0;
  const UnevenSummary s = AnalyseUnevenGround(m, Pd(1.5, 0.05), o);
  EXPECT_TRUE(s.certified);
  EXPECT_TRUE(s.undecided.empty());
  ASSERT_EQ(s.tilt_enclosures.size(), 1u);
  EXPECT_TRUE(s.tilt_enclosures[0].contains(0.0));
  ASSERT_EQ(s.rest_points.size(), 5u);
  for (size_t i = 0; i < s.rest_points.size(); ++i) {
    const double exact = (static_cast<int>(i) - 2) * M_PI / w;  // z(beta*) = 0
    EXPECT_TRUE(s.rest_points[i].certified);
    EXPECT_LE(s.rest_points[i].enclosure.lo, exact + 1e-14);
    EXPECT_GE(s.rest_points[i].enclosure.hi, exact - 1e-14);
    if (i > 0) {
      EXPECT_LT(s.rest_points[i - 1].enclosure.hi, s.rest_points[i].enclosure.lo);
    }
  }
  // A curve without enclosures: the rest points are found by a scan, and nothing is certified.
  Curve bare = BumpsCurve(0.05, w);
  bare.z_enclosure = nullptr;
  const UnevenSummary u = AnalyseUnevenGround(Model(kParams, Preset::kPaper, bare), Pd(1.5, 0.05), o);
  EXPECT_FALSE(u.certified);
  ASSERT_EQ(u.rest_points.size(), 5u);
  EXPECT_FALSE(u.rest_points[0].certified);
}

TEST(UnevenGround, RestPointsBalanceBothRowsWithAConstantTorque) {
  const Model m(kParams, Preset::kPhysicalL, BumpsCurve(0.2, 0.5));
  const Controller c = Pd(1.5, 0.05, 0.05);
  const UnevenSummary s = AnalyseUnevenGround(m, c);
  const Coefficients& k = m.coefficients();
  ASSERT_FALSE(s.rest_points.empty());
  // Row 1 with the wheel at rest: sin alpha_s = c_a h_s; row 2: gamma sin z = c_b h_s.
  EXPECT_NEAR(std::sin(s.alpha_s), k.c_a * s.holding_torque, 1e-12);
  for (const RestPoint& r : s.rest_points) {
    EXPECT_NEAR(k.gamma * std::sin(r.z), k.c_b * s.holding_torque, 1e-12);
    // The full right-hand side vanishes there: a true equilibrium of the 2-DOF model.
    std::array<double, kFullDim> y{s.alpha_s, 0.0, r.beta, 0.0, 0.0}, f{};
    FullRhs(m, c, y.data(), f.data());
    EXPECT_NEAR(f[kAlphaDot], 0.0, 1e-12);
    EXPECT_NEAR(f[kBetaDot], 0.0, 1e-12);
  }
}

TEST(UnevenGround, LinearVerdictIsConfirmedByTheFullModelSimulation) {
  for (Preset p : {Preset::kPaper, Preset::kPhysicalL}) {
    const Model m(kParams, p, BumpsCurve(0.05, 0.3));
    const UnevenSummary s = AnalyseUnevenGround(m, Pd(1.5, 0.05));
    ASSERT_FALSE(s.rest_points.empty());
    for (const RestPoint& r : s.rest_points) {
      EXPECT_TRUE(r.simulation_confirms) << ToString(p) << " beta " << r.beta;
    }
  }
}

TEST(UnevenGround, CurveConditionDerivativeMatchesFiniteDifferences) {
  const Model m(kParams, Preset::kPhysical, BumpsCurve(0.1, 0.4));
  const Gains g{6.0, 0.0, 0.0, 0.1};
  for (double b : {0.7, 2.1, 5.3}) {
    const double h = 1e-6;
    const auto c = CurveCondition(m, g, 0.02, b);
    const double dw = (CurveCondition(m, g, 0.02, b + h).W - CurveCondition(m, g, 0.02, b - h).W) /
                      (2 * h);
    EXPECT_NEAR(c.condition, dw - 2 * c.B, 1e-6 * (1 + std::fabs(dw)));
  }
  // A bumpy path admits no rolling at constant tilt.
  EXPECT_FALSE(AnalyseUnevenGround(m, Pd(6.0, 0.5)).moving_condition_holds);
}

TEST(UnevenGround, NeedsACurve) {
  EXPECT_INVALID_ARGUMENT(AnalyseUnevenGround(Model(kParams, Preset::kPaper), Pd(1.5, 0.05)),
                          "surface", "allowed surface = curve, curve = bumps:AMP,WAVENUMBER");
  // The fields it names, spelled by a face: the CLI's options.
  try {
    AnalyseUnevenGround(Model(kParams, Preset::kPaper), Pd(1.5, 0.05));
    ADD_FAILURE() << "a straight path was not refused";
  } catch (const invalid_argument& e) {
    const auto flags = [](const Mention& m) {
      return m.kind == Mention::Kind::kJoin ? std::string(" ") : AsFlagText("--" + m.name, m);
    };
    EXPECT_THAT(SpelledMessage(e, flags),
                ::testing::HasSubstr("allowed --surface curve --curve bumps:AMP,WAVENUMBER"));
  }
}

}  // namespace
}  // namespace wip

#include "wip/routh_hurwitz.h"

#include <random>

#include "test_utilities/golden.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/linearize.h"

namespace wip {
namespace {

using testing::GoldenSmooth;
using testing::PresetOfReference;
const Params kParams(reference::kZeta, reference::kRho);

TEST(RouthHurwitz, VerdictAgreesWithTheLargestRealPartForThousandsOfRandomPolynomials) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coeff(-1.0, 3.0);
  std::uniform_int_distribution<int> degree(1, 6);
  int stable = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    std::vector<double> c = {1.0};
    const int n = degree(rng);
    for (int i = 0; i < n; ++i) c.push_back(coeff(rng));
    const auto roots = PolynomialRoots(c);
    double max_re = -1e300;
    for (const auto& r : roots) max_re = std::max(max_re, r.real());
    if (std::fabs(max_re) < 1e-8) continue;  // too close to the axis to call numerically
    const RouthResult r = RouthHurwitz(c);
    EXPECT_EQ(r.hurwitz, max_re < 0) << trial;
    if (!r.zero_row && !r.zero_first_element) {
      int right = 0;
      for (const auto& z : roots) right += z.real() > 0;
      EXPECT_EQ(r.sign_changes, right) << trial;
    }
    stable += r.hurwitz;
  }
  EXPECT_GT(stable, 100);  // the sample covers both verdicts
}

TEST(RouthHurwitz, VerdictAgreesWithEigenvaluesForRandomPidGains) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> k1(0.0, 4.0), k2(-0.2, 1.5), k3(-0.2, 2.0);
  const Model m(kParams, Preset::kPaper);
  for (int trial = 0; trial < 2000; ++trial) {
    Controller c;
    c.gains = {k1(rng), k2(rng), k3(rng), 0.0};
    if (c.gains.k3 == 0.0) continue;
    const Linearization l = Linearize(m, c);
    if (std::fabs(l.spectral_abscissa) < 1e-9) continue;
    EXPECT_EQ(RouthHurwitz(l.coefficients).hurwitz, l.spectral_abscissa < 0);
    EXPECT_EQ(PidStabilityConditions(m, c.gains).hurwitz, l.spectral_abscissa < 0);
  }
}

TEST(RouthHurwitz, ZeroFirstElementIsReplacedByEpsilon) {
  // s^4 + s^3 + 2 s^2 + 2 s + 3: the s^2 row starts with 0; two roots in the right half-plane.
  const RouthResult r = RouthHurwitz({1, 1, 2, 2, 3});
  EXPECT_TRUE(r.zero_first_element);
  EXPECT_FALSE(r.hurwitz);
  EXPECT_EQ(r.sign_changes, 2);
}

TEST(RouthHurwitz, ZeroRowUsesTheAuxiliaryPolynomial) {
  // s^3 + s^2 + s + 1 = (s + 1)(s^2 + 1): roots on the imaginary axis; the s^1 row vanishes.
  const RouthResult r = RouthHurwitz({1, 1, 1, 1});
  EXPECT_TRUE(r.zero_row);
  EXPECT_FALSE(r.hurwitz);
  EXPECT_EQ(r.sign_changes, 0);  // none strictly in the right half-plane
  // s^4 - 1 = (s^2 - 1)(s^2 + 1): a zero row and one root in the right half-plane.
  const RouthResult q = RouthHurwitz({1, 0, 0, 0, -1});
  EXPECT_FALSE(q.hurwitz);
  EXPECT_GE(q.sign_changes, 1);
}

TEST(RouthHurwitz, RootsOnTheImaginaryAxisAtTheExactK3Bound) {
  // ERRATA row 51: at k3 = k3_max the roots are -k2 s and +-i sqrt(k1 s - zeta/2 - 1).
  const Model m(kParams, Preset::kPaper);
  Gains g{1.5, 0.2, 0.0, 0.0};
  g.k3 = PidStabilityConditions(m, g).k3_max;
  const RouthResult r = RouthHurwitz(PidCharacteristicPolynomial(m, g));
  EXPECT_TRUE(r.zero_row);
  EXPECT_FALSE(r.hurwitz);
  const auto roots = PolynomialRoots(PidCharacteristicPolynomial(m, g));
  EXPECT_NEAR(roots[0].real(), 0.0, 1e-9);
  EXPECT_NEAR(std::fabs(roots[0].imag()), std::sqrt(1.5 * 5.24 - 6.0), 1e-9);
}

TEST(RouthHurwitz, K3MaxFromTheRouthArrayEqualsTheClosedForm) {
  // Bisection on the Routh verdict in k3 against golden_smooth.json PID_linearised.P.k3_max_table.
  const Model m(kParams, Preset::kPaper);
  for (const auto& row : GoldenSmooth()["PID_linearised"]["P"]["k3_max_table"]) {
    const double k2 = row[0];
    double lo = 1e-9, hi = 10.0;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (RouthHurwitz(PidCharacteristicPolynomial(m, {1.5, k2, mid, 0.0})).hurwitz ? lo : hi) = mid;
    }
    EXPECT_NEAR(lo, row[1].get<double>(), 1e-9) << "k2 = " << k2;
    EXPECT_NEAR(PidStabilityConditions(m, {1.5, k2, 0.1, 0.0}).k3_max, row[1].get<double>(), 1e-12);
  }
}

TEST(PidConditions, PapersConditionDisagreesForTheReferenceCounterexample) {
  // ERRATA row 8: k2 = 0.2, k3 = 0.45 satisfies the paper's condition but diverges.
  const Model m(kParams, Preset::kPaper);
  const PidConditions c = PidStabilityConditions(m, {1.5, 0.2, 0.45, 0.0});
  EXPECT_TRUE(c.paper_condition);
  EXPECT_FALSE(c.hurwitz);
  EXPECT_FALSE(c.paper_agrees);
  EXPECT_NEAR(c.paper_k3_max, GoldenSmooth()["PID_linearised"]["P"]["paper_bound_k3_lt_k2_s"][2][1].get<double>(), 1e-12);
  EXPECT_TRUE(PidStabilityConditions(m, {1.5, 0.2, 0.05, 0.0}).paper_agrees);
}

TEST(Linearize, PidCoefficientsAndRootsMatchReferenceForAllPresets) {
  for (const char* name : {"P", "A", "B"}) {
    const auto& ref = GoldenSmooth()["PID_linearised"][name];
    const Model m(kParams, PresetOfReference(name));
    Controller c;
    c.gains = {ref["gains"]["k1"], ref["gains"]["k2"], ref["gains"]["k3"], 0.0};
    const Linearization l = Linearize(m, c);
    ASSERT_TRUE(l.found);
    ASSERT_EQ(l.coefficients.size(), 4u);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(l.coefficients[i], ref["coefficients"][i].get<double>(), 1e-12) << name;
      EXPECT_NEAR(PidCharacteristicPolynomial(m, c.gains)[i], ref["coefficients"][i].get<double>(),
                  1e-12);
    }
    for (const auto& want : ref["roots"]) {
      const std::complex<double> w(want[0].get<double>(), want[1].get<double>());
      double best = 1e300;
      for (const auto& got : l.roots) best = std::min(best, std::abs(got - w));
      EXPECT_LT(best, 1e-10) << name;
    }
    EXPECT_EQ(RouthHurwitz(l.coefficients).hurwitz, ref["stable"].get<bool>()) << name;
    EXPECT_NEAR(PidStabilityConditions(m, c.gains).k1_min, ref["k1_min"].get<double>(), 1e-12);
  }
}

TEST(Linearize, PapersPrintedCubicWithoutK1IsUnstable) {
  // golden_smooth.json PID_linearised.P.roots_of_paper_printed_cubic_without_k1.
  const auto roots = PolynomialRoots({1.0, 0.2 * 5.24, 5.24 - 6.0, 0.05 * 5.24});
  for (const auto& want : GoldenSmooth()["PID_linearised"]["P"]["roots_of_paper_printed_cubic_without_k1"]) {
    const std::complex<double> w(want[0].get<double>(), want[1].get<double>());
    double best = 1e300;
    for (const auto& got : roots) best = std::min(best, std::abs(got - w));
    EXPECT_LT(best, 1e-10);
  }
  EXPECT_FALSE(RouthHurwitz({1.0, 0.2 * 5.24, 5.24 - 6.0, 0.05 * 5.24}).hurwitz);
}

TEST(Linearize, InclineReportsTheWheelAccelerationAndTheHoldingTorque) {
  // ERRATA row 41: beta'' = 0.2614978230 at the center (P, eps = 0.2, k1 = 1.5).
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  Controller c;
  c.gains = {1.5, 0.05, 0.0, 0.0};
  const Linearization l = Linearize(m, c);
  EXPECT_NEAR(l.beta_ddot, 0.2614978229791054, 1e-10);
  EXPECT_NEAR(l.holding_torque, 0.2 * std::sin(0.2) / 2, 1e-15);  // ERRATA row 41: rho sin eps / 2
  // With that h0 the equilibrium holds the wheel still.
  c.gains.h0 = l.holding_h0;
  const Linearization held = Linearize(m, c);
  EXPECT_NEAR(held.beta_ddot, 0.0, 1e-12);
  EXPECT_NEAR(held.alpha, l.holding_alpha, 1e-10);
}

}  // namespace
}  // namespace wip

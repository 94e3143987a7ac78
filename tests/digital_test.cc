#include "wip/digital.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <ceres/jet.h>

#include "test_utilities/matchers.h"
#include "wip/dynamics.h"
#include "wip/limits.h"
#include "wip/linearize.h"

namespace wip {
namespace {

// Agreement with the mpmath reference (tests/data/reference/digital_reference.py, 40 digits; its
// printed values below): the bounds are located by TOMS 748 to full double precision, so 1e-9
// relative leaves room for the exponential's rounding.
constexpr double kReferenceTol = 1e-9;

struct Case {
  const char* name;
  Preset preset;
  double zeta, rho, k1, k2, k3;
  // digital_reference.py's output:
  double a21, b;
  double t_max_r0, t_max_r1;
  double t_check;  // T_max(R = 0) / 2 to two digits
  double radius_r0, radius_r1, d_max;
  double margin, margin_frequency;
};
const Case kCases[] = {
    {"paper_pd", Preset::kPaper, 10, 0.2, 1.5, 0.05, 0.0, 6.0, -5.24,
     0.06681541024398907508964575, 0.02221404327303447439217427, 0.033,
     0.9978109451553689278681082, 1.002106839699362822134418, 0.01679854737640238408222051,
     0.03331029839316508912316359, 1.366804073090986177589543},
    {"paper_pid", Preset::kPaper, 10, 0.2, 1.5, 0.2, 0.05, 6.0, -5.24,
     0.2408706412747645366433386, 0.07727398969210194646784145, 0.12,
     0.9823207590601415713027216, 1.032186028559777986132189, 0.05475782241761937094610487,
     0.1153443709049851345249205, 1.401359889380182071780148},
    {"readme_robot", Preset::kPhysical, 8, 0.2, 8.21, 3.0, 0.0, 5.0, -1.25,
     0.6147954912578373561558716, 0.1794345741527375332632737, 0.31,
     0.5052899042937128081861087, 1.402967788146864051969445, 0.1133080915056204391952036,
     0.2644354280153065229372389, 3.349722329778521060269703},
};

Model ModelOf(const Case& c) { return Model(Params(c.zeta, c.rho), c.preset); }
Gains GainsOf(const Case& c) { return Gains{c.k1, c.k2, c.k3, 0.0}; }
LinearPlant PlantOf(const Case& c) {
  return LinearisePlant(ModelOf(c), ControllerWith(GainsOf(c)));
}
DigitalController Sampled(double T, std::optional<double> fraction = std::nullopt) {
  DigitalController d;
  d.sample_period = T;
  d.delay_fraction = fraction;
  return d;
}
double Relative(double got, double want) { return std::fabs(got - want) / std::fabs(want); }

TEST(DigitalController, RefusesEachBadValueNamingTheFieldAndTheRange) {
  DigitalController d;
  d.sample_period = -0.1;
  EXPECT_INVALID_ARGUMENT(d.Validate(), "sample_period", "sample_period = -0.1",
                          "allowed 0 (continuous) or [1e-06, 100]");
  d.sample_period = NAN;
  EXPECT_INVALID_ARGUMENT(d.Validate(), "sample_period", "not a finite number");
  d.sample_period = 1e-300;  // every multiplier would round to 1
  EXPECT_INVALID_ARGUMENT(d.Validate(), "sample_period", "allowed 0 (continuous) or [1e-06, 100]");
  d.sample_period = 0.1;
  d.delay = 30.0;  // 300 sample periods in flight
  EXPECT_INVALID_ARGUMENT(d.Validate(), "delay", "delay = 30", "[0, 25.6]", "256 sample periods");
  d.delay = 101.0;
  EXPECT_INVALID_ARGUMENT(d.Validate(), "delay", "[0, 100]");
  d.delay = 0.1;
  d.delay_fraction = 1.0;
  EXPECT_INVALID_ARGUMENT(d.Validate(), "delay_fraction", "one of them");
  d.delay.reset();
  d.delay_fraction = -1.0;
  EXPECT_INVALID_ARGUMENT(d.Validate(), "delay_fraction", "[0, 256]");
  d.delay_fraction.reset();
  d.derivative_filter = 0.01;
  EXPECT_INVALID_ARGUMENT(d.ValidateWith(Gains{1.5, 0.0, 0.0, 0.0}), "derivative_filter",
                          "k2 = 0");
  EXPECT_NO_THROW(d.ValidateWith(Gains{1.5, 0.1, 0.0, 0.0}));
  d.derivative_filter = -1.0;
  EXPECT_INVALID_ARGUMENT(d.Validate(), "derivative_filter", "[0, 100]");
}

TEST(DigitalController, DelayIsTheGivenDelayOrTheFractionOfThePeriod) {
  DigitalController d = Sampled(0.2, 1.5);
  EXPECT_DOUBLE_EQ(d.Delay(), 0.3);
  d.delay_fraction.reset();
  d.delay = 0.7;  // a delay longer than the period is allowed
  EXPECT_NO_THROW(d.Validate());
  EXPECT_DOUBLE_EQ(d.Delay(), 0.7);
}

TEST(Jury, CountAgreesWithTheRootsForThousandsOfRandomPolynomials) {
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> coeff(-2.0, 2.0), radius(0.2, 1.8), angle(0.0, M_PI);
  std::uniform_int_distribution<int> degree(1, 9), build(0, 1);
  int stable = 0, checked = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const int n = degree(rng);
    std::vector<double> c;
    if (build(rng) == 0) {  // random coefficients
      c = {1.0};
      for (int i = 0; i < n; ++i) c.push_back(coeff(rng));
    } else {  // random roots, half of them near the circle: the poly of conjugate pairs and reals
      std::vector<std::complex<double>> poly = {1.0};
      for (int i = 0; i < n;) {
        const double r = radius(rng);
        std::vector<std::complex<double>> factor;
        if (i + 1 < n && build(rng) == 1) {
          const std::complex<double> z = std::polar(r, angle(rng));
          factor = {1.0, -2.0 * z.real(), std::norm(z)};
          i += 2;
        } else {
          factor = {1.0, -r * (build(rng) == 1 ? 1.0 : -1.0)};
          i += 1;
        }
        std::vector<std::complex<double>> next(poly.size() + factor.size() - 1, 0.0);
        for (size_t a = 0; a < poly.size(); ++a) {
          for (size_t b = 0; b < factor.size(); ++b) next[a + b] += poly[a] * factor[b];
        }
        poly = next;
      }
      for (const auto& z : poly) c.push_back(z.real());
    }
    const auto roots = PolynomialRoots(c);
    int outside = 0;
    bool near_circle = false;
    for (const auto& z : roots) {
      outside += std::abs(z) > 1.0;
      near_circle |= std::fabs(std::abs(z) - 1.0) < 1e-6;
    }
    if (near_circle) continue;  // too close to call numerically
    const JuryResult j = Jury(c);
    ++checked;
    EXPECT_EQ(j.outside_unit_circle, outside) << "trial " << trial;
    EXPECT_EQ(j.schur_stable, outside == 0) << "trial " << trial;
    stable += j.schur_stable;
  }
  EXPECT_GT(checked, 5000);
  EXPECT_GT(stable, 300);  // both verdicts are sampled
  EXPECT_LT(stable, checked - 300);
}

TEST(Jury, SingularCasesAreFlagged) {
  const JuryResult on = Jury({1.0, 0.0, -1.0});  // z^2 - 1: roots +-1 on the circle
  EXPECT_TRUE(on.singular);
  EXPECT_EQ(on.singularity, JurySingularity::kRootOnCircle);
  EXPECT_FALSE(on.schur_stable);
  const JuryResult pair = Jury({1.0, -2.5, 1.0});  // (z - 2)(z - 0.5): |a0| = |a2|
  EXPECT_TRUE(pair.singular);
  EXPECT_EQ(pair.singularity, JurySingularity::kZeroLeadingEntry);
  EXPECT_EQ(pair.outside_unit_circle, 1);
  const JuryResult fine = Jury({1.0, -0.5, 0.06});  // (z - 0.2)(z - 0.3)
  EXPECT_FALSE(fine.singular);
  EXPECT_TRUE(fine.schur_stable);
  EXPECT_INVALID_ARGUMENT(Jury({0.0, 1.0}), "coefficients", "leading coefficient");
}

TEST(DigitalLoop, PlantIsTheLinearisedReducedEquationOfTheErrata) {
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    EXPECT_NEAR(p.a21, c.a21, 1e-13) << c.name;
    EXPECT_NEAR(p.a22, 0.0, 1e-13) << c.name;
    EXPECT_NEAR(p.b, c.b, 1e-13) << c.name;
  }
}

// The plant closed by the continuous law is the linearisation of linearize.h (the torque split off
// as an input and fed back again gives the same Jacobian), on flat ground and on the incline, PD and
// PID: [[0, 1, 0], [a21 + b k1, a22 + b k2, b k3], [1, 0, 0]].
TEST(DigitalLoop, PlantClosedByTheContinuousLawIsLinearizesJacobian) {
  const Model flat(Params(10, 0.2), Preset::kPaper);
  const Model incline(Params(10, 0.2), Preset::kPhysical, Incline{0.1});
  for (const Model* m : {&flat, &incline}) {
    for (const Gains& g : {Gains{6.0, 0.3, 0.0, 0.1}, Gains{6.0, 0.4, 0.2, 0.0}}) {
      const Controller c = ControllerWith(g);
      const LinearPlant p = LinearisePlant(*m, c);
      const auto J = Linearize(*m, c).jacobian;
      EXPECT_NEAR(J[1][0], p.a21 + p.b * g.k1, 1e-12);
      EXPECT_NEAR(J[1][1], p.a22 + p.b * g.k2, 1e-12);
      if (g.k3 != 0.0) {
        EXPECT_NEAR(J[1][2], p.b * g.k3, 1e-12);
      }
      EXPECT_NEAR(p.torque, g.h0 + g.k1 * p.alpha + g.k3 * p.A, 1e-15);
    }
  }
}

// The full 2-DOF equations linearised in (alpha, alpha', beta, beta') and u: the wheel is cyclic
// (no column of beta or beta' in alpha''), and alpha'' is the reduced plant's row. So the full
// loop's one-period map is block triangular: the reduced multipliers and two multipliers 1 (beta,
// beta' not fed back), which decide nothing; the reduced loop is the whole verdict.
TEST(DigitalLoop, FullEquationsAddOnlyTheCyclicWheelsMultipliers) {
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    using Jet = ceres::Jet<double, 5>;
    BasicFlow<Jet> f =
        FlowCast<Jet>(Flow::Of(ModelOf(c), ControllerWith(Gains{0.0, 0.0, 0.0, 0.0})));
    f.h0 = Jet(p.torque, 4);
    const Jet y[kFullDim] = {Jet(p.alpha, 0), Jet(0.0, 1), Jet(0.0, 2), Jet(0.0, 3), Jet(0.0)};
    Jet dy[kFullDim];
    FullRhs(f, y, dy);
    EXPECT_NEAR(dy[kAlphaDot].v[0], p.a21, 1e-12) << c.name;
    EXPECT_NEAR(dy[kAlphaDot].v[1], p.a22, 1e-12) << c.name;
    EXPECT_EQ(dy[kAlphaDot].v[2], 0.0) << c.name;
    EXPECT_EQ(dy[kAlphaDot].v[3], 0.0) << c.name;
    EXPECT_NEAR(dy[kAlphaDot].v[4], p.b, 1e-12) << c.name;
  }
}

TEST(DigitalLoop, SpectralRadiusAndBoundsAgreeWithTheMpmathReference) {
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    const Gains g = GainsOf(c);
    EXPECT_LT(Relative(SpectralRadius(p, g, Sampled(c.t_check, 0.0)), c.radius_r0), 1e-12) << c.name;
    EXPECT_LT(Relative(SpectralRadius(p, g, Sampled(c.t_check, 1.0)), c.radius_r1), 1e-12) << c.name;
    const StabilityBound t0 = SamplePeriodMax(p, g, Sampled(0.0, 0.0));
    const StabilityBound t1 = SamplePeriodMax(p, g, Sampled(0.0, 1.0));
    ASSERT_TRUE(t0.value && t1.value) << c.name;
    EXPECT_LT(Relative(*t0.value, c.t_max_r0), kReferenceTol) << c.name << " " << *t0.value;
    EXPECT_LT(Relative(*t1.value, c.t_max_r1), kReferenceTol) << c.name << " " << *t1.value;
    const StabilityBound d = DelayMax(p, g, Sampled(c.t_check));
    ASSERT_TRUE(d.value) << c.name;
    EXPECT_LT(Relative(*d.value, c.d_max), kReferenceTol) << c.name << " " << *d.value;
    const DelayMargin m = ContinuousDelayMargin(p, g, DigitalController{});
    ASSERT_TRUE(m.value) << c.name;
    EXPECT_LT(Relative(*m.value, c.margin), kReferenceTol) << c.name;
    EXPECT_LT(Relative(m.frequency, c.margin_frequency), kReferenceTol) << c.name;
  }
}

// digital_reference.py's last line of each case: the difference derivative, its low-pass with
// TF = T / 2 (the filter and the previous sample as states) and a delay of 1.4 T (m = 1, delta > 0).
TEST(DigitalLoop, FilteredDifferenceWithAFractionalDelayAgreesWithTheMpmathReference) {
  const struct {
    double T, radius;
  } kFiltered[] = {{0.017, 0.9999352875021678291502557},
                   {0.06, 1.000098385932935741703721},
                   {0.15, 1.145943775613842982864543}};
  for (int i = 0; i < 3; ++i) {
    DigitalController d = Sampled(kFiltered[i].T, 1.4);
    d.derivative = DerivativeSource::kDifference;
    d.derivative_filter = kFiltered[i].T / 2;
    const DigitalLoop loop = DiscretiseLoop(PlantOf(kCases[i]), GainsOf(kCases[i]), d);
    EXPECT_LT(Relative(loop.spectral_radius, kFiltered[i].radius), 1e-12) << kCases[i].name;
    const std::vector<std::string> tail = {"filter", "alpha_previous", "u[k-1]", "u[k-2]"};
    EXPECT_TRUE(std::equal(tail.rbegin(), tail.rend(), loop.states.rbegin())) << kCases[i].name;
  }
}

TEST(DigitalLoop, MultipliersTendToExpOfTheContinuousEigenvaluesAtFirstOrderInT) {
  const Model m(Params(10, 0.2), Preset::kPaper);
  const Controller ctl = ControllerWith(kPaperPidGains);
  const Linearization l = Linearize(m, ctl);
  const LinearPlant p = LinearisePlant(m, ctl);
  const auto error = [&](double T) {
    const DigitalLoop loop = DiscretiseLoop(p, ctl.gains, Sampled(T));
    double worst = 0.0;
    for (const auto& lambda : l.roots) {
      double nearest = 1e300;
      for (const auto& mu : loop.multipliers) nearest = std::min(nearest, std::abs(mu - std::exp(lambda * T)));
      worst = std::max(worst, nearest / T);  // the error in lambda: log(mu) / T - lambda
    }
    return worst;
  };
  const double e1 = error(1e-2), e2 = error(5e-3), e3 = error(2.5e-3);
  EXPECT_LT(e3, 1e-2);
  EXPECT_NEAR(e1 / e2, 2.0, 0.1);  // first order in T
  EXPECT_NEAR(e2 / e3, 2.0, 0.1);
}

TEST(DigitalLoop, PdExcludesTheIntegralsMultiplierOneFromTheVerdict) {
  const LinearPlant p = PlantOf(kCases[0]);
  const DigitalLoop pd = DiscretiseLoop(p, GainsOf(kCases[0]), Sampled(0.03, 1.5));
  EXPECT_EQ(pd.excluded_states, std::vector<std::string>{"A"});
  ASSERT_EQ(pd.excluded_multipliers.size(), 1u);
  EXPECT_EQ(pd.excluded_multipliers[0], std::complex<double>(1.0));
  // alpha, alpha', u[k-1], u[k-2] (D = 1.5 T: m = 1, delta = T / 2)
  EXPECT_EQ(pd.states, (std::vector<std::string>{"alpha", "alpha_dot", "u[k-1]", "u[k-2]"}));
  for (const auto& mu : pd.multipliers) EXPECT_GT(std::abs(mu - 1.0), 1e-3);
  const DigitalLoop pid = DiscretiseLoop(p, GainsOf(kCases[1]), Sampled(0.03));
  EXPECT_TRUE(pid.excluded_states.empty());
  EXPECT_EQ(pid.states, (std::vector<std::string>{"alpha", "alpha_dot", "A"}));
}

TEST(DigitalLoop, JuryCountEqualsTheMultipliersOutsideTheCircle) {
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    for (double T : {0.5 * c.t_max_r1, 0.9 * c.t_max_r0, 1.2 * c.t_max_r0, 3.0 * c.t_max_r0}) {
      for (double R : {0.0, 0.4, 1.0, 2.7}) {
        DigitalController d = Sampled(T, R);
        d.derivative = R > 2 ? DerivativeSource::kDifference : DerivativeSource::kGyro;
        const DigitalLoop loop = DiscretiseLoop(p, GainsOf(c), d);
        int outside = 0;
        for (const auto& mu : loop.multipliers) outside += std::abs(mu) > 1.0;
        const JuryResult j = Jury(loop.characteristic_polynomial);
        if (j.singular) continue;
        EXPECT_EQ(j.outside_unit_circle, outside) << c.name << " T " << T << " R " << R;
        EXPECT_EQ(j.schur_stable, loop.spectral_radius < 1.0) << c.name;
      }
    }
  }
}

TEST(DigitalLoop, ContinuousDelayMarginIsTheLimitOfTheDigitalLoopsLargestDelay) {
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    const DelayMargin m = ContinuousDelayMargin(p, GainsOf(c), DigitalController{});
    ASSERT_TRUE(m.value);
    // A zero-order hold delays by T/2 on average: D_max(T) = margin - T/2 + O(T^2).
    for (double T : {4e-3, 2e-3}) {  // the robot's margin 0.264 is 132 periods of 2e-3
      const StabilityBound d = DelayMax(p, GainsOf(c), Sampled(T));
      ASSERT_TRUE(d.value) << c.name;
      EXPECT_NEAR(*d.value, *m.value - T / 2, 0.05 * T + 1e-3 * *m.value) << c.name << " T " << T;
      EXPECT_EQ(d.crossing, StabilityLoss::kComplex) << c.name;
      EXPECT_NEAR(d.frequency, m.frequency, 0.02 * m.frequency) << c.name;
    }
  }
}

TEST(DigitalLoop, ReadmeRobotLosesStabilityAt124And36MillisecondsWithGravity981) {
  // The numbers are for T = sqrt(l / g) with l = 0.4 m, g = 9.81 (0.2019 s); with
  // examples/robot.toml's g = 10, T = 0.2 s and they are 123 and 35.9 ms.
  const double time_scale = std::sqrt(0.4 / 9.81);
  const Case& c = kCases[2];
  const LinearPlant p = PlantOf(c);
  const StabilityBound r0 = SamplePeriodMax(p, GainsOf(c), Sampled(0.0, 0.0));
  const StabilityBound r1 = SamplePeriodMax(p, GainsOf(c), Sampled(0.0, 1.0));
  ASSERT_TRUE(r0.value && r1.value);
  EXPECT_LT(Relative(*r0.value, c.t_max_r0), kReferenceTol);
  EXPECT_LT(Relative(*r1.value, c.t_max_r1), kReferenceTol);
  EXPECT_NE(r0.crossing, StabilityLoss::kNone);
  EXPECT_NE(r1.crossing, StabilityLoss::kNone);
  EXPECT_NEAR(1e3 * time_scale * *r0.value, 124.0, 0.5);  // ms
  EXPECT_NEAR(1e3 * time_scale * *r1.value, 36.0, 0.5);
}

TEST(DigitalLoop, AVerySlowIntegralModeKeepsItsSignAndDoesNotMoveTheBounds) {
  // k3 = 1e-13: a multiplier 1 - 1.4e-14 at T = 0.05, within rounding of 1 in M itself. Its
  // distance from the circle comes from M = I + T Delta; the bounds are the k3 -> 0 limit
  // (0.2768054002 at k3 = 1e-9, 0.2768047112 at 1e-6: linear in k3), not a spurious +1 crossing
  // at T ~ 4.5e-4 from rounding.
  Case c = kCases[1];
  const double pd_t_max = 0.276805400188, pd_d_max = 0.106844516932;  // k3 -> 0, T = 0.05
  for (double k3 : {1e-13, 1e-15}) {
    c.k3 = k3;
    const DigitalSummary s = AnalyseDigital(ModelOf(c), ControllerWith(GainsOf(c)), Sampled(0.05));
    ASSERT_TRUE(s.loop) << k3;
    EXPECT_TRUE(s.stable) << k3;
    EXPECT_LT(s.loop->radius_excess, 0.0) << k3;
    const double excess = -1.4086e-14 * (k3 / 1e-13);  // -1.4086e-10 at k3 = 1e-9
    EXPECT_NEAR(s.loop->radius_excess, excess, 0.1 * std::fabs(excess)) << k3;
    ASSERT_TRUE(s.jury) << k3;
    EXPECT_EQ(s.jury_agrees, s.jury->schur_stable == s.stable) << k3;
    if (!s.jury_agrees) {
      EXPECT_THAT(s.message, ::testing::HasSubstr("the Jury test disagrees"));
    }
    ASSERT_TRUE(s.sample_period_max.value) << k3;
    EXPECT_NEAR(*s.sample_period_max.value, pd_t_max, 1e-9) << k3;
    EXPECT_EQ(s.sample_period_max.crossing, StabilityLoss::kComplex) << k3;
    ASSERT_TRUE(s.delay_max.value) << k3;
    EXPECT_NEAR(*s.delay_max.value, pd_d_max, 1e-9) << k3;
  }
}

TEST(Jury, ASingularTableOffTheCircleIsNotCalledAReciprocalPair) {
  // (z - 4)(z - 1/2)^2: |a0| = |an| = 1 with no pair mu, 1/mu and no root on the circle.
  const JuryResult j = Jury({1.0, -5.0, 4.25, -1.0});
  EXPECT_TRUE(j.singular);
  EXPECT_EQ(j.singularity, JurySingularity::kZeroLeadingEntry);
  EXPECT_EQ(j.outside_unit_circle, 1);
  EXPECT_FALSE(j.schur_stable);
  EXPECT_THAT(j.note, ::testing::HasSubstr("product of that row's root moduli is 1"));
  EXPECT_THAT(j.note, ::testing::Not(::testing::HasSubstr("1/mu")));
}

TEST(DigitalLoop, AScanUnstableWhereItStartsStopsThere) {
  const Case& c = kCases[0];  // T = 0.1 > T_max(R = 0) = 0.0668: unstable already at D = 0
  const StabilityBound d = DelayMax(PlantOf(c), GainsOf(c), Sampled(0.1));
  ASSERT_TRUE(d.value);
  EXPECT_EQ(*d.value, 0.0);
  EXPECT_EQ(d.scanned_to, 0.0);
  EXPECT_EQ(d.crossing, StabilityLoss::kNone);
}

TEST(DigitalLoop, TinyFilterAndDifferenceTendToTheGyroLoop) {
  const Case& c = kCases[1];
  const LinearPlant p = PlantOf(c);
  const double gyro = SpectralRadius(p, GainsOf(c), Sampled(0.05));
  DigitalController filtered = Sampled(0.05);
  filtered.derivative_filter = 1e-9;
  EXPECT_NEAR(SpectralRadius(p, GainsOf(c), filtered), gyro, 1e-7);
  // The difference lags the gyro by T/2: at small T both approach the continuous loop.
  DigitalController difference = Sampled(1e-3);
  difference.derivative = DerivativeSource::kDifference;
  EXPECT_NEAR(SpectralRadius(p, GainsOf(c), difference), SpectralRadius(p, GainsOf(c), Sampled(1e-3)),
              1e-5);
}

TEST(DigitalSummary, AnalysesTheLoopAtTheGivenController) {
  const Case& c = kCases[2];
  DigitalController d = Sampled(0.31, 0.0);
  const DigitalSummary s = AnalyseDigital(ModelOf(c), ControllerWith(GainsOf(c)), d);
  ASSERT_TRUE(s.loop && s.jury);
  EXPECT_TRUE(s.stable);
  EXPECT_EQ(s.jury->outside_unit_circle, 0);
  EXPECT_LT(Relative(s.loop->spectral_radius, c.radius_r0), 1e-12);
  ASSERT_TRUE(s.sample_period_max.value && s.delay_max.value);
  EXPECT_LT(Relative(*s.sample_period_max.value, c.t_max_r0), kReferenceTol);
  EXPECT_LT(Relative(*s.delay_max.value, c.d_max), kReferenceTol);
  const DigitalSummary continuous =
      AnalyseDigital(ModelOf(c), ControllerWith(GainsOf(c)), DigitalController{});
  EXPECT_FALSE(continuous.loop);
  EXPECT_TRUE(continuous.stable);
  ASSERT_TRUE(continuous.delay_max.value);
  EXPECT_LT(Relative(*continuous.delay_max.value, c.margin), kReferenceTol);
}

}  // namespace
}  // namespace wip

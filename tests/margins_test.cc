#include "wip/margins.h"

#include <cmath>

#include "test_utilities/matchers.h"
#include "wip/digital.h"
#include "wip/error.h"

namespace wip {
namespace {

// Agreement with the mpmath reference (tests/data/reference/margins_reference.py, 40 digits, every
// crossing a root of a polynomial in omega or in v = tan(theta / 2), the sampled plant from the
// partial fractions of P(s) / s; its printed values below).
constexpr double kReferenceTol = 1e-9;

struct Crossing {
  double value, frequency;  // the gain margin's factor, or the phase margin's degrees
  double delay_margin;      // phase margins only
};
struct Reference {
  int open_loop_unstable;
  std::vector<Crossing> gain_margins, phase_margins;
  double ms, ms_frequency, mt, mt_frequency;
};
struct Case {
  const char* name;
  Preset preset;
  double zeta, rho, k1, k2, k3;
  Reference continuous, digital;  // digital: T = 0.02, one period of delay (R = 1)
};
const Case kCases[] = {
    {"paper_pd", Preset::kPaper, 10, 0.2, 1.5, 0.05, 0.0,
     {1, {{0.76335877862595419847, 0.0, 0}},
      {{2.6085995789980660069, 1.3668040730909861776, 0.033310298393165089123}},
      22.025463787801414698, 1.3571450597415479985, 22.121654726576667738, 1.3512024775785683313},
     {1, {{0.76335877862595419847, 0.0, 0}, {39.648798756405135449, 19.029043888072527396, 0}},
      {{0.25990306547847105484, 1.3667156137595458497, 0.0033190256868052470941}},
      220.45648334103501521, 1.3666211398291386398, 220.46595638981164422,
      1.3665616643744399033}},
    {"paper_pid", Preset::kPaper, 10, 0.2, 1.5, 0.2, 0.05,
     {1, {{0.79516539440203562341, 0.5, 0}},
      {{9.2612310638429505075, 1.4013598893801820718, 0.11534437090498513452}},
      6.6456308460830818524, 1.2230752832094080398, 7.101877697872037988, 1.1577817819839663497},
     {1, {{0.80454093975608488536, 0.56786207706662486238, 0},
          {43.327242392208564622, 47.539358839930307562, 0}},
      {{6.8512506494842194993, 1.4002948157796456197, 0.08539407585132167897}},
      8.7545259536925045562, 1.2934516995174331315, 9.1150644335288855441,
      1.2551869780578647467}},
    {"readme_robot", Preset::kPhysical, 8, 0.2, 8.21, 3.0, 0.0,
     {1, {{0.48721071863580998782, 0.0, 0}},
      {{50.751756838731469493, 3.3497223297785210603, 0.26443542801530652294}},
      1.1937450444574695911, 2.4153062045826718029, 1.9503425234876199407, 0.28233489441093965231},
     {1, {{0.48721071863580998782, 0.0, 0}, {12.960238833383010616, 50.719862903044411986, 0}},
      {{45.01309972813784522, 3.3503091229325060023, 0.23449382369138382934}},
      1.3155510300826418483, 2.8256966073381657456, 1.9658587575726129432,
      0.86606977520502443706}},
};

Model ModelOf(const Case& c) { return Model(Params(c.zeta, c.rho), c.preset); }
Gains GainsOf(const Case& c) { return Gains{c.k1, c.k2, c.k3, 0.0}; }
LinearPlant PlantOf(const Case& c) { return LinearisePlant(ModelOf(c), ControllerWith(GainsOf(c))); }
DigitalController Continuous() { return DigitalController{}; }
DigitalController OnePeriodLate() {
  DigitalController d;
  d.sample_period = 0.02;
  d.delay_fraction = 1.0;
  return d;
}
Gains Scaled(Gains g, double f) {
  g.k1 *= f;
  g.k2 *= f;
  g.k3 *= f;
  return g;
}
// Relative agreement, absolute where the reference is 0 (a crossing at omega = 0).
void ExpectClose(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, kReferenceTol * std::max(1.0, std::fabs(want))) << what;
}

void ExpectReference(const LoopMargins& m, const Reference& r, const std::string& name) {
  EXPECT_EQ(m.open_loop_unstable_poles, r.open_loop_unstable) << name;
  ASSERT_EQ(m.gain_margins.size(), r.gain_margins.size()) << name;
  for (size_t i = 0; i < r.gain_margins.size(); ++i) {
    ExpectClose(m.gain_margins[i].factor, r.gain_margins[i].value, name + " gain margin");
    ExpectClose(m.gain_margins[i].frequency, r.gain_margins[i].frequency, name + " its frequency");
    EXPECT_EQ(m.gain_margins[i].lower, r.gain_margins[i].value < 1.0) << name;
  }
  ASSERT_EQ(m.phase_margins.size(), r.phase_margins.size()) << name;
  for (size_t i = 0; i < r.phase_margins.size(); ++i) {
    ExpectClose(m.phase_margins[i].degrees, r.phase_margins[i].value, name + " phase margin");
    ExpectClose(m.phase_margins[i].frequency, r.phase_margins[i].frequency, name + " crossover");
    ExpectClose(m.phase_margins[i].delay_margin, r.phase_margins[i].delay_margin, name + " delay");
  }
  ExpectClose(m.sensitivity.value, r.ms, name + " Ms");
  ExpectClose(m.sensitivity.frequency, r.ms_frequency, name + " Ms frequency");
  ExpectClose(m.complementary.value, r.mt, name + " Mt");
  ExpectClose(m.complementary.frequency, r.mt_frequency, name + " Mt frequency");
}

TEST(Margins, EveryCrossingAndPeakAgreesWithThePolynomialReference) {
  for (const Case& c : kCases) {
    ExpectReference(MarginsOf(PlantOf(c), GainsOf(c), Continuous()), c.continuous,
                    std::string(c.name) + " continuous");
    ExpectReference(MarginsOf(PlantOf(c), GainsOf(c), OnePeriodLate()), c.digital,
                    std::string(c.name) + " digital");
  }
}

// Every gain scaled by a gain margin closes the loop on the boundary at its frequency: a root of
// the continuous loop on the imaginary axis, a multiplier of the one-period map on the unit circle.
TEST(Margins, GainsScaledByEachGainMarginPutTheClosedLoopOnTheBoundaryAtItsFrequency) {
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    for (const GainMargin& gm : MarginsOf(p, GainsOf(c), Continuous()).gain_margins) {
      const auto roots = ContinuousDelayMargin(p, Scaled(GainsOf(c), gm.factor), Continuous()).roots;
      double best = INFINITY;
      for (const auto& s : roots) {
        best = std::min(best, std::abs(s - std::complex<double>(0.0, gm.frequency)));
      }
      EXPECT_LT(best, 1e-8) << c.name << " continuous factor " << gm.factor;
    }
    const DigitalController d = OnePeriodLate();
    for (const GainMargin& gm : MarginsOf(p, GainsOf(c), d).gain_margins) {
      const DigitalLoop loop = DiscretiseLoop(p, Scaled(GainsOf(c), gm.factor), d);
      const std::complex<double> at = std::polar(1.0, gm.frequency * d.sample_period);
      double best = INFINITY;
      for (const auto& mu : loop.multipliers) best = std::min(best, std::abs(mu - at));
      EXPECT_LT(best, 1e-8) << c.name << " digital factor " << gm.factor;
      EXPECT_NEAR(loop.spectral_radius, 1.0, 1e-8) << c.name << " digital factor " << gm.factor;
    }
  }
}

// The continuous loop's delay margin, the least PM / omega_c, is digital.h's exact margin.
TEST(Margins, ContinuousDelayMarginIsTheExactMarginOfTheDelayedLoop) {
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    const LoopMargins m = MarginsOf(p, GainsOf(c), Continuous());
    const DelayMargin exact = ContinuousDelayMargin(p, GainsOf(c), Continuous());
    ASSERT_TRUE(m.delay_margin && exact.value) << c.name;
    EXPECT_NEAR(*m.delay_margin, *exact.value, 1e-10 * *exact.value) << c.name;
    EXPECT_FALSE(m.exact_delay_margin) << c.name;
  }
}

// The digital loop's PM / omega_c is exact only for whole periods: the field says so, and beside it
// stands D_max - D of the one-period map.
TEST(Margins, DigitalDelayMarginIsReportedBesideTheExactOneFromTheOnePeriodMap) {
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    const LoopMargins m = MarginsOf(p, GainsOf(c), OnePeriodLate());
    EXPECT_THAT(m.delay_margin_note, ::testing::HasSubstr("whole sample periods")) << c.name;
    const StabilityBound dmax = DelayMax(p, GainsOf(c), OnePeriodLate());
    ASSERT_TRUE(m.exact_delay_margin && dmax.value) << c.name;
    EXPECT_DOUBLE_EQ(*m.exact_delay_margin, *dmax.value - 0.02) << c.name;
  }
}

// An extra delay of k whole periods multiplies the sampled L by z^-k exactly, so the closed loop
// (the one-period map with the delay's commands in flight) is stable with floor(DM / T) extra
// periods and unstable with one more.
TEST(Margins, DigitalDelayMarginInWholePeriodsIsConfirmedByTheOnePeriodMap) {
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    const DigitalController d = OnePeriodLate();
    const LoopMargins m = MarginsOf(p, GainsOf(c), d);
    ASSERT_TRUE(m.delay_margin) << c.name;
    const double periods = *m.delay_margin / d.sample_period;
    DigitalController later = d;
    later.delay_fraction = 1.0 + std::floor(periods);
    EXPECT_LT(DiscretiseLoop(p, GainsOf(c), later).radius_excess, 0.0) << c.name;
    later.delay_fraction = 1.0 + std::ceil(periods);
    EXPECT_GT(DiscretiseLoop(p, GainsOf(c), later).radius_excess, 0.0) << c.name;
  }
}

// PD on flat ground: at omega = 0 (z = 1) L = b k1 / a21, so the lower margin is k1* / k1 with
// a21 + b k1* = 0, the k1 below which the pendulum falls.
TEST(Margins, LowerGainMarginOfPdOnFlatGroundIsTheThresholdOverK1) {
  for (const Case& c : kCases) {
    if (c.k3 != 0.0) continue;
    const LinearPlant p = PlantOf(c);
    const double k1_star = -p.a21 / p.b;
    for (const DigitalController& d : {Continuous(), OnePeriodLate()}) {
      const LoopMargins m = MarginsOf(p, GainsOf(c), d);
      ASSERT_FALSE(m.gain_margins.empty()) << c.name;
      EXPECT_TRUE(m.gain_margins.front().lower) << c.name;
      EXPECT_EQ(m.gain_margins.front().frequency, 0.0) << c.name;
      EXPECT_NEAR(m.gain_margins.front().factor, k1_star / c.k1, 1e-12) << c.name;
      EXPECT_NEAR(p.a21 + p.b * k1_star, 0.0, 1e-12) << c.name;
    }
  }
}

// Z = N + P against the closed loop's own roots, for the stable loops, for gains scaled below the
// lower margin or above the upper one (unstable) and between them (stable), and on an incline.
TEST(Margins, NyquistCountMatchesTheClosedLoopsRootsInsideAndOutsideTheGainMargins) {
  const Model incline(Params(10, 0.2), Preset::kPhysical, Incline{0.1});
  for (const Case& c : kCases) {
    const LinearPlant p = PlantOf(c);
    for (const DigitalController& d : {Continuous(), OnePeriodLate()}) {
      double lower = 0.0, upper = INFINITY;
      for (const GainMargin& gm : MarginsOf(p, GainsOf(c), d).gain_margins) {
        if (gm.lower) lower = std::max(lower, gm.factor);
        if (!gm.lower) upper = std::min(upper, gm.factor);
      }
      for (double f : {1.0, 0.4, 0.9, 60.0}) {
        const LoopMargins m = MarginsOf(p, Scaled(GainsOf(c), f), d);
        EXPECT_TRUE(m.nyquist.consistent) << c.name << " factor " << f << ": " << m.nyquist.note;
        EXPECT_EQ(m.nyquist.closed_loop_unstable_roots == 0, f > lower && f < upper)
            << c.name << " factor " << f;
      }
      const LoopMargins m = AnalyseMargins(incline, ControllerWith(GainsOf(c)), d);
      EXPECT_TRUE(m.nyquist.consistent) << c.name << " incline: " << m.nyquist.note;
    }
  }
}

// The sampled L(z) broken at the command is the one-period map's loop: 1 + L = 0 exactly at the
// map's multipliers, for every derivative and delay option (the map's own state-space, not L).
TEST(Margins, SampledLoopVanishesOnePlusLAtTheOnePeriodMapsMultipliers) {
  const LinearPlant p = PlantOf(kCases[1]);
  for (auto source : {DerivativeSource::kGyro, DerivativeSource::kDifference}) {
    for (double tf : {0.0, 0.05}) {
      for (double r : {0.0, 0.4, 1.0, 2.7}) {
        DigitalController d;
        d.sample_period = 0.05;
        d.delay_fraction = r;
        d.derivative = source;
        d.derivative_filter = tf;
        const OpenLoop l = BreakLoop(p, GainsOf(kCases[1]), d);
        for (const auto& mu : DiscretiseLoop(p, GainsOf(kCases[1]), d).multipliers) {
          if (std::abs(mu) < 1e-6) continue;
          std::complex<double> n = 0.0, den = 0.0;
          for (double x : l.L.num) n = n * mu + x;
          for (double x : l.L.den) den = den * mu + x;
          EXPECT_LT(std::abs(den + n), 1e-9 * (std::abs(den) + std::abs(n)))
              << "r " << r << " tf " << tf << " mu " << mu;
        }
      }
    }
  }
}

// A short period: L(z) is evaluated in the delta variable (z - 1) / T and the crossings are found
// on a scan beside the polynomial's roots, so the sampled margins tend to the continuous ones as
// T -> 0, by O(T) (the hold and the one-period delay: a lag of 1.5 T), and each gain margin still
// closes the one-period map on the unit circle.
TEST(Margins, ShortPeriodsMarginsTendToTheContinuousOnesAndStillCloseTheLoop) {
  const Case& c = kCases[1];  // PID: the lower margin at a frequency > 0
  const LinearPlant p = PlantOf(c);
  const LoopMargins cont = MarginsOf(p, GainsOf(c), Continuous());
  for (double T : {1e-3, 1e-4, 1e-5}) {
    DigitalController d;
    d.sample_period = T;
    d.delay_fraction = 1.0;
    const LoopMargins m = MarginsOf(p, GainsOf(c), d);
    ASSERT_EQ(m.gain_margins.size(), 2u) << T;  // the lower one and an upper one ~ 1 / T
    ASSERT_EQ(m.phase_margins.size(), 1u) << T;
    const auto close = [&](double got, double want) { return std::fabs(got / want - 1.0) < 20.0 * T; };
    EXPECT_TRUE(close(m.gain_margins[0].factor, cont.gain_margins[0].factor)) << T;
    EXPECT_TRUE(close(m.gain_margins[0].frequency, cont.gain_margins[0].frequency)) << T;
    EXPECT_TRUE(close(m.phase_margins[0].degrees, cont.phase_margins[0].degrees)) << T;
    EXPECT_TRUE(close(m.phase_margins[0].frequency, cont.phase_margins[0].frequency)) << T;
    EXPECT_TRUE(close(*m.delay_margin, *cont.delay_margin)) << T;
    EXPECT_GT(m.gain_margins[1].factor, 0.1 / T) << T;
    EXPECT_TRUE(m.nyquist.consistent) << T;
    for (const GainMargin& gm : m.gain_margins) {
      const DigitalLoop loop = DiscretiseLoop(p, Scaled(GainsOf(c), gm.factor), d);
      double best = INFINITY;
      for (const auto& mu : loop.multipliers) {
        best = std::min(best, std::abs(mu - std::polar(1.0, gm.frequency * T)));
      }
      EXPECT_LT(best, 1e-8) << T << " factor " << gm.factor;
    }
  }
}

TEST(Margins, RefusesSoftGroundAndBadControllersNamingTheField) {
  const Model soft(Params(10, 0.2), Preset::kPaper, Soft{0.1});
  EXPECT_INVALID_ARGUMENT(AnalyseMargins(soft, ControllerWith(GainsOf(kCases[0])), Continuous()),
                          "surface", "flat or incline");
  DigitalController d;
  d.sample_period = -0.1;
  EXPECT_INVALID_ARGUMENT(MarginsOf(PlantOf(kCases[0]), GainsOf(kCases[0]), d), "sample_period",
                          "sample_period = -0.1");
}

}  // namespace
}  // namespace wip

// Stability maps and sweeps of the digital loop (issue 27 item 6): sample_period, delay and
// delay_fraction as parameters, the map's traced boundary against SamplePeriodMax, DelayMax and
// the continuous delay margin, the classification, and the refusals.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "wip/digital.h"
#include "wip/digital_parameter.h"
#include "wip/error.h"
#include "wip/stability_map.h"
#include "wip/sweep.h"

namespace wip {
namespace {

// tests/data/reference/digital_reference.py's values for the paper's PD gains (k1 1.5, k2 0.05,
// model paper, zeta 10, rho 0.2), as tests/digital_test.cc holds them: T_max with R = 0 and
// R = 1, D_max at T = 0.033, and the continuous loop's delay margin.
constexpr double kTmaxR0 = 0.06681541024398907508964575;
constexpr double kTmaxR1 = 0.02221404327303447439217427;
constexpr double kDmaxAt0033 = 0.01679854737640238408222051;
constexpr double kContinuousMargin = 0.03331029839316508912316359;
// The boundary is root-found by TOMS 748 to full double precision, as the bounds are: 1e-9
// relative is the reference's tolerance in digital_test.cc.
constexpr double kTol = 1e-9;

const Model kPaper(Params(10, 0.2), Preset::kPaper);
Controller PaperPd() { return ControllerWith(kPaperPdGains); }
double Relative(double got, double want) { return std::fabs(got - want) / std::fabs(want); }

MapOptions DigitalMap(MapAxis x, MapAxis y) {
  MapOptions o;
  o.x = x;
  o.y = y;
  o.metric = MapMetric::kSpectralRadius;
  o.threads = 1;
  return o;
}

// The smallest boundary point on the grid row y = yv (along x), or on the column x = xv.
double FirstOnRow(const MapSummary& s, double yv) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : s.boundary) {
    if (p[1] == yv && std::find(s.xs.begin(), s.xs.end(), p[0]) == s.xs.end()) best = std::min(best, p[0]);
  }
  return best;
}
double FirstOnColumn(const MapSummary& s, double xv) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : s.boundary) {
    if (p[0] == xv && std::find(s.ys.begin(), s.ys.end(), p[1]) == s.ys.end()) best = std::min(best, p[1]);
  }
  return best;
}

TEST(DigitalMap, PeriodFractionBoundaryIsTheLongestSamplePeriodAtRZeroAndOne) {
  const MapSummary s = StabilityMap(
      kPaper, PaperPd(),
      DigitalMap({Parameter::kSamplePeriod, 0.0, 0.1, 41}, {Parameter::kDelayFraction, 0.0, 1.0, 3}));
  ASSERT_TRUE(s.digital);
  const double r0 = FirstOnRow(s, 0.0), r1 = FirstOnRow(s, 1.0);
  EXPECT_LT(Relative(r0, kTmaxR0), kTol) << r0;
  EXPECT_LT(Relative(r1, kTmaxR1), kTol) << r1;
  // SamplePeriodMax at the same gains, the library's own bound.
  const LinearPlant p = LinearisePlant(kPaper, PaperPd());
  DigitalController d;
  d.delay_fraction = 1.0;
  EXPECT_LT(Relative(r1, *SamplePeriodMax(p, kPaperPdGains, d).value), kTol);
}

TEST(DigitalMap, GainPeriodBoundaryAtTheGainsColumnIsTheLongestSamplePeriod) {
  // k1 in [1, 2] with 1.5 a grid value, k2 = 0.05: the column k1 = 1.5 crosses at T_max(R = 0).
  const MapSummary s = StabilityMap(
      kPaper, PaperPd(),
      DigitalMap({Parameter::kK1, 1.0, 2.0, 11}, {Parameter::kSamplePeriod, 0.0, 0.2, 21}));
  ASSERT_EQ(s.xs[5], 1.5);
  const double t = FirstOnColumn(s, 1.5);
  EXPECT_LT(Relative(t, kTmaxR0), kTol) << t;
  // Every other column's crossing within the range is its own gains' T_max.
  int checked = 0;
  for (size_t ix = 0; ix < s.xs.size(); ++ix) {
    Controller c = PaperPd();
    c.gains.k1 = s.xs[ix];
    const StabilityBound b =
        SamplePeriodMax(LinearisePlant(kPaper, c), c.gains, DigitalController{});
    ASSERT_TRUE(b.value);
    if (*b.value == 0.0 || *b.value >= 0.2) continue;  // unstable at T = 0, or beyond the map
    EXPECT_LT(Relative(FirstOnColumn(s, s.xs[ix]), *b.value), kTol) << s.xs[ix] << " " << *b.value;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST(DigitalMap, PeriodDelayBoundaryIsTheLargestDelayAndAtTZeroTheContinuousMargin) {
  const MapSummary s = StabilityMap(
      kPaper, PaperPd(),
      DigitalMap({Parameter::kSamplePeriod, 0.0, 0.099, 31}, {Parameter::kDelay, 0.0, 0.05, 26}));
  EXPECT_EQ(s.outside_domain_points, 0);
  // Row D = 0: T_max with no delay; column T = 0: the continuous loop's delay margin.
  EXPECT_LT(Relative(FirstOnRow(s, 0.0), kTmaxR0), kTol);
  EXPECT_LT(Relative(FirstOnColumn(s, 0.0), kContinuousMargin), kTol);
  // Column T = 0.033 (a grid value to rounding): DelayMax at that T, and the reference.
  const double T = s.xs[10];
  ASSERT_NEAR(T, 0.033, 1e-15);
  DigitalController d;
  d.sample_period = T;
  const StabilityBound b = DelayMax(LinearisePlant(kPaper, PaperPd()), kPaperPdGains, d);
  ASSERT_TRUE(b.value);
  EXPECT_LT(Relative(FirstOnColumn(s, T), *b.value), kTol);
  EXPECT_LT(Relative(FirstOnColumn(s, T), kDmaxAt0033), 1e-8);  // 0.033 to rounding
}

TEST(DigitalMap, PointsWellInsideAndOutsideAreClassifiedByTheMultipliers) {
  const MapSummary s = StabilityMap(
      kPaper, PaperPd(),
      DigitalMap({Parameter::kSamplePeriod, 0.0, 0.1, 11}, {Parameter::kDelay, 0.0, 0.05, 11}));
  const size_t nx = s.xs.size();
  const auto at = [&](size_t ix, size_t iy) { return iy * nx + ix; };
  EXPECT_EQ(s.schur[at(0, 0)], 1);   // T = 0, D = 0: the continuous PD loop is stable
  EXPECT_EQ(s.spectral_radius[at(0, 0)], 1.0);
  EXPECT_EQ(s.schur[at(0, 10)], 0);  // T = 0, D = 0.05 > the margin 0.0333
  EXPECT_EQ(s.schur[at(3, 0)], 1);   // T = 0.03 < T_max, no delay
  EXPECT_LT(s.spectral_radius[at(3, 0)], 1.0);
  EXPECT_EQ(s.schur[at(8, 0)], 0);   // T = 0.08 > T_max
  EXPECT_GT(s.spectral_radius[at(8, 0)], 1.0);
  EXPECT_EQ(s.schur[at(3, 10)], 0);  // T = 0.03, D = 0.05
  // Every classified point: the verdict is the sign of max|mu| - 1 (T > 0).
  for (size_t k = 0; k < s.schur.size(); ++k) {
    if (s.xs[k % nx] > 0.0) {
      EXPECT_EQ(s.schur[k] == 1, s.radius_excess[k] < 0.0) << k;
    }
  }
}

TEST(DigitalMap, ResultsDoNotDependOnTheThreadCount) {
  MapOptions o = DigitalMap({Parameter::kK2, 0.0, 1.0, 12}, {Parameter::kSamplePeriod, 0.0, 0.2, 9});
  const MapSummary one = StabilityMap(kPaper, PaperPd(), o);
  o.threads = 2;
  const MapSummary two = StabilityMap(kPaper, PaperPd(), o);
  EXPECT_EQ(one.spectral_radius.size(), two.spectral_radius.size());
  for (size_t k = 0; k < one.spectral_radius.size(); ++k) {
    EXPECT_EQ(std::isnan(one.spectral_radius[k]), std::isnan(two.spectral_radius[k]));
    if (!std::isnan(one.spectral_radius[k])) {
      EXPECT_EQ(one.spectral_radius[k], two.spectral_radius[k]);
    }
  }
  EXPECT_EQ(one.schur, two.schur);
  EXPECT_EQ(one.boundary, two.boundary);
}

TEST(DigitalMap, FixedSettingsComeFromTheControllerAndADelayBeyondTheBoundIsNotClassified) {
  // A fixed fraction R = 1 on a (k1, T) map: the column k1 = 1.5 crosses at T_max(R = 1).
  MapOptions o = DigitalMap({Parameter::kK1, 1.0, 2.0, 3}, {Parameter::kSamplePeriod, 0.0, 0.05, 11});
  o.digital.delay_fraction = 1.0;
  const MapSummary s = StabilityMap(kPaper, PaperPd(), o);
  EXPECT_LT(Relative(FirstOnColumn(s, 1.5), kTmaxR1), kTol);
  // D up to 1 with T from 0 to 0.002: D > 256 T at the small periods.
  const MapSummary far = StabilityMap(
      kPaper, PaperPd(),
      DigitalMap({Parameter::kSamplePeriod, 0.0, 0.002, 3}, {Parameter::kDelay, 0.0, 1.0, 3}));
  EXPECT_GT(far.outside_domain_points, 0);
  EXPECT_NE(far.message.find("not classified"), std::string::npos);
}

TEST(DigitalMap, BadAxesAndMetricsAreRefusedNamingTheField) {
  const auto refused = [&](const MapOptions& o, const std::string& field) {
    try {
      StabilityMap(kPaper, PaperPd(), o);
      ADD_FAILURE() << "not refused: " << field;
    } catch (const invalid_argument& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  refused(DigitalMap({Parameter::kSamplePeriod, 0.0, 200.0, 5}, {Parameter::kK1, 1, 2, 5}), "x");
  refused(DigitalMap({Parameter::kK1, 1, 2, 5}, {Parameter::kDelay, -0.1, 0.1, 5}), "y");
  refused(DigitalMap({Parameter::kK1, 1, 2, 5}, {Parameter::kDelayFraction, 0, 300, 5}), "y");
  refused(DigitalMap({Parameter::kSamplePeriod, 0, 1e-6, 5}, {Parameter::kK1, 1, 2, 5}), "x");
  refused(DigitalMap({Parameter::kDelay, 0, 1, 5}, {Parameter::kDelayFraction, 0, 1, 5}), "y");
  MapOptions continuous_metric =
      DigitalMap({Parameter::kSamplePeriod, 0, 0.1, 5}, {Parameter::kK1, 1, 2, 5});
  continuous_metric.metric = MapMetric::kHurwitz;
  refused(continuous_metric, "metric");
  MapOptions no_period = DigitalMap({Parameter::kK2, 0, 1, 5}, {Parameter::kK1, 1, 2, 5});
  refused(no_period, "metric");
  try {
    ParseMapAxis("x", "sample_period:0:-1:10");
    ADD_FAILURE();
  } catch (const invalid_argument& e) {
    EXPECT_EQ(e.field(), "x");
    EXPECT_NE(std::string(e.what()).find("sample_period"), std::string::npos) << e.what();
  }
  // Soft ground has no digital loop linearisation.
  try {
    StabilityMap(Model(Params(10, 0.2), Preset::kPaper, Soft{0.1}), PaperPd(),
                 DigitalMap({Parameter::kSamplePeriod, 0, 0.1, 5}, {Parameter::kK1, 1, 2, 5}));
    ADD_FAILURE();
  } catch (const invalid_argument& e) {
    EXPECT_EQ(e.field(), "surface");
  }
}

TEST(DigitalParameter, EachSettingReadsBackTheValueAppliedAndTheDelayIsOneSetting) {
  Model m = kPaper;
  Controller c = PaperPd();
  DigitalController d;
  Apply(Parameter::kSamplePeriod, 0.04, &m, &c, &d);
  EXPECT_EQ(Get(Parameter::kSamplePeriod, m, c, d), 0.04);
  Apply(Parameter::kDelayFraction, 0.5, &m, &c, &d);
  EXPECT_EQ(Get(Parameter::kDelayFraction, m, c, d), 0.5);
  EXPECT_EQ(Get(Parameter::kDelay, m, c, d), 0.02);
  Apply(Parameter::kDelay, 0.01, &m, &c, &d);
  EXPECT_FALSE(d.delay_fraction.has_value());
  EXPECT_EQ(Get(Parameter::kDelayFraction, m, c, d), 0.25);
  Apply(Parameter::kK1, 2.0, &m, &c, &d);
  EXPECT_EQ(c.gains.k1, 2.0);
  // Without a digital controller a digital parameter is the continuous law's 0 and not applied.
  EXPECT_EQ(Get(Parameter::kDelay, m, c), 0.0);
  EXPECT_THROW(Apply(Parameter::kDelay, 0.1, &m, &c), invalid_argument);
  EXPECT_TRUE(IsDigital(Parameter::kDelayFraction));
  EXPECT_FALSE(IsDigital(Parameter::kK1));
}

TEST(DigitalSweep, SpectralRadiusAlongThePeriodCrossesOneAtTheLongestSamplePeriod) {
  SweepOptions o;
  o.parameter = Parameter::kSamplePeriod;
  o.from = 0.0;
  o.to = 0.1;
  o.steps = 101;
  o.quantity = SweepQuantity::kSpectralRadius;
  o.threads = 1;
  const SweepSummary s = Sweep(kPaper, PaperPd(), o);
  ASSERT_EQ(s.rows.size(), 101u);
  EXPECT_TRUE(s.rows[0].loop.stable);  // T = 0: the continuous verdict
  for (const SweepRow& row : s.rows) {
    ASSERT_TRUE(row.loop.classified);
    if (row.value > 0.0) {
      EXPECT_EQ(row.loop.stable, row.value < kTmaxR0) << row.value;
      EXPECT_EQ(row.loop.stable, row.loop.spectral_radius < 1.0);
    }
  }
  // Against SpectralRadius at a row.
  DigitalController d;
  d.sample_period = s.rows[33].value;
  EXPECT_EQ(s.rows[33].loop.spectral_radius,
            SpectralRadius(LinearisePlant(kPaper, PaperPd()), kPaperPdGains, d));
}

TEST(DigitalSweep, ADigitalParameterNeedsTheSpectralRadiusAndTheRadiusASamplePeriod) {
  const auto field_of = [&](const SweepOptions& o) {
    try {
      Sweep(kPaper, PaperPd(), o);
    } catch (const invalid_argument& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  SweepOptions o;
  o.parameter = Parameter::kDelay;
  o.from = 0.0;
  o.to = 0.05;
  o.steps = 5;
  o.quantity = SweepQuantity::kEquilibria;
  EXPECT_EQ(field_of(o), "quantity");
  o.quantity = SweepQuantity::kSpectralRadius;
  EXPECT_EQ(field_of(o), "quantity");  // no sample period
  o.digital.sample_period = 0.02;
  EXPECT_EQ(field_of(o), "accepted");
  o.to = 200.0;
  EXPECT_EQ(field_of(o), "to");
  o.parameter = Parameter::kK1;
  o.from = 1.0;
  o.to = 2.0;
  o.digital = DigitalController{};
  EXPECT_EQ(field_of(o), "quantity");
}

}  // namespace
}  // namespace wip

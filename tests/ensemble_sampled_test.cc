// The ensemble engine under the digital controller (issue 27 item 6): the SIMD lanes give the
// scalar engine's fates, steps and evaluations one for one on every digital setting; the sampled
// fates tend to the continuous ones as T -> 0; at the paper's PD gains a small initial state is
// caught below T_max (digital.h) and not caught above it; bad settings are refused by name.
#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/basin.h"
#include "wip/digital.h"
#include "wip/ensemble.h"
#include "wip/simulation.h"

namespace wip {
namespace {

using testing::Pd;
using testing::Pid;

const Params kParams(reference::kZeta, reference::kRho);

FateOptions W1Fate() {
  FateOptions o;
  o.tau_end = 200.0;
  o.rtol = 1e-8;
  return o;
}

std::vector<std::array<double, 2>> Cells(int n) {
  std::vector<std::array<double, 2>> cells;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) cells.push_back({-1.5 + 3.0 * (i + 0.5) / n, -1.5 + 3.0 * (j + 0.5) / n});
  return cells;
}

DigitalController Sampled(double T, double R = 0.0) {
  DigitalController d;
  d.sample_period = T;
  d.delay_fraction = R;
  return d;
}

struct SampledCase {
  const char* name;
  Controller controller;
  DigitalController digital;
};

std::vector<SampledCase> Cases() {
  std::vector<SampledCase> cases = {
      {"PD, T 0.05", Pd(2.5, 0.3), Sampled(0.05)},
      {"PD, T 0.02, half a period of delay", Pd(2.5, 0.3), Sampled(0.02, 0.5)},
      {"PD, T 0.01, one period of delay", Pd(2.5, 0.3), Sampled(0.01, 1.0)},
      {"PD, T 0.01, 2.5 periods of delay", Pd(2.5, 0.3), Sampled(0.01, 2.5)},
      {"PID, T 0.05", Pid(1.5, 0.2, 0.05), Sampled(0.05)},
  };
  SampledCase difference{"PD, difference, filtered", Pd(2.5, 0.3), Sampled(0.03, 0.25)};
  difference.digital.derivative = DerivativeSource::kDifference;
  difference.digital.derivative_filter = 0.05;
  cases.push_back(difference);
  SampledCase clamp{"PID, saturated, clamp", Pid(1.5, 0.2, 0.05), Sampled(0.04, 1.0)};
  clamp.controller.torque_limit = 0.6;
  clamp.digital.anti_windup = AntiWindup::kClamp;
  cases.push_back(clamp);
  return cases;
}

TEST(SampledEnsemble, TheLanesGiveTheScalarEnginesFatesStepsAndEvaluations) {
  const Model m(kParams, Preset::kPaper);
  const auto cells = Cells(24);
  for (const SampledCase& c : Cases()) {
    FateOptions o = W1Fate();
    o.tau_end = 60.0;
    const auto lanes = ClassifyEnsemble(m, c.controller, c.digital, cells, o, Engine::kSimd);
    const auto scalar = ClassifyEnsemble(m, c.controller, c.digital, cells, o, Engine::kScalar);
    ASSERT_EQ(lanes.size(), scalar.size());
    int caught = 0, fell = 0;
    for (size_t i = 0; i < lanes.size(); ++i) {
      ASSERT_EQ(lanes[i].fate, scalar[i].fate) << c.name << ", cell " << i;
      EXPECT_EQ(lanes[i].steps, scalar[i].steps) << c.name << ", cell " << i;
      EXPECT_EQ(lanes[i].rhs_evaluations, scalar[i].rhs_evaluations) << c.name << ", cell " << i;
      EXPECT_NEAR(lanes[i].tau, scalar[i].tau, 1e-9 * (1.0 + scalar[i].tau)) << c.name << ", cell " << i;
      caught += lanes[i].fate == Fate::kCaught;
      fell += lanes[i].fate == Fate::kFell;
    }
    EXPECT_GT(caught, 0) << c.name;  // both fates occur: the comparison means something
    EXPECT_GT(fell, 0) << c.name;
  }
}

TEST(SampledEnsemble, TheFatesTendToTheContinuousOnesAsThePeriodShrinks) {
  // The cells whose fate differs from the continuous flow's lie along the basin's boundary, in a
  // band that narrows with T: fewer at each halving, and at T = 1e-3 under 2 % of the grid.
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(2.5, 0.3);
  const auto cells = Cells(40);
  const auto continuous = ClassifyEnsemble(m, c, cells, W1Fate());
  std::vector<int> differing;
  for (double T : {0.04, 0.01, 0.001}) {
    const auto sampled = ClassifyEnsemble(m, c, Sampled(T), cells, W1Fate());
    int n = 0;
    for (size_t i = 0; i < cells.size(); ++i) n += sampled[i].fate != continuous[i].fate;
    differing.push_back(n);
  }
  EXPECT_GT(differing[0], differing[2]) << differing[0] << " " << differing[1] << " " << differing[2];
  EXPECT_GE(differing[1], differing[2]);
  EXPECT_LT(differing[2], static_cast<int>(cells.size()) / 50);
}

TEST(SampledEnsemble, ASmallAngleIsCaughtBelowTheLongestPeriodAndNotAbove) {
  // T_max of the paper's PD gains (tests/data/reference/digital_reference.py): 0.0668154102439889
  // with no delay, 0.0222140432730296 with one period. Just inside, the multipliers' modulus is
  // 1 - O(1e-3) a period: long horizons, and a catch ball the decay reaches.
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(1.5, 0.05);
  FateOptions o = W1Fate();
  o.tau_end = 3000.0;
  o.caught_radius = 2e-3;
  for (const auto& [t_max, R] : {std::pair{0.0668154102439889, 0.0}, std::pair{0.0222140432730296, 1.0}}) {
    const auto inside = ClassifyEnsemble(m, c, Sampled(0.97 * t_max, R), {{0.01, 0.0}}, o);
    const auto outside = ClassifyEnsemble(m, c, Sampled(1.03 * t_max, R), {{0.01, 0.0}}, o);
    EXPECT_EQ(inside[0].fate, Fate::kCaught) << "R " << R;
    EXPECT_NE(outside[0].fate, Fate::kCaught) << "R " << R;
  }
}

// The lanes against the scalar hybrid simulation (SimulateSampled, digital_controller.h's
// SampledLaw): the same fate for every initial state on a line across the basin's edge (none
// starts in the catch ball, which the simulation counts only when entered), the delay given
// as a fraction or in time (0.036 = 3 T at T = 0.012, whose quotient is 2.9999999999999996).
Fate SimulatedFate(const Model& m, const Controller& c, const DigitalController& d,
                   const std::array<double, 2>& cell, const FateOptions& f) {
  SimulateOptions o;
  o.equations = Equations::kReduced;
  o.tau_end = f.tau_end;
  o.rtol = f.rtol;
  o.atol = f.atol;
  o.caught_radius = f.caught_radius;
  o.target_alpha = 0.0;
  o.stop_when_caught = true;
  const SimulateSummary s = SimulateSampled(m, c, d, State{cell[0], cell[1], 0.0, 0.0, 0.0}, o, nullptr);
  if (s.termination == Termination::kCaught) return Fate::kCaught;
  if (s.termination == Termination::kFell) return Fate::kFell;
  return Fate::kUndecided;
}

TEST(SampledEnsemble, TheLanesGiveTheHybridSimulationsFates) {
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(2.5, 0.3);
  DigitalController in_time = Sampled(0.012);
  in_time.delay_fraction.reset();
  in_time.delay = 0.036;
  DigitalController difference = Sampled(0.05, 1.0);
  difference.derivative = DerivativeSource::kDifference;
  FateOptions o = W1Fate();
  o.tau_end = 60.0;
  for (const DigitalController& d : {Sampled(0.05), Sampled(0.012, 3.0), in_time, difference}) {
    std::vector<std::array<double, 2>> cells;
    for (int i = 0; i < 24; ++i) cells.push_back({-1.5 + 3.0 * (i + 0.5) / 24.0, 0.8});
    const auto lanes = ClassifyEnsemble(m, c, d, cells, o);
    int caught = 0, fell = 0;
    for (size_t i = 0; i < cells.size(); ++i) {
      EXPECT_EQ(lanes[i].fate, SimulatedFate(m, c, d, cells[i], o))
          << "T " << d.sample_period << ", D " << d.Delay() << ", alpha0 " << cells[i][0];
      caught += lanes[i].fate == Fate::kCaught;
      fell += lanes[i].fate == Fate::kFell;
    }
    EXPECT_GT(caught, 0);
    EXPECT_GT(fell, 0);
  }
  // The delay in time and as a fraction are one setting: the same steps and evaluations.
  const auto a = ClassifyEnsemble(m, c, in_time, Cells(12), o);
  const auto b = ClassifyEnsemble(m, c, Sampled(0.012, 3.0), Cells(12), o);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].fate, b[i].fate) << i;
    EXPECT_EQ(a[i].rhs_evaluations, b[i].rhs_evaluations) << i;
  }
}

TEST(SampledEnsemble, TheBasinUnderAPeriodHasNoExactAreaAndSaysWhy) {
  const Model m(kParams, Preset::kPaper);
  BasinOptions o;
  o.alpha_points = o.alpha_dot_points = 8;
  o.fate = W1Fate();
  o.digital = Sampled(0.05);
  const BasinSummary s = Basin(m, Pd(1.5, 0.05), o);
  EXPECT_FALSE(s.exact);
  EXPECT_NE(s.exact_message.find("sample"), std::string::npos) << s.exact_message;
  EXPECT_EQ(s.caught + s.fell + s.undecided, 64);
}

TEST(SampledEnsemble, BadSettingsAreRefusedNamingTheField) {
  const Model m(kParams, Preset::kPaper);
  const auto cells = Cells(2);
  EXPECT_INVALID_ARGUMENT(ClassifyEnsemble(m, Pd(1.5, 0.05), Sampled(-0.01), cells, W1Fate()),
                          "sample_period");
  EXPECT_INVALID_ARGUMENT(ClassifyEnsemble(m, Pd(1.5, 0.05), Sampled(NAN), cells, W1Fate()),
                          "sample_period");
  DigitalController filter_without_gain = Sampled(0.05);
  filter_without_gain.derivative_filter = 0.1;
  EXPECT_INVALID_ARGUMENT(ClassifyEnsemble(m, Pd(1.5, 0.0), filter_without_gain, cells, W1Fate()),
                          "derivative_filter");
  BasinOptions o;
  o.digital = Sampled(0.05, 1e6);
  EXPECT_INVALID_ARGUMENT(Basin(m, Pd(1.5, 0.05), o), "delay_fraction");
}

}  // namespace
}  // namespace wip

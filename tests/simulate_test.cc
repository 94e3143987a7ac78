#include "wip/simulate.h"

#include <cmath>

#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/dynamics.h"

namespace wip {
namespace {

using testing::Pd;
using testing::Pid;

const Params kParams(reference::kZeta, reference::kRho);


State Tilt(double alpha) {
  State s;
  s.alpha = alpha;
  return s;
}

TEST(Simulate, FullModelReproducesTheReferenceTrajectory) {
  // trajectories.json case sim-paper-flat; the acceptance check at rtol 1e-12.
  const Model m(kParams, Preset::kPaper);
  for (Method method : {Method::kDopri5, Method::kRk78, Method::kRosenbrock4}) {
    SimulateOptions o;
    o.method = method;
    o.tau_end = 20.0;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    const SimulateSummary s = Simulate(m, Pd(1.5, 0.05), Tilt(0.5), o);
    ASSERT_EQ(s.termination, Termination::kReachedEnd) << ToString(method);
    const auto& r = reference::kSimPaperFlat;
    EXPECT_NEAR(s.final.alpha, r.alpha, 1e-7);
    EXPECT_NEAR(s.final.alpha_dot, r.alpha_dot, 1e-7);
    EXPECT_NEAR(s.final.beta, r.beta, 1e-7);
    EXPECT_NEAR(s.final.beta_dot, r.beta_dot, 1e-7);
    EXPECT_NEAR(s.final.A, r.A, 1e-7);
    EXPECT_EQ(s.tau_final, 20.0);
    EXPECT_GT(s.rhs_evaluations, 6 * s.steps);
  }
}

TEST(Simulate, FullTwoDofModelReproducesTheReducedAlphaTrajectory) {
  for (Preset p : {Preset::kPaper, Preset::kPhysicalL}) {
    for (double eps : {0.0, 0.1}) {
      const Model m(kParams, p, Incline{eps});
      SimulateOptions o;
      o.method = Method::kRk78;
      o.rtol = 1e-12;
      o.atol = 1e-14;
      o.tau_end = 20.0;
      o.dt_out = 0.25;
      SimulateOptions reduced = o;
      reduced.equations = Equations::kReduced;
      const SimulateSummary full = Simulate(m, Pd(1.5, 0.05), Tilt(0.3), o);
      const SimulateSummary red = Simulate(m, Pd(1.5, 0.05), Tilt(0.3), reduced);
      ASSERT_EQ(full.trajectory.size(), red.trajectory.size());
      for (size_t i = 0; i < full.trajectory.size(); ++i) {
        EXPECT_NEAR(full.trajectory[i].state.alpha, red.trajectory[i].state.alpha, 1e-8);
        EXPECT_NEAR(full.trajectory[i].state.alpha_dot, red.trajectory[i].state.alpha_dot, 1e-8);
      }
    }
  }
}

// zeta = 1e-3, rho = 1e3 (the documented extremes): the reduced PID flow's linearization has a
// wheel mode at -4.0e6 beside modes near -0.2 and -2.3 (wip rh), so Dormand-Prince is held to
// |lambda| dt < 3.3 and takes ~1.2e6 steps a unit of tau; the L-stable Rosenbrock method takes its
// steps from the accuracy alone and lands on the same state, sampled output included.
TEST(StiffFlow, RosenbrockAgreesWithDormandPrinceInAThousandthOfItsSteps) {
  const Model m(Params(1e-3, 1e3), Preset::kPaper);
  SimulateOptions o;
  o.tau_end = 1.0;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.dt_out = 0.125;
  o.max_steps = 50'000'000;
  SimulateOptions stiff = o;
  stiff.method = Method::kRosenbrock4;
  const Controller c = Pid(5.0, 2.0, 1.0);
  const SimulateSummary explicit_run = Simulate(m, c, Tilt(0.3), o);
  const SimulateSummary rosenbrock = Simulate(m, c, Tilt(0.3), stiff);
  ASSERT_EQ(explicit_run.termination, Termination::kReachedEnd);
  ASSERT_EQ(rosenbrock.termination, Termination::kReachedEnd);
  EXPECT_GT(explicit_run.steps, 500'000);
  EXPECT_LT(rosenbrock.steps, explicit_run.steps / 1000);
  ASSERT_EQ(explicit_run.trajectory.size(), rosenbrock.trajectory.size());
  for (size_t i = 0; i < rosenbrock.trajectory.size(); ++i) {
    const State& a = explicit_run.trajectory[i].state;
    const State& b = rosenbrock.trajectory[i].state;
    EXPECT_NEAR(b.alpha, a.alpha, 1e-9) << i;
    EXPECT_NEAR(b.alpha_dot, a.alpha_dot, 1e-8) << i;
    EXPECT_NEAR(b.beta, a.beta, 1e-12) << i;
    EXPECT_NEAR(b.beta_dot, a.beta_dot, 1e-10) << i;  // the stiff wheel's own speed
    EXPECT_NEAR(b.A, a.A, 1e-9) << i;
  }
}

TEST(StiffFlow, RosenbrockHasNoFixedStepForm) {
  SimulateOptions o;
  o.method = Method::kRosenbrock4;
  o.fixed_step = true;
  EXPECT_THROW(o.Validate(), invalid_argument);
}

// Global error exponent from three fixed-step runs: log2 |x_h - x_h/2| / |x_h/2 - x_h/4|.
double ObservedOrder(Method method, double h) {
  const Model m(kParams, Preset::kPaper);
  auto final_alpha = [&](double step) {
    SimulateOptions o;
    o.method = method;
    o.fixed_step = true;
    o.step = step;
    o.tau_end = 4.0;
    return Simulate(m, Pd(1.5, 0.05), Tilt(0.5), o).final;
  };
  const State a = final_alpha(h), b = final_alpha(h / 2), c = final_alpha(h / 4);
  const double e1 = std::hypot(a.alpha - b.alpha, a.alpha_dot - b.alpha_dot);
  const double e2 = std::hypot(b.alpha - c.alpha, b.alpha_dot - c.alpha_dot);
  return std::log2(e1 / e2);
}

TEST(Convergence, Rk4ShowsFourthOrderWhenTheStepIsHalved) {
  EXPECT_NEAR(ObservedOrder(Method::kRk4, 0.04), 4.0, 0.15);
}

TEST(Convergence, DormandPrinceShowsFifthOrderWhenTheStepIsHalved) {
  EXPECT_NEAR(ObservedOrder(Method::kDopri5, 0.04), 5.0, 0.2);
}

TEST(UncontrolledIncline, TiltedEquilibriumAndWheelAccelerationMatchReference) {
  const Gains none{0.0, 0.0, 0.0, 0.0};
  Controller c;
  c.gains = none;
  const Model paper(kParams, Preset::kPaper, Incline{reference::kInclineEps});
  const double ap = NearestEquilibrium(paper, none);
  EXPECT_NEAR(ap, reference::kPaperAlphaS, testing::kRootTol);
  EXPECT_NEAR(ReducedWheelAcceleration(paper, c, ap, 0.0, 0.0), reference::kPaperBetaDdotS, 1e-12);
  // ERRATA row 16: the printed alpha_s = +arctan(...) does not solve the paper's own equation.
  EXPECT_GT(std::fabs(StationaryFunction(paper, none, reference::kPaperPrintedAlphaS)), 0.1);

  const Model physical(kParams, Preset::kPhysical, Incline{reference::kInclineEps});
  const double aa = NearestEquilibrium(physical, none);
  EXPECT_NEAR(aa, reference::kPhysicalAlphaS, testing::kRootTol);
  EXPECT_NEAR(ReducedWheelAcceleration(physical, c, aa, 0.0, 0.0), reference::kPhysicalBetaDdotS,
              1e-12);
  // Closed form of ERRATA row 16 (physical): -arctan((1+zeta) sin 2eps / (2(1+(1+zeta)cos^2 eps))).
  const double e = reference::kInclineEps;
  EXPECT_NEAR(aa, -std::atan(11 * std::sin(2 * e) / (2 * (1 + 11 * std::cos(e) * std::cos(e)))),
              1e-14);
}

TEST(UncontrolledIncline, FullModelHoldsTheTiltAndAcceleratesTheWheel) {
  const Gains none{0.0, 0.0, 0.0, 0.0};
  Controller c;
  c.gains = none;
  const Model m(kParams, Preset::kPhysical, Incline{reference::kInclineEps});
  SimulateOptions o;
  o.method = Method::kRk78;
  o.rtol = 1e-13;
  o.atol = 1e-15;
  o.tau_end = 3.0;
  const SimulateSummary s = Simulate(m, c, Tilt(reference::kPhysicalAlphaS), o);
  // A saddle: round-off grows like exp(2.42 tau), still far below 1e-8 at tau = 3.
  EXPECT_NEAR(s.final.alpha, reference::kPhysicalAlphaS, 1e-8);
  EXPECT_NEAR(s.final.beta_dot, reference::kPhysicalBetaDdotS * 3.0, 1e-8);
  EXPECT_NEAR(s.final.beta, 0.5 * reference::kPhysicalBetaDdotS * 9.0, 1e-8);
}

TEST(Events, FallIsLocatedOnTheDenseOutputNotAtAStepEnd) {
  const Model m(kParams, Preset::kPaper);
  for (Method method : {Method::kDopri5, Method::kRk78, Method::kRk4}) {
    SimulateOptions o;
    o.method = method;
    o.step = 0.05;
    o.tau_end = 50.0;
    const SimulateSummary s = Simulate(m, Pd(0.0, 0.0), Tilt(0.1), o);
    ASSERT_EQ(s.termination, Termination::kFell) << ToString(method);
    ASSERT_EQ(s.events.size(), 1u);
    EXPECT_EQ(s.events[0].kind, EventKind::kFall);
    EXPECT_NEAR(s.final.alpha, M_PI / 2, 1e-12) << ToString(method);
    EXPECT_EQ(s.tau_final, s.events[0].tau);
  }
}

TEST(Events, FallTimeDoesNotDependOnTheTolerance) {
  const Model m(kParams, Preset::kPaper);
  auto fall_time = [&](double rtol) {
    SimulateOptions o;
    o.rtol = rtol;
    o.atol = rtol * 1e-2;
    o.tau_end = 50.0;
    return Simulate(m, Pd(0.0, 0.0), Tilt(0.1), o).tau_final;
  };
  EXPECT_NEAR(fall_time(1e-8), fall_time(1e-12), 1e-6);
}

TEST(Events, CaughtEndsTheRunOnTheBallBoundaryWhenAsked) {
  const Model m(kParams, Preset::kPaper);
  SimulateOptions o;
  o.tau_end = 500.0;
  o.caught_radius = 1e-3;
  o.stop_when_caught = true;
  const SimulateSummary s = Simulate(m, Pd(1.5, 0.05), Tilt(0.5), o);
  ASSERT_EQ(s.termination, Termination::kCaught);
  EXPECT_NEAR(std::hypot(s.final.alpha, s.final.alpha_dot), 1e-3, 1e-12);
  // Without the stop the run goes on, and records the catch once.
  o.stop_when_caught = false;
  o.tau_end = 300.0;
  const SimulateSummary t = Simulate(m, Pd(1.5, 0.05), Tilt(0.5), o);
  EXPECT_EQ(t.termination, Termination::kReachedEnd);
  ASSERT_EQ(t.events.size(), 1u);
  EXPECT_EQ(t.events[0].kind, EventKind::kCaught);
  EXPECT_NEAR(t.events[0].tau, s.tau_final, 1e-9);
}

TEST(Events, ThresholdAndMotorLimit) {
  const Model m(kParams, Preset::kPaper);
  SimulateOptions o;
  o.tau_end = 20.0;
  o.thresholds.push_back(Threshold{kAlpha, 0.25, -1, true});
  const SimulateSummary s = Simulate(m, Pd(1.5, 0.05), Tilt(0.5), o);
  ASSERT_EQ(s.termination, Termination::kThreshold);
  EXPECT_NEAR(s.final.alpha, 0.25, 1e-12);
  EXPECT_LT(s.final.alpha_dot, 0.0);

  Controller c = Pd(1.5, 0.05);
  c.wheel_speed_limit = 0.5;
  SimulateOptions p;
  p.tau_end = 20.0;
  const SimulateSummary t = Simulate(m, c, Tilt(0.5), p);
  ASSERT_EQ(t.termination, Termination::kMotorLimit);
  EXPECT_NEAR(std::fabs(t.final.beta_dot), 0.5, 1e-12);
}

TEST(Simulate, TrajectoryIsSampledAtTheRequestedSpacing) {
  const Model m(kParams, Preset::kPaper);
  SimulateOptions o;
  o.tau_end = 2.0;
  o.dt_out = 0.1;
  const SimulateSummary s = Simulate(m, Pd(1.5, 0.05), Tilt(0.5), o);
  ASSERT_EQ(s.trajectory.size(), 21u);
  for (size_t i = 0; i < s.trajectory.size(); ++i) {
    EXPECT_NEAR(s.trajectory[i].tau, 0.1 * i, 1e-12);
  }
  EXPECT_EQ(s.trajectory.front().state.alpha, 0.5);
}

TEST(Threshold, TheSpecNamesAVariableAValueAndADirectionFromTheirTables) {
  const Threshold t = ParseThreshold("alpha_dot:0.25:down");
  EXPECT_EQ(t.index, kAlphaDot);
  EXPECT_EQ(t.value, 0.25);
  EXPECT_EQ(t.direction, -1);
  EXPECT_TRUE(t.stop);
  EXPECT_EQ(ParseThreshold("A:-1").direction, 0);  // both, where no direction is given
  EXPECT_INVALID_ARGUMENT(ParseThreshold("alpha"), "threshold", "is malformed",
                          "NAME in alpha, alpha_dot, beta, beta_dot, A");
  EXPECT_INVALID_ARGUMENT(ParseThreshold("gamma:1"), "threshold", "variable 'gamma' is unknown",
                          "alpha, alpha_dot, beta, beta_dot, A");
  EXPECT_INVALID_ARGUMENT(ParseThreshold("beta:1:sideways"), "threshold",
                          "direction 'sideways' is unknown", "up, down, both");
}

TEST(Simulate, BadInputNamesTheField) {
  const Model m(kParams, Preset::kPaper);
  SimulateOptions o;
  o.tau_end = -1;
  EXPECT_INVALID_ARGUMENT(Simulate(m, Pd(1, 0), Tilt(0.1), o), "tau", "tau = -1", "[1e-06, 1e+06]");
  o = SimulateOptions{};
  o.rtol = 2.0;
  EXPECT_INVALID_ARGUMENT(Simulate(m, Pd(1, 0), Tilt(0.1), o), "rtol", "rtol = 2", "[1e-15, 1)");
  EXPECT_INVALID_ARGUMENT(Simulate(m, Pd(1, 0), Tilt(std::nan("")), SimulateOptions{}), "alpha0",
                          "not a finite number");
  EXPECT_INVALID_ARGUMENT(Simulate(m, Pd(std::nan(""), 0), Tilt(0.1), SimulateOptions{}), "k1",
                          "k1");
  SimulateOptions reduced;
  reduced.equations = Equations::kReduced;
  EXPECT_INVALID_ARGUMENT(
      Simulate(Model(kParams, Preset::kPaper, BumpsCurve(0.1, 1)), Pd(1, 0), Tilt(0.1), reduced),
      "equations", "straight path");
  EXPECT_INVALID_ARGUMENT(ParseMethod("euler"), "method", "'euler' is unknown", "dopri5, rk4");
}

}  // namespace
}  // namespace wip

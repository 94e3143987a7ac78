// The hybrid loop (simulation.h SimulateSampled, SimulateSoftSampled): the controller sampled every
// T, its command landing a delay D later and held, on every ground. Its convergence to the
// continuous trajectory, its stops at every sampling and landing instant, the longest period and
// the largest delay of digital.h confirmed on the nonlinear loop, and T = 0 as the continuous run.
#include "wip/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_utilities/matchers.h"
#include "wip/digital.h"
#include "wip/simulate.h"
#include "wip/soft_simulate.h"

namespace wip {
namespace {

const Model kFlat(Params(10, 0.2), Preset::kPaper);

DigitalController Sampled(double T, std::optional<double> delay = std::nullopt,
                          std::optional<double> fraction = std::nullopt) {
  DigitalController d;
  d.sample_period = T;
  d.delay = delay;
  d.delay_fraction = fraction;
  return d;
}

// A run with every trajectory sample's held command beside it.
struct HybridRun {
  SimulateSummary summary;
  std::vector<double> commands;
};
HybridRun RunRigid(const Model& m, const Controller& c, const DigitalController& d,
                   const State& x0, const SimulateOptions& o) {
  HybridRun r;
  r.summary = SimulateSampled(m, c, d, x0, o, [&r](double u) { r.commands.push_back(u); });
  return r;
}

SimulateOptions Options(double tau, double dt_out = 0.0, double rtol = 1e-10) {
  SimulateOptions o;
  o.tau_end = tau;
  o.dt_out = dt_out;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  return o;
}

// (a) With D = 0 the zero-order hold is a first-order approximation of the continuous law: the
// state's error at a fixed tau halves with T.
TEST(HybridLoop, ConvergesToTheContinuousTrajectoryAtFirstOrderAsTheSamplePeriodShrinks) {
  const Controller c = ControllerWith(kPaperPdGains);
  const State x0{0.3, 0.0, 0.0, 0.0, 0.0};
  const double tau = 4.0;
  const SimulateSummary continuous = Simulate(kFlat, c, x0, Options(tau, 0.0, 1e-12));
  std::vector<double> periods = {0.04, 0.02, 0.01, 0.005}, errors;
  for (double T : periods) {
    const SimulateSummary s = RunRigid(kFlat, c, Sampled(T), x0, Options(tau, 0.0, 1e-12)).summary;
    ASSERT_EQ(s.termination, Termination::kReachedEnd) << T;
    errors.push_back(std::hypot(s.final.alpha - continuous.final.alpha,
                                s.final.alpha_dot - continuous.final.alpha_dot));
  }
  // The least-squares slope of log(error) against log(T).
  double mx = 0, my = 0;
  for (size_t i = 0; i < periods.size(); ++i) {
    mx += std::log(periods[i]) / periods.size();
    my += std::log(errors[i]) / periods.size();
  }
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < periods.size(); ++i) {
    sxy += (std::log(periods[i]) - mx) * (std::log(errors[i]) - my);
    sxx += (std::log(periods[i]) - mx) * (std::log(periods[i]) - mx);
  }
  const double order = sxy / sxx;
  std::string pairs;
  for (size_t i = 1; i < errors.size(); ++i) {
    pairs += fmt::format(" {:.4f}", std::log2(errors[i - 1] / errors[i]));
  }
  RecordProperty("order", fmt::format("{:.4f}", order));
  RecordProperty("pairwise_orders", pairs);
  std::printf("hybrid order of convergence %.4f (pairwise%s), errors %.3e %.3e %.3e %.3e\n",
              order, pairs.c_str(), errors[0], errors[1], errors[2], errors[3]);
  EXPECT_GE(order, 0.9);
  EXPECT_LE(order, 1.1);
}

// (b) The command is piecewise constant, u_k = k1 alpha_k + k2 alpha'_k from the state at t_k,
// held from t_k + D to t_{k+1} + D; and the integrator stops at every instant: a loose tolerance
// takes steps far longer than T without the instants, so the steps count at least the intervals.
TEST(HybridLoop, HoldsEachCommandFromItsLandingToTheNextAndStopsAtEveryInstant) {
  const Controller c = ControllerWith(kPaperPdGains);
  const double T = 0.04, D = 0.37 * T, tau = 4.0;
  const int per = 8;  // output samples per period: t_k is every 8th
  const HybridRun r = RunRigid(kFlat, c, Sampled(T, D), State{0.2, 0.0, 0.0, 0.0, 0.0},
                               Options(tau, T / per, 1e-6));
  const auto& traj = r.summary.trajectory;
  ASSERT_EQ(traj.size(), r.commands.size());
  ASSERT_GE(traj.size(), static_cast<size_t>(tau / T * per));
  const double initial = Torque(c, 0.2, 0.0, 0.0);
  int checked = 0;
  for (size_t i = 0; i + 1 < traj.size(); ++i) {
    const double t = traj[i].tau;
    const long k = static_cast<long>(std::floor((t - D) / T + 1e-9));  // the command landed last
    if (std::fabs(t - (k * T + D)) < 1e-9) continue;  // at a landing instant itself
    const double want = k < 0 ? initial
                              : Torque(c, traj[k * per].state.alpha, traj[k * per].state.alpha_dot,
                                       0.0);
    EXPECT_NEAR(r.commands[i], want, 1e-12) << "tau " << t;
    ++checked;
  }
  EXPECT_GT(checked, 700);
  const long intervals = 2 * static_cast<long>(tau / T);  // a sample and a landing each period
  EXPECT_GE(r.summary.steps, intervals);
  const SimulateSummary free_run = Simulate(kFlat, c, State{0.2, 0, 0, 0, 0}, Options(tau, 0, 1e-6));
  EXPECT_LT(free_run.steps, intervals / 2);  // so the stops are the instants' doing
}

// The law's memory (digital_controller.h): the difference derivative from alpha_{-1} = alpha_0 -
// T alpha'_0, the backward-Euler filter from D_{-1} = d_0, the commands in flight for D > T, and
// the clamp that stops the integral while the command saturates.
TEST(SampledLaw, ComputesEachCommandFromTheSemanticsAndLandsItADelayLater) {
  Controller c = ControllerWith(Gains{1.5, 0.2, 0.05, 0.0});
  DigitalController d = Sampled(0.1, 0.25);  // D = 2.5 T: three commands in flight
  d.derivative = DerivativeSource::kDifference;
  d.derivative_filter = 0.3;
  SampledLaw law(c, d, 0.2, 0.4, 0.01);
  EXPECT_EQ(law.held(), Torque(c, 0.2, 0.4, 0.01));  // before the first command lands
  const double alphas[] = {0.2, 0.25, 0.27, 0.26};
  double A = 0.01, filtered = 0.0, previous = 0.2 - 0.1 * 0.4;
  std::vector<double> commands;
  for (int k = 0; k < 4; ++k) {
    ASSERT_DOUBLE_EQ(law.Next(), k * 0.1);
    law.At(k * 0.1, alphas[k], k == 0 ? 0.4 : 0.0);  // alpha' is read for alpha_{-1} alone
    const double raw = (alphas[k] - previous) / 0.1;
    filtered = k == 0 ? raw : (0.3 * filtered + 0.1 * raw) / 0.4;
    commands.push_back(1.5 * alphas[k] + 0.2 * filtered + 0.05 * A);
    A += 0.1 * alphas[k];
    previous = alphas[k];
    EXPECT_NEAR(law.integral(), A, 1e-15);
    if (k < 3) {
      EXPECT_EQ(law.held(), Torque(c, 0.2, 0.4, 0.01)) << k;  // none landed yet
    }
    if (k == 2) {
      EXPECT_NEAR(law.Next(), 0.25, 1e-15);  // u_0 lands at 2.5 T
      law.At(0.25, 0.0, 0.0);
    }
    if (k >= 2) {
      EXPECT_NEAR(law.held(), commands[0], 1e-14) << k;
    }
  }
  EXPECT_EQ(law.samples(), 4);
  EXPECT_EQ(law.landings(), 1);
  // Saturated: the clamp keeps A, `none` sums it.
  c.torque_limit = 0.1;
  for (AntiWindup aw : {AntiWindup::kClamp, AntiWindup::kNone}) {
    DigitalController s = Sampled(0.1);
    s.anti_windup = aw;
    SampledLaw sat(c, s, 0.5, 0.0, 0.0);
    sat.At(0.0, 0.5, 0.0);
    EXPECT_EQ(sat.held(), 0.1);
    EXPECT_EQ(sat.integral(), aw == AntiWindup::kClamp ? 0.0 : 0.05);
  }
}

// The judgement of a run on its dense output (T / 16 apart, so that a period-2 orbit, zero at the
// sampling instants, is seen between them): caught where it falls to a quarter of its start over
// the run's last tenth, not caught where it fell or grew past its start.
enum class Verdict { kCaught, kNotCaught, kUndecided };
Verdict Judge(const Controller& c, const DigitalController& d, double tau, double alpha0,
              double* late_out) {
  const double T = d.sample_period;
  SimulateOptions o = Options(tau, T / 16, 1e-9);
  double late = 0.0;
  o.on_sample = [&late, tau](const Sample& p) {  // streamed: none kept
    if (p.tau >= 0.9 * tau) late = std::max(late, std::fabs(p.state.alpha));
  };
  const SimulateSummary s = SimulateSampled(kFlat, c, d, State{alpha0, 0, 0, 0, 0}, o, {});
  *late_out = s.termination == Termination::kFell ? INFINITY : late;
  if (s.termination == Termination::kFell) return Verdict::kNotCaught;
  if (late < 0.25 * alpha0) return Verdict::kCaught;
  if (late > alpha0) return Verdict::kNotCaught;
  return Verdict::kUndecided;
}

// The run long enough for the linear loop to change the amplitude by e^2 either way at 3 % off
// the bound: 2 / |ln rho| periods (max |mu| = rho), at most 2000 tau.
double LongEnough(const LinearPlant& plant, const Gains& g, const DigitalController& d) {
  const double rho = SpectralRadius(plant, g, d);
  return std::min(2000.0, 2.0 / std::fabs(std::log(rho)) * d.sample_period);
}

struct BoundCase {
  const char* name;
  Gains gains;
  double fraction;  // R
};
const BoundCase kBoundCases[] = {
    {"pd_R0", kPaperPdGains, 0.0}, {"pd_R1", kPaperPdGains, 1.0},
    {"pid_R0", kPaperPidGains, 0.0}, {"pid_R1", kPaperPidGains, 1.0}};

// (c) T_max (digital.h SamplePeriodMax, checked against digital_reference.py by digital_test) is
// the nonlinear loop's: caught at 0.97 T_max, not caught at 1.03 T_max, from alpha = 0.01.
TEST(HybridLoop, ConfirmsTheLongestSamplePeriodOnTheNonlinearLoop) {
  for (const BoundCase& bc : kBoundCases) {
    const Controller c = ControllerWith(bc.gains);
    const LinearPlant plant = LinearisePlant(kFlat, c);
    const StabilityBound b = SamplePeriodMax(plant, bc.gains, Sampled(0.01, std::nullopt, bc.fraction));
    ASSERT_TRUE(b.value) << bc.name;
    for (double factor : {0.97, 1.03}) {
      const DigitalController d = Sampled(factor * *b.value, std::nullopt, bc.fraction);
      const double tau = LongEnough(plant, bc.gains, d);
      double late = NAN;
      const Verdict v = Judge(c, d, tau, 0.01, &late);
      std::printf("T_max %s = %.10g (%s): T = %.3f T_max, tau %.0f: %s, late max|alpha| %.3g\n",
                  bc.name, *b.value, std::string(ToString(b.crossing)).c_str(), factor, tau,
                  v == Verdict::kCaught ? "caught" : v == Verdict::kNotCaught ? "not caught"
                                                                             : "undecided", late);
      EXPECT_EQ(v, factor < 1 ? Verdict::kCaught : Verdict::kNotCaught) << bc.name << " " << factor;
    }
  }
}

// (c) D_max at the reference's T (digital_test's t_check: T_max(R = 0) / 2 to two digits).
TEST(HybridLoop, ConfirmsTheLargestDelayOnTheNonlinearLoop) {
  for (const auto& [gains, T] : {std::pair{kPaperPdGains, 0.033}, std::pair{kPaperPidGains, 0.12}}) {
    const Controller c = ControllerWith(gains);
    const LinearPlant plant = LinearisePlant(kFlat, c);
    const StabilityBound b = DelayMax(plant, gains, Sampled(T));
    ASSERT_TRUE(b.value);
    for (double factor : {0.97, 1.03}) {
      const DigitalController d = Sampled(T, factor * *b.value);
      const double tau = LongEnough(plant, gains, d);
      double late = NAN;
      const Verdict v = Judge(c, d, tau, 0.01, &late);
      std::printf("D_max k3 = %g at T = %g: %.10g (%s): D = %.3f D_max, tau %.0f: %s, late %.3g\n",
                  gains.k3, T, *b.value, std::string(ToString(b.crossing)).c_str(), factor, tau,
                  v == Verdict::kCaught ? "caught" : v == Verdict::kNotCaught ? "not caught"
                                                                             : "undecided", late);
      EXPECT_EQ(v, factor < 1 ? Verdict::kCaught : Verdict::kNotCaught) << gains.k3 << " " << factor;
    }
  }
}

// (d) Every ground runs under the sampled loop: an incline and a curve (full equations), and
// soft ground with stick-slip events located inside the sample intervals, not at their ends.
TEST(HybridLoop, RunsOnEveryGround) {
  const DigitalController d = Sampled(0.02, std::nullopt, 0.5);
  for (const Model& m : {Model(Params(10, 0.2), Preset::kPaper, Incline{0.05}),
                         Model(Params(10, 0.2), Preset::kPaper, BumpsCurve(0.02, 2.0))}) {
    const HybridRun r = RunRigid(m, ControllerWith(kPaperPdGains), d, State{0.1, 0, 0, 0, 0},
                                 Options(10.0, 0.05));
    EXPECT_EQ(r.summary.termination, Termination::kReachedEnd) << SurfaceName(m.surface());
    EXPECT_EQ(r.commands.size(), r.summary.trajectory.size());
  }
  const Model soft(Params(10, 0.2), Preset::kPaper, Soft{0.1});
  const Controller c = ControllerWith(kPaperPidGains);  // soft ground's default gains
  for (SoftMethod method : {SoftMethod::kFilippov, SoftMethod::kTanh, SoftMethod::kNaiveSign,
                            SoftMethod::kMoreauJean}) {
    SoftOptions o;
    o.method = method;
    o.tau_end = 20.0;
    o.dt_out = 0.1;
    o.step = 0.003;  // the fixed-step methods' (not a divisor of the instants' spacing)
    std::vector<double> commands;
    // Stuck near upright with the integral of a stick-slip cycle's stick (about 740 tau into the
    // run from alpha = alpha' = -0.1): the wheel slips about 5 tau later.
    const SoftSummary s = SimulateSoftSampled(soft, c, d, State{0.0, 0.0, 0.0, 0.0, -0.19}, o,
                                              [&](double u) { commands.push_back(u); });
    EXPECT_EQ(s.termination, Termination::kReachedEnd) << ToString(method);
    EXPECT_EQ(commands.size(), s.trajectory.size());
    if (method != SoftMethod::kFilippov) continue;
    int inside = 0;
    for (const Event& e : s.events) {
      const double phase = std::fmod(e.tau, 0.01);  // the instants: every T / 2 (D = T / 2)
      if (phase > 1e-6 && phase < 0.01 - 1e-6) ++inside;
    }
    std::printf("soft ground, T = 0.02, D = 0.01: %zu stick-slip events, %d inside an interval\n",
                s.events.size(), inside);
    EXPECT_GE(s.events.size(), 3u);
    EXPECT_GE(inside, 1) << "stick-slip events inside an interval: " << s.events.size();
  }
}

// Every rigid method stops at the instants: fixed steps (rk4, and dopri5 without error control,
// whose first-same-as-last derivative must not outlive an instant) shortened there, the
// adaptive methods' intervals ending there; all agree with dopri5 at a tight tolerance.
TEST(HybridLoop, EveryRigidMethodAgreesUnderTheSampledLoop) {
  const Controller c = ControllerWith(kPaperPidGains);
  const DigitalController d = Sampled(0.01, 0.004);
  const State x0{0.2, 0.0, 0.0, 0.0, 0.0};
  const SimulateSummary ref = RunRigid(kFlat, c, d, x0, Options(5.0, 0.0, 1e-12)).summary;
  struct Way {
    Method method;
    bool fixed;
    double tol;
  };
  for (const Way& w : {Way{Method::kRk4, false, 1e-8}, Way{Method::kDopri5, true, 1e-8},
                       Way{Method::kRk78, true, 1e-8}, Way{Method::kRk78, false, 1e-8},
                       Way{Method::kRosenbrock4, false, 1e-6}}) {
    SimulateOptions o = Options(5.0, 0.0, 1e-10);
    o.method = w.method;
    o.fixed_step = w.fixed;
    o.step = 0.003;  // not a divisor of T or D: the step before each instant is shortened
    const SimulateSummary s = RunRigid(kFlat, c, d, x0, o).summary;
    EXPECT_EQ(s.termination, Termination::kReachedEnd);
    EXPECT_NEAR(s.final.alpha, ref.final.alpha, w.tol) << ToString(w.method) << w.fixed;
    EXPECT_NEAR(s.final.alpha_dot, ref.final.alpha_dot, w.tol) << ToString(w.method) << w.fixed;
  }
}

// (e) T = 0 is the continuous run, bit for bit, through the request too.
TEST(HybridLoop, AZeroSamplePeriodIsTheContinuousRunExactly) {
  const Controller c = ControllerWith(kPaperPidGains);
  const State x0{0.3, 0.1, 0, 0, 0};
  const SimulateSummary a = Simulate(kFlat, c, x0, Options(20.0, 0.1));
  const SimulateSummary b = RunRigid(kFlat, c, DigitalController{}, x0, Options(20.0, 0.1)).summary;
  SimulationRequest q;
  q.rigid.dt_out = 0.1;
  const SimulationResult r = RunSimulation(kFlat, c, x0, q);
  const SimulateSummary& via = std::get<SimulateSummary>(r.summary);
  for (const SimulateSummary* s : {&b, &via}) {
    EXPECT_EQ(s->final.alpha, a.final.alpha);
    EXPECT_EQ(s->final.alpha_dot, a.final.alpha_dot);
    EXPECT_EQ(s->final.beta_dot, a.final.beta_dot);
    EXPECT_EQ(s->steps, a.steps);
    EXPECT_EQ(s->rhs_evaluations, a.rhs_evaluations);
    ASSERT_EQ(s->trajectory.size(), a.trajectory.size());
    for (size_t i = 0; i < a.trajectory.size(); ++i) {
      EXPECT_EQ(s->trajectory[i].state.alpha, a.trajectory[i].state.alpha);
    }
  }
  EXPECT_TRUE(r.commands.empty());
}

// (f) The request's digital controller is validated with the gains, naming the field and range.
TEST(HybridLoop, RefusesBadDigitalSettingsNamingTheFieldAndTheRange) {
  SimulationRequest q;
  q.digital.sample_period = -0.01;
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kFlat, q), "sample_period", "allowed 0 (continuous) or");
  q.digital.sample_period = NAN;
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kFlat, q), "sample_period", "not a finite number");
  q.digital.sample_period = 0.1;
  q.digital.delay = 30.0;
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kFlat, q), "delay", "[0, 25.6]");
  q.digital.delay.reset();
  q.digital.derivative_filter = 0.05;
  const Controller no_derivative = ControllerWith(Gains{1.5, 0.0, 0.0, 0.0});
  EXPECT_INVALID_ARGUMENT(RunSimulation(kFlat, no_derivative, State{0.1, 0, 0, 0, 0}, q),
                          "derivative_filter", "k2 = 0");
  q.digital = DigitalController{};
  q.digital.delay = 0.1;  // a delay the continuous run would not apply
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kFlat, q), "delay", "allowed only with sample_period > 0");
}

// The cost: a 20 tau run at T = 0.01 (2000 intervals) takes milliseconds.
TEST(HybridLoop, ARunOfTwentyTauAtAHundredthIsCheap) {
  const auto start = std::chrono::steady_clock::now();
  const HybridRun r = RunRigid(kFlat, ControllerWith(kPaperPdGains), Sampled(0.01, 0.005),
                               State{0.3, 0, 0, 0, 0}, Options(20.0, 0.01));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                              start).count();
  const auto again = std::chrono::steady_clock::now();
  const SimulateSummary c = Simulate(kFlat, ControllerWith(kPaperPdGains), State{0.3, 0, 0, 0, 0},
                                     Options(20.0, 0.01));
  const double continuous_ms = std::chrono::duration<double, std::milli>(
      std::chrono::steady_clock::now() - again).count();
  RecordProperty("milliseconds", fmt::format("{:.2f}", ms));
  std::printf("hybrid 20 tau at T = 0.01, D = 0.005: %.2f ms, %ld steps, %ld rhs (continuous "
              "%.2f ms, %ld steps)\n", ms, r.summary.steps, r.summary.rhs_evaluations,
              continuous_ms, c.steps);
  EXPECT_EQ(r.summary.termination, Termination::kReachedEnd);
  EXPECT_LT(ms, 2000.0);  // seconds would be a regression; under the sanitizers it is slower
}

}  // namespace
}  // namespace wip

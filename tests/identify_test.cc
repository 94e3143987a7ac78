// wip/identify.h: the model identified from logged runs. The synthetic logs come from the library's
// own simulator (Dormand-Prince at rtol 1e-12, far tighter than the fit's Runge-Kutta 4 steps) with
// Gaussian noise of known sigma added; the truth is known, so the estimates and their intervals are
// checked against it, and a log from another model must fail the whiteness test.
#include "wip/identify.h"

#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <tuple>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "../lib/src/identify/identify_testing.h"
#include "wip/error.h"
#include "wip/parallel.h"
#include "wip/simulate.h"
#include "wip/soft_simulate.h"

namespace wip {
namespace {

// The physical robot of the smooth-ground tests: zeta 10, rho 0.2 (k1* = 4.84), PD k1 = 8, k2 = 2.
constexpr double kZeta = 10.0, kRho = 0.2;
Controller PdController() { return ControllerWith({8.0, 2.0, 0.0, 0.0}); }

// A log of tau in [0, tau_end] every dt from the simulator, alpha and beta with noise sigma.
RunLog SyntheticLog(const Model& model, const Controller& c, const State& x0, double tau_end,
                    double dt, double sigma, unsigned seed) {
  SimulateOptions o;
  o.tau_end = tau_end;
  o.dt_out = dt;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  const SimulateSummary s = Simulate(model, c, x0, o);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  RunLog log;
  log.source = fmt::format("synthetic-{}", seed);
  log.dimensionless = true;
  int line = 1;
  for (const Sample& p : s.trajectory) {
    log.time.push_back(p.tau);
    log.alpha.push_back(p.state.alpha + noise(rng));
    log.beta.push_back(p.state.beta + noise(rng));
    log.line.push_back(++line);
  }
  return log;
}

double Value(const IdentifySummary& r, const std::string& name) {
  for (const Estimate& e : r.estimates) {
    if (e.name == name) return e.value;
  }
  ADD_FAILURE() << "no estimate " << name;
  return std::nan("");
}
double Std(const IdentifySummary& r, const std::string& name) {
  for (const Estimate& e : r.estimates) {
    if (e.name == name) return e.std.value_or(std::nan(""));
  }
  ADD_FAILURE() << "no estimate " << name;
  return std::nan("");
}

// Log: tau 0..20 every 0.05 (401 samples), alpha0 = 0.3, sigma = 1e-3 rad on alpha and beta.
TEST(Identify, RecoversZetaRhoAndMotorGainFromANoisySmoothLog) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  const RunLog log = SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 20.0, 0.05, 1e-3, 1);
  const Model start(Params(8.0, 0.25), Preset::kPhysical);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho,motor_gain");
  const IdentifySummary r = Identify(start, PdController(), {log}, o);
  EXPECT_TRUE(r.converged()) << ToString(r.termination);
  EXPECT_NEAR(Value(r, "zeta"), kZeta, 4 * Std(r, "zeta"));
  EXPECT_NEAR(Value(r, "rho"), kRho, 4 * Std(r, "rho"));
  EXPECT_NEAR(Value(r, "motor_gain"), 1.0, 4 * Std(r, "motor_gain"));
  EXPECT_LT(Std(r, "zeta"), 0.05 * kZeta);
  EXPECT_TRUE(r.whiteness.passed);
}

}  // namespace
}  // namespace wip

namespace wip {
namespace {

// A soft-ground log from the exact (Filippov) integrator: tau, alpha and beta with noise sigma.
RunLog SoftLog(const Model& model, const Controller& c, const State& x0, double tau_end, double dt,
               double sigma, unsigned seed, SoftSummary* summary) {
  SoftOptions o;
  o.tau_end = tau_end;
  o.dt_out = dt;
  *summary = SimulateSoft(model, c, x0, o);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  RunLog log;
  log.source = "soft";
  log.dimensionless = true;
  int line = 1;
  for (const Sample& p : summary->trajectory) {
    log.time.push_back(p.tau);
    log.alpha.push_back(p.state.alpha + noise(rng));
    log.beta.push_back(p.state.beta + noise(rng));
    log.line.push_back(++line);
  }
  return log;
}

// The paper's PID run on soft ground (section 6: nu = 0.1, alpha = -0.1, alpha' = -0.1, gains
// 1.5, 0.2, 0.05), tau 0..40 every 0.05, sigma 1e-3: it slips throughout (no stick event), and nu
// is seen in the slip speed that balances the rolling resistance.
TEST(IdentifySoft, RecoversNuFromThePapersPidRun) {
  const Model truth(Params(10.0, 0.2), Preset::kPaper, Soft{0.1});
  const Controller pid = ControllerWith({1.5, 0.2, 0.05, 0.0});
  SoftSummary s;
  const RunLog log = SoftLog(truth, pid, {-0.1, -0.1, 0.0, 0.0, 0.0}, 40.0, 0.05, 1e-3, 7, &s);
  int sticks = 0;
  for (const Event& e : s.events) sticks += e.kind == EventKind::kStick;
  IdentifyOptions o;
  o.fit = ParseFitList("nu");
  const IdentifySummary r = Identify(truth.WithSurface(Soft{0.15}), pid, {log}, o);
  EXPECT_EQ(sticks, 0);
  EXPECT_TRUE(r.converged()) << ToString(r.termination);
  EXPECT_NEAR(Value(r, "nu"), 0.1, 4 * Std(r, "nu"));
  EXPECT_LT(Std(r, "nu"), 0.01);
  EXPECT_TRUE(r.whiteness.passed) << r.whiteness.p_value.value_or(-1.0);
}

// A PD run of the physical robot on soft ground that sticks and slips again: nu 0.3, alpha0 -0.2,
// beta'0 = 1, tau 0..20 every 0.05, sigma 1e-3. The fit crosses the events, timed on the Jets.
RunLog StickingLog(SoftSummary* s) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical, Soft{0.3});
  return SoftLog(truth, PdController(), {-0.2, 0.0, 0.0, 1.0, 0.0}, 20.0, 0.05, 1e-3, 11, s);
}

TEST(IdentifySoft, RecoversNuFromAPdRunThatSticks) {
  SoftSummary s;
  const RunLog log = StickingLog(&s);
  int sticks = 0;
  for (const Event& e : s.events) sticks += e.kind == EventKind::kStick;
  ASSERT_GE(sticks, 1);
  IdentifyOptions o;
  o.fit = ParseFitList("nu,motor_gain");
  const Model start(Params(kZeta, kRho), Preset::kPhysical, Soft{0.2});
  const IdentifySummary r = Identify(start, PdController(), {log}, o);
  EXPECT_TRUE(r.converged()) << ToString(r.termination);
  EXPECT_NEAR(Value(r, "nu"), 0.3, 4 * Std(r, "nu"));
  EXPECT_NEAR(Value(r, "motor_gain"), 1.0, 4 * Std(r, "motor_gain"));
  EXPECT_LT(Std(r, "nu"), 0.03);
  EXPECT_TRUE(r.whiteness.passed) << r.whiteness.p_value.value_or(-1.0);
}

// The Jacobian the fit uses, across the stick-slip events of the sticking run, against central
// differences of the residuals (h = 1e-6): in nu, the motor factor and every component of the
// initial state. An event time without its implicit-function-theorem derivative (dt_e/dp =
// -g_p / g') leaves the columns wrong after the first event by O(1).
TEST(IdentifySoft, TheJacobianAcrossStickSlipEventsIsTheDerivativeOfTheResiduals) {
  SoftSummary s;
  RunLog log = StickingLog(&s);
  ASSERT_GE(s.events.size(), 2u);
  IdentifyOptions o;
  o.fit = ParseFitList("nu,motor_gain");
  const Model model(Params(kZeta, kRho), Preset::kPhysical, Soft{0.3});
  const std::vector<double> theta = {0.3, 1.0};
  const std::array<double, 5> node = {-0.2, 0.0, 0.0, 1.0, 0.0};
  const detail::Shot shot = detail::ShootLog(model, PdController(), log, o, theta, node);
  ASSERT_EQ(shot.residuals.size(), 2 * log.size());
  constexpr double h = 1e-6;
  for (size_t k = 0; k < 2 + 4; ++k) {  // nu, kappa, alpha0, alpha'0, beta0, beta'0
    std::vector<double> tp = theta, tm = theta;
    std::array<double, 5> np = node, nm = node;
    if (k < 2) {
      tp[k] += h;
      tm[k] -= h;
    } else {
      np[k - 2] += h;
      nm[k - 2] -= h;
    }
    const detail::Shot plus = detail::ShootLog(model, PdController(), log, o, tp, np);
    const detail::Shot minus = detail::ShootLog(model, PdController(), log, o, tm, nm);
    double scale = 0.0, worst = 0.0;
    for (size_t r = 0; r < shot.residuals.size(); ++r) {
      const double fd = (plus.residuals[r] - minus.residuals[r]) / (2 * h);
      scale = std::max(scale, std::fabs(fd));
      worst = std::max(worst, std::fabs(fd - shot.jacobian[r][k]));
    }
    EXPECT_GT(scale, 1e-3) << "column " << k;
    EXPECT_LT(worst, 1e-5 * scale) << "column " << k;
  }
}

TEST(IdentifySoft, ASoftLogFittedWithoutNuFailsTheWhitenessTest) {
  SoftSummary s;
  const RunLog log = StickingLog(&s);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho,motor_gain");
  const IdentifySummary r = Identify(Model(Params(kZeta, kRho), Preset::kPhysical), PdController(), {log}, o);
  EXPECT_FALSE(r.whiteness.passed) << r.whiteness.p_value.value_or(-1.0);
  EXPECT_LT(r.whiteness.p_value.value_or(1.0), 1e-6);
  ASSERT_FALSE(r.warnings.empty());
}

// Multiple shooting is a way to the answer, not part of it: with the continuity constraints met,
// the estimates and their covariance are those of the one continuous trajectory whatever the number
// of segments (the constrained covariance Z (Z^T D^T D Z)^-1 Z^T). The residual weights are
// re-estimated per fit, which leaves differences of order 1e-6 relative.
TEST(Identify, TheEstimatesAndTheirCovarianceDoNotDependOnTheSegments) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  const RunLog log = SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 20.0, 0.05, 1e-3, 2);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho,motor_gain");
  const Model start(Params(8.0, 0.25), Preset::kPhysical);
  o.segments = 1;
  const IdentifySummary one = Identify(start, PdController(), {log}, o);
  for (int segments : {4, 16}) {
    o.segments = segments;
    const IdentifySummary many = Identify(start, PdController(), {log}, o);
    EXPECT_EQ(many.segments, segments);
    for (const char* name : {"zeta", "rho", "motor_gain"}) {
      EXPECT_NEAR(Value(many, name), Value(one, name), 1e-3 * Std(one, name)) << name << " " << segments;
      EXPECT_NEAR(Std(many, name), Std(one, name), 1e-3 * Std(one, name)) << name << " " << segments;
    }
    EXPECT_NEAR(many.correlation[0][1], one.correlation[0][1], 1e-3);
  }
}

// The calibration of the intervals: 50 seeds of the smooth log above (tau 0..20 every 0.05,
// sigma 1e-3 rad), each fitted for zeta, rho and the motor factor from (8, 0.25, 0.8). For each
// quantity the 95% interval value +- 1.96 std must hold the truth in at least 88% of the seeds
// (a std half the true one covers 68%), and the 68% interval value +- std in 45-86% of them: a
// doubled std would cover 95% (above 86%), a halved one 38% (below 45%). With 50 seeds the
// binomial spread of a 68% coverage is 6.6%; the bounds are 2.6 of those from 68%.
TEST(Identify, NinetyFivePercentIntervalsCoverTheTruthOverFiftySeeds) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "50 fits: run in the Release pass (12 s there), not under the sanitizers";
#endif
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  const Model start(Params(8.0, 0.25), Preset::kPhysical);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho,motor_gain");
  int covered[3] = {0, 0, 0}, covered_1sigma[3] = {0, 0, 0};
  const double exact[3] = {kZeta, kRho, 1.0};
  const char* const names[3] = {"zeta", "rho", "motor_gain"};
  constexpr int kSeeds = 50;
  const auto begin = std::chrono::steady_clock::now();
  for (int seed = 0; seed < kSeeds; ++seed) {
    const RunLog log =
        SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 20.0, 0.05, 1e-3, 100 + seed);
    const IdentifySummary r = Identify(start, PdController(), {log}, o);
    ASSERT_TRUE(r.converged()) << "seed " << seed << ": " << ToString(r.termination);
    for (int k = 0; k < 3; ++k) {
      covered[k] += std::fabs(Value(r, names[k]) - exact[k]) <= 1.96 * Std(r, names[k]);
      covered_1sigma[k] += std::fabs(Value(r, names[k]) - exact[k]) <= Std(r, names[k]);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  RecordProperty("seconds", fmt::format("{:.2f}", seconds));
  for (int k = 0; k < 3; ++k) {
    const double coverage = static_cast<double>(covered[k]) / kSeeds;
    RecordProperty(names[k], fmt::format("{:.2f}", coverage));
    fmt::print("{}: coverage {:.2f}\n", names[k], coverage);
    const double coverage_1sigma = static_cast<double>(covered_1sigma[k]) / kSeeds;
    fmt::print("{}: 1-sigma coverage {:.2f}\n", names[k], coverage_1sigma);
    EXPECT_GE(coverage, 0.88) << names[k];
    EXPECT_GE(coverage_1sigma, 0.45) << names[k];
    EXPECT_LE(coverage_1sigma, 0.86) << names[k];
  }
  fmt::print("50 fits: {:.2f} s\n", seconds);
}

// A log of the paper's model (c_b = 2/rho, not 2) fitted with the physical one, the motor's
// constant known: the residuals carry the model's error, and the whiteness test says so. (With the
// motor factor free, the physical model mimics the paper's to within the noise near upright: its
// torque weight p cos(alpha) + q becomes kappa (cos(alpha) + q), which matches 1/rho cos(alpha) + q
// to first order.)
TEST(Identify, APaperLogFittedWithThePhysicalModelFailsTheWhitenessTest) {
  const Model paper(Params(kZeta, kRho), Preset::kPaper);
  const RunLog log = SyntheticLog(paper, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 20.0, 0.05, 1e-3, 3);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho");
  const IdentifySummary r = Identify(Model(Params(kZeta, kRho), Preset::kPhysical), PdController(), {log}, o);
  EXPECT_FALSE(r.whiteness.passed);
  EXPECT_LT(r.whiteness.p_value.value_or(1.0), 1e-6);
  // The same log fitted with its own model is white.
  const IdentifySummary own = Identify(paper, PdController(), {log}, o);
  EXPECT_TRUE(own.whiteness.passed) << own.whiteness.p_value.value_or(-1.0);
}

}  // namespace
}  // namespace wip

namespace wip {
namespace {

// A motor delivering kappa = 0.8 of the commanded torque: the truth runs under the applied gains
// (6.4, 1.6), the log records the firmware's command u = 8 alpha + 2 alpha' at each sample (tau
// 0..20 every 0.02, sigma 1e-3). Replayed through the motor factor, the fit finds kappa.
TEST(Identify, ATorqueColumnIsReplayedAndGivesTheMotorFactor) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  SimulateOptions so;
  so.tau_end = 20.0;
  so.dt_out = 0.02;
  so.rtol = 1e-12;
  so.atol = 1e-14;
  const SimulateSummary s = Simulate(truth, ControllerWith({6.4, 1.6, 0.0, 0.0}), {0.3, 0.0, 0.0, 0.0, 0.0}, so);
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0.0, 1e-3);
  RunLog log;
  log.source = "replay";
  log.dimensionless = true;
  for (const Sample& p : s.trajectory) {
    log.time.push_back(p.tau);
    log.alpha.push_back(p.state.alpha + noise(rng));
    log.beta.push_back(p.state.beta + noise(rng));
    log.torque.push_back(8.0 * p.state.alpha + 2.0 * p.state.alpha_dot);
    log.line.push_back(static_cast<int>(log.line.size()) + 2);
  }
  IdentifyOptions o;
  o.fit = ParseFitList("motor_gain,zeta");
  // The gains given are not used (the torque is the log's); k1 among the fit is refused.
  const IdentifySummary r = Identify(Model(Params(8.0, kRho), Preset::kPhysical),
                                     ControllerWith({1.0, 0.0, 0.0, 0.0}), {log}, o);
  EXPECT_TRUE(r.converged()) << ToString(r.termination);
  EXPECT_NEAR(Value(r, "motor_gain"), 0.8, 4 * Std(r, "motor_gain"));
  EXPECT_NEAR(Value(r, "zeta"), kZeta, 4 * Std(r, "zeta"));
  EXPECT_LT(Std(r, "motor_gain"), 0.01);
  o.fit = ParseFitList("k1");
  EXPECT_THROW(Identify(truth, PdController(), {log}, o), invalid_argument);
}

// Five samples of alpha off by 0.05 rad (50 sigma) in the smooth log: the Huber loss keeps the
// estimates near the truth and gives those samples small weights; the squared loss is pulled away.
TEST(Identify, TheHuberLossResistsOutliers) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  RunLog log = SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 20.0, 0.05, 1e-3, 9);
  for (size_t i : {40u, 90u, 150u, 230u, 330u}) log.alpha[i] += 0.05;
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho,motor_gain");
  const Model start(Params(8.0, 0.25), Preset::kPhysical);
  const IdentifySummary squared = Identify(start, PdController(), {log}, o);
  o.loss = FitLoss::kHuber;
  const IdentifySummary huber = Identify(start, PdController(), {log}, o);
  EXPECT_NEAR(Value(huber, "zeta"), kZeta, 4 * Std(huber, "zeta"));
  EXPECT_NEAR(Value(huber, "rho"), kRho, 4 * Std(huber, "rho"));
  EXPECT_LT(std::fabs(Value(huber, "zeta") - kZeta), std::fabs(Value(squared, "zeta") - kZeta));
  int outliers = 0;
  for (const ResidualRow& row : huber.residuals) {
    if (std::fabs(row.alpha) > 0.02) {
      ++outliers;
      EXPECT_LT(row.weight, 0.1) << row.time;
    } else {
      EXPECT_GT(row.weight, 0.3) << row.time;
    }
  }
  EXPECT_EQ(outliers, 5);
}

// Two logs of one robot from different initial states, with the initial states estimated: each
// log's own alpha0 (0.3 and -0.2) is found, and the second is named alpha0_2.
TEST(Identify, SeveralLogsShareTheParametersAndKeepTheirOwnInitialStates) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  const RunLog a = SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 10.0, 0.05, 1e-3, 31);
  const RunLog b = SyntheticLog(truth, PdController(), {-0.2, 0.1, 0.5, 0.0, 0.0}, 10.0, 0.05, 1e-3, 32);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho,initial_state");
  const IdentifySummary r = Identify(Model(Params(8.0, 0.25), Preset::kPhysical), PdController(), {a, b}, o);
  EXPECT_TRUE(r.converged()) << ToString(r.termination);
  EXPECT_NEAR(Value(r, "zeta"), kZeta, 4 * Std(r, "zeta"));
  EXPECT_NEAR(Value(r, "alpha0"), 0.3, 4 * Std(r, "alpha0"));
  EXPECT_NEAR(Value(r, "alpha0_2"), -0.2, 4 * Std(r, "alpha0_2"));
  EXPECT_NEAR(Value(r, "alpha_dot0_2"), 0.1, 4 * Std(r, "alpha_dot0_2"));
  EXPECT_NEAR(Value(r, "beta0_2"), 0.5, 4 * Std(r, "beta0_2"));
  ASSERT_EQ(r.correlation.size(), r.estimates.size());
  for (size_t i = 0; i < r.correlation.size(); ++i) {
    EXPECT_NEAR(r.correlation[i][i], 1.0, 1e-9);
    for (size_t j = 0; j < r.correlation.size(); ++j) {
      EXPECT_NEAR(r.correlation[i][j], r.correlation[j][i], 1e-9);
      EXPECT_LE(std::fabs(r.correlation[i][j]), 1.0 + 1e-9);
    }
  }
}

// PID (k3 = 0.5): the integral enters, so A0 is an unknown of each log; k3 and A0 are found.
TEST(Identify, UnderPidTheIntegralGainAndTheInitialIntegralAreFound) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  const Controller pid = ControllerWith({8.0, 2.0, 0.5, 0.0});
  const RunLog log = SyntheticLog(truth, pid, {0.3, 0.0, 0.0, 0.0, 0.2}, 30.0, 0.05, 1e-3, 41);
  IdentifyOptions o;
  o.fit = ParseFitList("k3,initial_state");
  const IdentifySummary r = Identify(truth, ControllerWith({8.0, 2.0, 0.3, 0.0}), {log}, o);
  EXPECT_TRUE(r.converged()) << ToString(r.termination);
  EXPECT_NEAR(Value(r, "k3"), 0.5, 4 * Std(r, "k3"));
  EXPECT_NEAR(Value(r, "A0"), 0.2, 4 * Std(r, "A0"));
  EXPECT_LT(Std(r, "k3"), 0.05);
}

TEST(IdentifyLog, TheParserReadsTheColumnsByNameAndSkipsComments) {
  const RunLog log = ParseRunLog("# robot 7\n t , beta,alpha,torque,extra\n0,1,0.1,0.5,9\n# gap\n0.01,2,0.2,0.6,9\n", "x.csv");
  EXPECT_FALSE(log.dimensionless);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log.alpha[1], 0.2);
  EXPECT_EQ(log.beta[1], 2.0);
  EXPECT_EQ(log.torque[0], 0.5);
  EXPECT_TRUE(log.alpha_dot.empty());
  EXPECT_EQ(log.line[1], 5);
}

// A value that underflows a double is a number (0 or subnormal), not "not finite" (issue 30 review).
TEST(IdentifyLog, AnUnderflowingValueIsReadAsTheNearestDouble) {
  const RunLog log = ParseRunLog("tau,alpha,beta\n0,1e-400,0\n0.1,4e-320,-1e-400\n", "u.csv");
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log.alpha[0], 0.0);
  EXPECT_EQ(log.alpha[1], 4e-320);
  EXPECT_EQ(log.beta[1], -0.0);
  EXPECT_THROW(ParseRunLog("tau,alpha,beta\n0,0.1,1e400\n0.1,0,0\n", "o.csv"), invalid_argument);
}

TEST(IdentifyLog, ALogInSecondsIsConvertedByTheRobotsUnits) {
  // The hand robot of si_test: T = 0.2 s, U = 0.8 N m.
  PhysicalRobot robot;
  robot.pendulum_mass = 5.0;
  robot.wheel_mass = 0.5;
  robot.wheel_radius = 0.08;
  robot.pendulum_length = 0.4;
  robot.gravity = 10.0;
  const SiUnits si(robot, Preset::kPhysical);
  const RunLog log = ParseRunLog("t,alpha,beta,alpha_dot,beta_dot,torque\n0,0,0,0,0,0\n0.4,0.1,1,2,3,0.4\n", "s.csv");
  const RunLog d = ToDimensionless(log, &si);
  EXPECT_TRUE(d.dimensionless);
  EXPECT_DOUBLE_EQ(d.time[1], 2.0);        // tau = t / T
  EXPECT_DOUBLE_EQ(d.alpha_dot[1], 0.4);   // per tau = per s * T
  EXPECT_DOUBLE_EQ(d.beta_dot[1], 0.6);
  EXPECT_DOUBLE_EQ(d.torque[1], 0.5);      // h = mu / U
  EXPECT_DOUBLE_EQ(d.alpha[1], 0.1);
  EXPECT_THROW(ToDimensionless(log, nullptr), invalid_argument);
}

TEST(IdentifyLog, OptionsOutOfRangeAreRefusedNamingTheField) {
  IdentifyOptions o;
  o.fit = {FitParameter::kZeta};
  o.step = 0.0;
  try {
    o.Validate();
    FAIL();
  } catch (const invalid_argument& e) {
    EXPECT_EQ(e.field(), "step");
  }
  o.step = 0.02;
  o.lags = 0;
  EXPECT_THROW(o.Validate(), invalid_argument);
  o.lags = 20;
  o.fit.clear();
  EXPECT_THROW(o.Validate(), invalid_argument);
}

// Issue 30.5: a fit whose residuals cannot be evaluated (alpha_dot = 1e300: Ceres ends in FAILURE)
// was reported with residual_rms 0 and whiteness passed (Q = 0, p = 1). It says it failed and
// reports no statistic it did not compute.
TEST(IdentifyStatus, AFailedFitSaysSoAndReportsNoStatistics) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  RunLog log = SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 5.0, 0.05, 1e-3, 7);
  log.alpha_dot.assign(log.size(), 1e300);  // a log built in code: ReadRunLog would refuse it
  IdentifyOptions o;
  o.fit = ParseFitList("zeta");
  const IdentifySummary r = Identify(truth, PdController(), {log}, o);
  EXPECT_EQ(r.termination, FitTermination::kFailure);
  EXPECT_FALSE(r.converged());
  for (const SignalRms& s : r.residual_rms) EXPECT_FALSE(s.rms.has_value()) << s.signal;
  EXPECT_FALSE(r.whiteness.passed);
  EXPECT_FALSE(r.whiteness.statistic.has_value());
  EXPECT_FALSE(r.whiteness.p_value.has_value());
}

// Issue 30.1 and 30.3: --step 1e-300 (inside (0, 1]) overflowed a double-to-int cast in the
// integration (undefined behaviour) and returned a coarse fit; it is refused before any work,
// with the estimate, as is a step that would take hours.
TEST(IdentifyWork, AStepTooSmallForTheLogIsRefusedWithTheEstimateBeforeAnyWork) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  const RunLog log = SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 20.0, 0.05, 1e-3, 8);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta");
  for (double step : {1e-300, 1e-7}) {
    o.step = step;
    const auto start = std::chrono::steady_clock::now();
    try {
      Identify(truth, PdController(), {log}, o);
      ADD_FAILURE() << "step " << step << " was not refused";
    } catch (const invalid_argument& e) {
      EXPECT_EQ(e.field(), "step");
      EXPECT_NE(std::string(e.what()).find("the fit's work is estimated at"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("allowed at most 1e+08 units"), std::string::npos) << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.5);
  }
}

// Issue 30.2: the dense Jacobian of many logs grew without bound (300 logs: std::bad_alloc). The
// linear algebra is sparse now: 300 logs are refused for the work of their iterations, 5000 short
// ones for the memory of the q x q covariance (q = 20001), each before any work with its estimate.
TEST(IdentifyWork, ManyLogsAreRefusedBeforeAnyWork) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  const RunLog log = SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 40.0, 0.05, 1e-3, 9);
  const RunLog brief = SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 0.1, 0.05, 1e-3, 9);
  ASSERT_EQ(brief.size(), 3u);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta");
  for (const auto& [logs, field, message] :
       {std::tuple{std::vector<RunLog>(300, log), "step", "the fit's work is estimated at"},
        std::tuple{std::vector<RunLog>(5000, brief), "data", "the fit's matrices would hold about"}}) {
    try {
      Identify(truth, PdController(), logs, o);
      ADD_FAILURE() << logs.size() << " logs were not refused";
    } catch (const invalid_argument& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

// Issue 30.7: Ctrl-C took 11.7 s to stop a fit. A cancellation requested by the progress callback
// (Python's Ctrl-C, parallel.h) stops it within one segment's integration.
TEST(IdentifyCancel, ACancellationStopsTheFitPromptly) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  const RunLog log = SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 40.0, 0.05, 1e-3, 10);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho,motor_gain");
  o.step = 0.005;  // four times the work of the default, within the bound: a fit of seconds
  o.segments = 1;
  int calls = 0;
  std::chrono::steady_clock::time_point requested;
  const ProgressCallback progress = [&](size_t, size_t) {
    if (++calls == 2) {
      requested = std::chrono::steady_clock::now();
      RequestCancel();
    }
  };
  EXPECT_THROW(Identify(Model(Params(8.0, 0.25), Preset::kPhysical), PdController(), {log}, o, progress),
               cancelled);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - requested).count();
  EXPECT_GE(calls, 2);
  EXPECT_LT(seconds, 10.0);  // a guard against a fit that ignores the request (it runs 1 s)
  EXPECT_FALSE(CancelRequested());  // cleared
}

}  // namespace
}  // namespace wip

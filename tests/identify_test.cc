// wip/identify.h: the model identified from logged runs. The synthetic logs come from the library's
// own simulator (Dormand-Prince at rtol 1e-12, far tighter than the fit's Runge-Kutta 4 steps) with
// Gaussian noise of known sigma added; the truth is known, so the estimates and their intervals are
// checked against it, and a log from another model must fail the whiteness test.
#include "wip/identify.h"

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "wip/error.h"
#include "wip/simulate.h"
#include "wip/soft.h"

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

double Value(const IdentifyResult& r, const std::string& name) {
  for (const Estimate& e : r.estimates) {
    if (e.name == name) return e.value;
  }
  ADD_FAILURE() << "no estimate " << name;
  return std::nan("");
}
double Std(const IdentifyResult& r, const std::string& name) {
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
  const IdentifyResult r = Identify(start, PdController(), {log}, o);
  EXPECT_TRUE(r.converged) << r.termination;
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
  const IdentifyResult r = Identify(truth.WithSurface(Soft{0.15}), pid, {log}, o);
  EXPECT_EQ(sticks, 0);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(Value(r, "nu"), 0.1, 4 * Std(r, "nu"));
  EXPECT_LT(Std(r, "nu"), 0.01);
  EXPECT_TRUE(r.whiteness.passed) << r.whiteness.p_value;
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
  const IdentifyResult r = Identify(start, PdController(), {log}, o);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(Value(r, "nu"), 0.3, 4 * Std(r, "nu"));
  EXPECT_NEAR(Value(r, "motor_gain"), 1.0, 4 * Std(r, "motor_gain"));
  EXPECT_LT(Std(r, "nu"), 0.03);
  EXPECT_TRUE(r.whiteness.passed) << r.whiteness.p_value;
}

TEST(IdentifySoft, ASoftLogFittedWithoutNuFailsTheWhitenessTest) {
  SoftSummary s;
  const RunLog log = StickingLog(&s);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho,motor_gain");
  const IdentifyResult r = Identify(Model(Params(kZeta, kRho), Preset::kPhysical), PdController(), {log}, o);
  EXPECT_FALSE(r.whiteness.passed) << r.whiteness.p_value;
  EXPECT_LT(r.whiteness.p_value, 1e-6);
  ASSERT_FALSE(r.warnings.empty());
}

// The calibration of the intervals: 50 seeds of the smooth log above (tau 0..20 every 0.05,
// sigma 1e-3 rad), each fitted for zeta, rho and the motor factor from (8, 0.25, 0.8). For each
// quantity the 95% interval value +- 1.96 std must hold the truth in 88-100% of the seeds.
TEST(Identify, NinetyFivePercentIntervalsCoverTheTruthOverFiftySeeds) {
  const Model truth(Params(kZeta, kRho), Preset::kPhysical);
  const Model start(Params(8.0, 0.25), Preset::kPhysical);
  IdentifyOptions o;
  o.fit = ParseFitList("zeta,rho,motor_gain");
  int covered[3] = {0, 0, 0};
  const double exact[3] = {kZeta, kRho, 1.0};
  const char* const names[3] = {"zeta", "rho", "motor_gain"};
  constexpr int kSeeds = 50;
  const auto begin = std::chrono::steady_clock::now();
  for (int seed = 0; seed < kSeeds; ++seed) {
    const RunLog log =
        SyntheticLog(truth, PdController(), {0.3, 0.0, 0.0, 0.0, 0.0}, 20.0, 0.05, 1e-3, 100 + seed);
    const IdentifyResult r = Identify(start, PdController(), {log}, o);
    ASSERT_TRUE(r.converged) << "seed " << seed << ": " << r.termination;
    for (int k = 0; k < 3; ++k) {
      covered[k] += std::fabs(Value(r, names[k]) - exact[k]) <= 1.96 * Std(r, names[k]);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  RecordProperty("seconds", fmt::format("{:.2f}", seconds));
  for (int k = 0; k < 3; ++k) {
    const double coverage = static_cast<double>(covered[k]) / kSeeds;
    RecordProperty(names[k], fmt::format("{:.2f}", coverage));
    fmt::print("{}: coverage {:.2f}\n", names[k], coverage);
    EXPECT_GE(coverage, 0.88) << names[k];
    EXPECT_LE(coverage, 1.0) << names[k];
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
  const IdentifyResult r = Identify(Model(Params(kZeta, kRho), Preset::kPhysical), PdController(), {log}, o);
  EXPECT_FALSE(r.whiteness.passed);
  EXPECT_LT(r.whiteness.p_value, 1e-6);
  // The same log fitted with its own model is white.
  const IdentifyResult own = Identify(paper, PdController(), {log}, o);
  EXPECT_TRUE(own.whiteness.passed) << own.whiteness.p_value;
}

}  // namespace
}  // namespace wip


#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "test_utilities/golden.h"
#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/invariants.h"
#include "wip/soft.h"
#include "wip/soft_cycle.h"
#include "wip/soft_equilibria.h"
#include "wip/soft_simulate.h"

namespace wip {
namespace {

using testing::Pd;

using testing::GoldenSoft;
const Params kParams(reference::kZeta, reference::kRho);

// golden_soft.json meta.suggested_tolerances
constexpr double kEventTol = 1e-5;
constexpr double kStateTol = 1e-7;
constexpr double kBetaTol = 1e-5;
constexpr double kPeriodTol = 1e-4;

Model Soft(double nu) { return Model(kParams, Preset::kPaper, wip::Soft{nu}); }

const State kPdStart{-0.1, -0.1, 0.0, 0.1, 0.0};    // golden_soft.json pd.y0 (alpha, a', A, b, b')
const State kPidIc1{-0.1, -0.1, 0.0, 0.0, 0.0};     // pid.exact.IC1_bd0.y0
const State kPidIc2{-0.1, -0.1, 0.0, -0.1, 0.0};    // pid.exact.IC2_bdm0.1.y0

SoftSummary RunPid(const State& s0, double tau, double rtol = 1e-10, double dt_out = 0.0) {
  SoftOptions o;
  o.tau_end = tau;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  o.dt_out = dt_out;
  return SimulateSoft(Soft(0.1), testing::Pid(1.5, 0.2, 0.05), s0, o);
}

TEST(SoftPd, WheelAcceleratesForEverAtTheBranchEquilibrium) {
  const auto& ref = GoldenSoft()["pd"];
  SoftOptions o;
  o.tau_end = 200.0;
  const Controller c = testing::Pid(1.5, 0.2, 0.0);
  const SoftSummary s = SimulateSoft(Soft(0.05), c, kPdStart, o);
  ASSERT_EQ(s.termination, Termination::kReachedEnd);
  ASSERT_GE(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].kind, EventKind::kCross);  // |f| > nu at beta' = 0: no stick
  EXPECT_NEAR(s.events[0].tau, ref["events"][0]["t"].get<double>(), kEventTol);
  const auto& final = ref["states"]["200"];
  EXPECT_NEAR(s.final.alpha, final["alpha"].get<double>(), kStateTol);
  EXPECT_NEAR(s.final.beta_dot, final["betadot"].get<double>(), kStateTol);
  EXPECT_NEAR(s.final.beta, final["beta"].get<double>(), kBetaTol);
  // The wheel acceleration on the branch: (f - nu s)/D at the final state.
  const double f = HoldingFriction(Soft(0.05), c, s.final);
  const double accel = (f + 0.05) / SoftDeterminant(Soft(0.05), s.final.alpha);
  EXPECT_NEAR(accel, ref["betaddot_fit_late"].get<double>(), 1e-9);
  EXPECT_NEAR(accel, ref["betaddot_branch_minus_formula"].get<double>(), 1e-9);
  // The branch equilibrium alpha0^- of SLIP(-1).
  const auto branch = BranchEquilibria(Soft(0.05), c, -1);
  double nearest = 1e9;
  for (const auto& e : branch) {
    if (std::fabs(e.equilibrium.alpha) < std::fabs(nearest)) nearest = e.equilibrium.alpha;
  }
  EXPECT_NEAR(nearest, ref["alpha0_minus"].get<double>(), 1e-12);
  EXPECT_NEAR(s.final.alpha, nearest, 1e-12);
}

TEST(SoftPd, StatesMatchTheReferenceTrajectory) {
  const auto& states = GoldenSoft()["pd"]["states"];
  SoftOptions o;
  o.tau_end = 200.0;
  o.dt_out = 0.5;
  const SoftSummary s = SimulateSoft(Soft(0.05), testing::Pid(1.5, 0.2, 0.0), kPdStart, o);
  for (const auto& [key, ref] : states.items()) {
    const double tau = std::stod(key);
    const auto& p = s.trajectory.at(static_cast<size_t>(std::lround(tau / 0.5)));
    ASSERT_NEAR(p.tau, tau, 1e-9);
    EXPECT_NEAR(p.state.alpha, ref["alpha"].get<double>(), kStateTol) << tau;
    EXPECT_NEAR(p.state.alpha_dot, ref["alphadot"].get<double>(), kStateTol) << tau;
    EXPECT_NEAR(p.state.beta_dot, ref["betadot"].get<double>(), kStateTol) << tau;
    EXPECT_NEAR(p.state.beta, ref["beta"].get<double>(), kBetaTol) << tau;
  }
}

TEST(SoftPid, EventTimesDwellAndPeriodMatchTheReference) {
  for (const auto& [name, state] : {std::pair{"IC1_bd0", kPidIc1}, std::pair{"IC2_bdm0.1", kPidIc2}}) {
    const auto& ref = GoldenSoft()["pid"]["exact"][name];
    const SoftSummary s = RunPid(state, 4000.0);
    ASSERT_GE(s.events.size(), 6u) << name;
    for (size_t i = 0; i < 6; ++i) {
      EXPECT_NEAR(s.events[i].tau, ref["events"][i]["t"].get<double>(), kEventTol) << name << i;
      const std::string type = ref["events"][i]["type"];
      EXPECT_EQ(s.events[i].kind, type == "slip->stick" ? EventKind::kStick : EventKind::kSlip);
      EXPECT_EQ(s.events[i].mode_after, ref["events"][i]["s_to"].get<int>());
    }
    EXPECT_NEAR(s.events[0].tau, ref["first_stick_entry"].get<double>(), kEventTol);
    EXPECT_NEAR(s.events[1].tau, ref["first_sign_change_of_betadot"].get<double>(), kEventTol);
    EXPECT_NEAR(s.events[1].tau - s.events[0].tau, ref["stick_dwell"][0].get<double>(), kEventTol);
    EXPECT_NEAR(s.events[5].tau - s.events[1].tau, ref["period"].get<double>(), kPeriodTol);
    EXPECT_NEAR(s.events[0].state.A, ref["A_at_stick_entries"][0].get<double>(), 1e-10);
  }
}

TEST(SoftPid, CycleAnalysisFindsTheDeterministicLimitCycle) {
  const auto& ref = GoldenSoft()["pid"]["exact"]["IC1_bd0"];
  CycleOptions o;
  const CycleSummary c = AnalyseCycle(Soft(0.1), testing::Pid(1.5, 0.2, 0.05), kPidIc1, o);
  ASSERT_TRUE(c.periodic);
  EXPECT_NEAR(c.period, ref["period"].get<double>(), kPeriodTol);
  EXPECT_NEAR(c.half_period, ref["half_periods_between_stick_exits"][0].get<double>(), kPeriodTol);
  EXPECT_NEAR(c.stick_dwell, ref["stick_dwell"][0].get<double>(), kEventTol);
  EXPECT_NEAR(c.first_switch, ref["first_sign_change_of_betadot"].get<double>(), kEventTol);
  EXPECT_NEAR(c.alpha.hi, ref["cycle_ranges"]["alpha"][1].get<double>(), 1e-6);
  EXPECT_NEAR(c.beta_dot.hi, ref["cycle_ranges"]["betadot"][1].get<double>(), 1e-6);
  EXPECT_NEAR(c.A.hi, ref["cycle_ranges"]["A"][1].get<double>(), 1e-8);
  EXPECT_LT(c.contraction, 1e-10);  // super-stable: successive entries agree to round-off
}

// rho = 1.5: k1 S - zeta/2 - 1 = 1.5 (1/1.5 + 1.8) - 6 < 0 (ERRATA.md row 51) and the blocked
// wheel needs k1 > zeta/(2 rho) = 10/3 (SOFT.md D3): the PID holds the robot neither slipping nor
// stuck, and it falls. The summary says so and finds no cycle.
TEST(SoftPid, ACycleAnalysisOfARunThatFallsSaysSoAndFindsNoCycle) {
  const Model m(Params(reference::kZeta, 1.5), Preset::kPaper, wip::Soft{0.1});
  const CycleSummary c = AnalyseCycle(m, testing::Pid(1.5, 0.2, 0.05), kPidIc1, CycleOptions{});
  EXPECT_EQ(c.termination, Termination::kFell);
  EXPECT_GT(c.tau_final, 0.0);
  EXPECT_LT(c.tau_final, 1000.0);  // the first horizon: no run past the fall
  EXPECT_FALSE(c.periodic);
  EXPECT_NE(c.message.find("fell"), std::string::npos) << c.message;
}

TEST(SoftPid, ReferenceTrajectoryCsvIsReproduced) {
  std::ifstream in(std::string(WIP_TEST_DATA_DIR) + "/reference/ref_traj_pid_IC1.csv");
  std::string line;
  std::getline(in, line);  // header
  struct Row {
    double tau, alpha, alpha_dot, A, beta, beta_dot;
    int mode;
  };
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    Row r;
    char comma;
    ss >> r.tau >> comma >> r.alpha >> comma >> r.alpha_dot >> comma >> r.A >> comma >> r.beta >>
        comma >> r.beta_dot >> comma >> r.mode;
    rows.push_back(r);
  }
  ASSERT_GT(rows.size(), 100u);
  double last = 0.0;  // the file has a coarse grid and a zoom at the switch, not in order
  for (const Row& r : rows) last = std::max(last, r.tau);
  SoftOptions o;
  o.tau_end = last;
  o.dt_out = 1.0;  // the reference times are all integers
  const SoftSummary s = SimulateSoft(Soft(0.1), testing::Pid(1.5, 0.2, 0.05), kPidIc1, o);
  for (const Row& r : rows) {
    const size_t i = static_cast<size_t>(std::lround(r.tau));
    ASSERT_LT(i, s.trajectory.size());
    const State& q = s.trajectory[i].state;
    EXPECT_NEAR(q.alpha, r.alpha, kStateTol) << r.tau;
    EXPECT_NEAR(q.alpha_dot, r.alpha_dot, kStateTol) << r.tau;
    EXPECT_NEAR(q.A, r.A, kStateTol) << r.tau;
    EXPECT_NEAR(q.beta_dot, r.beta_dot, kStateTol) << r.tau;
    EXPECT_NEAR(q.beta, r.beta, kBetaTol) << r.tau;
    EXPECT_EQ(s.trajectory_modes[i], r.mode) << r.tau;
  }
}

TEST(SoftPid, EventTimesDoNotDependOnTheTolerance) {
  const SoftSummary a = RunPid(kPidIc1, 2000.0, 1e-10);
  const SoftSummary b = RunPid(kPidIc1, 2000.0, 1e-12);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_NEAR(a.events[i].tau, b.events[i].tau, kEventTol);
    EXPECT_EQ(a.events[i].kind, b.events[i].kind);
  }
}

TEST(SoftPid, StickHoldsTheWheelExactlyAndSwitchesSatisfyTheirConditions) {
  const Model m = Soft(0.1);
  const Controller c = testing::Pid(1.5, 0.2, 0.05);
  const SoftSummary s = RunPid(kPidIc1, 2000.0, 1e-10, 0.05);
  int stuck = 0;
  double beta_stuck = NAN;
  for (size_t i = 0; i < s.trajectory.size(); ++i) {
    if (s.trajectory_modes[i] != 0) {
      beta_stuck = NAN;
      continue;
    }
    ++stuck;
    EXPECT_EQ(s.trajectory[i].state.beta_dot, 0.0);
    if (std::isnan(beta_stuck)) beta_stuck = s.trajectory[i].state.beta;
    EXPECT_EQ(s.trajectory[i].state.beta, beta_stuck);
    EXPECT_LE(std::fabs(HoldingFriction(m, c, s.trajectory[i].state)), 0.1 * (1 + 1e-9));
  }
  EXPECT_GT(stuck, 100);  // 2 x 4.976 / 0.05
  for (const Event& e : s.events) {
    const double f = HoldingFriction(m, c, e.state);
    if (e.kind == EventKind::kStick) {
      EXPECT_EQ(e.state.beta_dot, 0.0);
      EXPECT_LE(std::fabs(f), 0.1);
    } else if (e.kind == EventKind::kSlip) {
      EXPECT_NEAR(std::fabs(f), 0.1, 1e-9);  // |f| reached nu
      EXPECT_EQ(e.mode_after, f > 0 ? 1 : -1);
    } else if (e.kind == EventKind::kCross) {
      EXPECT_GT(std::fabs(f), 0.1);
      EXPECT_EQ(e.mode_after, f > 0 ? 1 : -1);
    }
  }
}

// |first + switch (hysteresis 0.05) - exact| for the comparison integrators.
double FirstSwitchError(SoftMethod method, double parameter) {
  static const double exact = [] {
    const SoftSummary s = RunPid(kPidIc1, 800.0);
    for (const auto& [tau, dir] : s.switches) {
      if (dir == 1) return tau;
    }
    return std::nan("");
  }();
  SoftOptions o;
  o.method = method;
  o.tau_end = 800.0;
  if (method == SoftMethod::kTanh) o.delta = parameter;
  else o.step = parameter;
  const SoftSummary s = SimulateSoft(Soft(0.1), testing::Pid(1.5, 0.2, 0.05), kPidIc1, o);
  for (const auto& [tau, dir] : s.switches) {
    if (dir == 1) return std::fabs(tau - exact);
  }
  return std::numeric_limits<double>::infinity();
}

TEST(SoftIntegrators, NaiveSignRk4ConvergesToTheEventDrivenAnswer) {
  const double e1 = FirstSwitchError(SoftMethod::kNaiveSign, 0.02);
  const double e2 = FirstSwitchError(SoftMethod::kNaiveSign, 0.005);
  const double e3 = FirstSwitchError(SoftMethod::kNaiveSign, 0.00125);
  EXPECT_LT(e2, e1);
  EXPECT_LT(e3, e2);
  EXPECT_LT(e3, 0.1);
}

TEST(SoftIntegrators, TanhRegularisationConvergesAsDeltaShrinks) {
  const double e1 = FirstSwitchError(SoftMethod::kTanh, 1e-2);
  const double e2 = FirstSwitchError(SoftMethod::kTanh, 1e-3);
  const double e3 = FirstSwitchError(SoftMethod::kTanh, 1e-4);
  EXPECT_LT(e2, e1);
  EXPECT_LT(e3, e2);
  EXPECT_LT(e3, 0.5);
  // Order one in delta (SOFT.md table: 12.4, 1.2, 0.11 for delta = 1e-2, 1e-3, 1e-4).
  EXPECT_NEAR(std::log10(e1 / e3) / 2.0, 1.0, 0.25);
}

TEST(SoftIntegrators, MoreauJeanConvergesToFirstOrder) {
  const double e1 = FirstSwitchError(SoftMethod::kMoreauJean, 0.04);
  const double e2 = FirstSwitchError(SoftMethod::kMoreauJean, 0.02);
  const double e3 = FirstSwitchError(SoftMethod::kMoreauJean, 0.01);
  EXPECT_LT(e2, e1);
  EXPECT_LT(e3, e2);
  EXPECT_NEAR(std::log2(e2 / e3), 1.0, 0.3);  // O(dt), amplified by 1/|beta''| (SOFT.md)
}

TEST(SoftAnalysis, BranchEquilibriaMatchTheReferenceAndFlagVirtualRoots) {
  const auto& ref = GoldenSoft()["pd_stationary_points"]["branches"];
  const Controller c = testing::Pid(1.5, 0.2, 0.0);
  for (int s : {1, -1}) {
    const auto& b = ref[s > 0 ? "s=+1" : "s=-1"];
    const auto eq = BranchEquilibria(Soft(0.5), c, s);
    ASSERT_EQ(eq.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(eq[i].equilibrium.alpha, b["roots"][i].get<double>(), 1e-10);
      EXPECT_NEAR(eq[i].equilibrium.beta_ddot, b["betaddot"][i].get<double>(), 1e-9);
      EXPECT_EQ(eq[i].is_virtual, b["betaddot"][i].get<double>() * s < 0);
      // Certified: the enclosure is a proof of exactly one root and holds the reference root.
      EXPECT_TRUE(eq[i].equilibrium.certified);
      EXPECT_LE(eq[i].equilibrium.enclosure.lo, b["roots"][i].get<double>() + 1e-15);
      EXPECT_GE(eq[i].equilibrium.enclosure.hi, b["roots"][i].get<double>() - 1e-15);
    }
  }
}

TEST(SoftAnalysis, BlockedWheelEquilibriaNeedFarMoreFrictionThanThePaperSays) {
  // SOFT.md D2-D4, golden_soft.json blocked_wheel["correct (2 rho/zeta)"].
  const auto& ref = GoldenSoft()["blocked_wheel"]["correct (2 rho/zeta)"];
  const auto eq = BlockedWheelEquilibria(Soft(0.1), testing::Pid(1.5, 0.2, 0.0));
  bool found = false;
  for (const auto& e : eq) {
    if (e.alpha > 1.0) {
      found = true;
      EXPECT_NEAR(e.alpha, ref["alpha_star"][0].get<double>(), 1e-10);
      EXPECT_NEAR(e.required_friction, ref["stick_friction_correct"][0].get<double>(), 1e-8);
      EXPECT_FALSE(e.sticks);
    }
    EXPECT_TRUE(e.certified);
    EXPECT_TRUE(e.enclosure.contains(e.alpha));
  }
  EXPECT_TRUE(found);
}

TEST(SoftAnalysis, BranchFixedPointIsNotAnEquilibriumOfTheInclusion) {
  // SOFT.md D13 and golden_soft.json pid.analytic.
  const auto& ref = GoldenSoft()["pid"]["analytic"];
  const InclusionCheck r = CheckBranchFixedPoint(Soft(0.1), testing::Pid(1.5, 0.2, 0.05));
  EXPECT_NEAR(r.A_branch, ref["A_plus"].get<double>(), 1e-14);
  EXPECT_NEAR(r.slip_beta_ddot, ref["betaddot_at_Aplus_branch"].get<double>(), 1e-14);
  EXPECT_NEAR(r.f_over_nu, ref["f_over_nu_at_A"].get<double>(), 1e-12);
  EXPECT_NEAR(r.stick_alpha_ddot, ref["stick_alphaddot_at_Aplus"].get<double>(), 1e-15);
  EXPECT_FALSE(r.equilibrium_of_inclusion);
  for (size_t i = 0; i < 3; ++i) {
    const double want = ref["stick_char_roots"][i][0].get<double>();
    double best = 1e300;
    for (const auto& got : r.stick_roots) best = std::min(best, std::fabs(got.real() - want));
    EXPECT_LT(best, 1e-10);
  }
  // The same A^+ as the PID branch equilibrium of SLIP(+1).
  const auto branch = BranchEquilibria(Soft(0.1), testing::Pid(1.5, 0.2, 0.05), 1);
  ASSERT_EQ(branch.size(), 1u);
  EXPECT_NEAR(branch[0].equilibrium.A, ref["A_plus"].get<double>(), 1e-14);
}

TEST(SoftAnalysis, BranchConservationLawIsConservedWithoutDamping) {
  // SOFT.md D6: E_nu with -nu s sin(alpha) is conserved along a slip branch when k2 = 0.
  const Model m = Soft(0.05);
  const Controller c = testing::Pid(1.5, 0.0, 0.0);
  SoftOptions o;
  o.tau_end = 20.0;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.dt_out = 0.1;
  const State start{0.1, 0.0, 0.0, -5.0, 0.0};  // fast enough never to stop within tau = 20
  const SoftSummary s = SimulateSoft(m, c, start, o);
  ASSERT_TRUE(s.events.empty());
  const double phi = +0.05;  // SLIP(-1): phi = -nu s
  const double e0 = ConservationLaw(m, c.gains, start.alpha, start.alpha_dot, phi);
  for (const Sample& p : s.trajectory) {
    EXPECT_NEAR(ConservationLaw(m, c.gains, p.state.alpha, p.state.alpha_dot, phi), e0, 1e-9);
  }
}

TEST(SoftNoise, RunsAreReproducibleAndIndependentOfTheThreadCount) {
  CycleOptions o;
  o.noise = 1e-5;
  o.noise_runs = 4;
  o.noise_horizon = 1000.0;
  o.cycles = 1;
  o.seed = 9;
  o.threads = 1;
  const CycleSummary a = AnalyseCycle(Soft(0.1), testing::Pid(1.5, 0.2, 0.05), kPidIc1, o);
  o.threads = 2;
  const CycleSummary b = AnalyseCycle(Soft(0.1), testing::Pid(1.5, 0.2, 0.05), kPidIc1, o);
  EXPECT_EQ(a.switch_time_mean, b.switch_time_mean);
  EXPECT_EQ(a.switch_time_std, b.switch_time_std);
  EXPECT_GT(a.switch_time_std, 0.0);
  // The spread is small against the deterministic switch (SOFT.md: std ~ 4e4 eps = 0.4).
  EXPECT_NEAR(a.switch_time_mean, 747.0, 2.0);
  o.seed = 10;
  const CycleSummary c = AnalyseCycle(Soft(0.1), testing::Pid(1.5, 0.2, 0.05), kPidIc1, o);
  EXPECT_NE(a.switch_time_mean, c.switch_time_mean);
}

TEST(Soft, BadInputNamesTheField) {
  SoftOptions o;
  o.delta = 0.0;
  EXPECT_INVALID_ARGUMENT(SimulateSoft(Soft(0.1), testing::Pid(1.5, 0.2, 0.05), kPidIc1, o), "delta",
                          "[1e-12, 1]");
  EXPECT_INVALID_ARGUMENT(ParseSoftMethod("euler"), "method", "filippov, naive-sign");
  EXPECT_INVALID_ARGUMENT(BranchEquilibria(Soft(0.1), testing::Pid(1.5, 0.2, 0.0), 0), "branch", "+1, -1");
}

TEST(SoftEquilibria, ComposesTheBranchesTheBlockedWheelAndTheInclusionCheck) {
  const Model model = Soft(0.1);
  const Controller pid = testing::Pid(1.5, 0.2, 0.05);
  const SoftEquilibriaSummary both = SoftEquilibria(model, pid, 0);
  const std::vector<BranchEquilibrium> plus = BranchEquilibria(model, pid, 1);
  const std::vector<BranchEquilibrium> minus = BranchEquilibria(model, pid, -1);
  ASSERT_EQ(both.branches.size(), plus.size() + minus.size());
  for (size_t i = 0; i < both.branches.size(); ++i) {
    const bool first = i < plus.size();
    EXPECT_EQ(both.branches[i].first, first ? 1 : -1);
    EXPECT_EQ(both.branches[i].second.equilibrium.alpha,
              (first ? plus[i] : minus[i - plus.size()]).equilibrium.alpha);
  }
  EXPECT_EQ(both.blocked_wheel.size(), BlockedWheelEquilibria(model, pid).size());
  EXPECT_EQ(both.branch_fixed_point.A_branch, CheckBranchFixedPoint(model, pid).A_branch);
  EXPECT_EQ(SoftEquilibria(model, pid, -1).branches.size(), minus.size());
  EXPECT_INVALID_ARGUMENT(SoftEquilibria(model, pid, 2), "branch", "branch = 2 is out of range");
}

}  // namespace
}  // namespace wip

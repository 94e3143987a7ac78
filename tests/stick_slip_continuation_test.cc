// The soft ground's stick-slip cycle continued as a fixed point of its return map (continuation.h
// start = stick-slip; lib/src/continuation/stick_slip*.cc), checked against the simulation-based
// measurement (soft.h AnalyseCycle) and the reference numbers of the exact event-driven solution.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../lib/src/continuation/continuation_internal.h"
#include "wip/continuation.h"
#include "wip/dynamics.h"
#include "wip/soft_cycle.h"
#include "wip/soft_simulate.h"

namespace wip {
namespace {

// The paper's soft-ground case (SOFT.md 3b): zeta = 10, rho = 0.2, PID (1.5, 0.2, 0.05).
const Params kParams(10.0, 0.2);
Model SoftGround(double nu) { return Model(kParams, Preset::kPaper, Soft{nu}); }

ContinuationOptions StickSlip(Parameter p, double from, double to) {
  ContinuationOptions o;
  o.start = ContinuationStart::kStickSlip;
  o.parameter = p;
  o.from = from;
  o.to = to;
  return o;
}

// The period AnalyseCycle measures by simulation from wip cycle's initial state.
CycleSummary Simulated(double nu, Gains gains = kPaperPidGains) {
  CycleOptions o;
  o.soft.rtol = 1e-11;
  o.soft.atol = 1e-13;
  return AnalyseCycle(SoftGround(nu), ControllerWith(gains),
                      State{-0.1, -0.1, 0.0, 0.0, 0.0}, o);
}

std::vector<SpecialPoint> OfKind(const Branch& b, SpecialKind kind) {
  std::vector<SpecialPoint> out;
  for (const SpecialPoint& p : b.special_points) {
    if (p.kind == kind) out.push_back(p);
  }
  return out;
}

TEST(StickSlipContinuation, StartsOnThePaperCycleThatWipCycleFinds) {
  const Branch b = Continue(SoftGround(0.1), kPaperPidGains, StickSlip(Parameter::kNu, 0.1, 0.12));
  ASSERT_GE(b.points.size(), 2u) << b.message;
  EXPECT_EQ(b.curve, CurveKind::kStickSlip);
  const ContinuationPoint& p = b.points.front();
  EXPECT_EQ(p.parameter, 0.1);
  // SOFT.md 3b, the exact event-driven solution: period and the dwell of each stick phase.
  ASSERT_TRUE(p.period && p.dwell && p.amplitude);
  EXPECT_NEAR(*p.period, 1925.186861, 1e-6);  // to the reference's last digit
  EXPECT_NEAR(*p.dwell, 4.976413443, 1e-7);
  EXPECT_NEAR(p.amplitude->alpha, 0.054959, 2e-6);  // SOFT.md gives 6 digits
  EXPECT_NEAR(p.amplitude->beta_dot, 1.753727, 2e-6);
  EXPECT_NEAR(std::fabs(p.A), 0.19083969, 1e-8);  // the slip branch's |A^s| (SOFT.md D13): it sticks there
  // Super-stable (SOFT.md 3b): the ~957-unit slip phases contract by e^-145.
  ASSERT_EQ(p.multipliers.size(), 3u);
  for (const auto& m : p.multipliers) EXPECT_LT(std::abs(m), 1e-6);
  EXPECT_TRUE(p.stable);
  EXPECT_EQ(b.special_points.back().kind, SpecialKind::kEnd);
  EXPECT_NEAR(b.points.back().parameter, 0.12, 1e-12);
}

TEST(StickSlipContinuation, MatchesTheSimulatedCycleAtOtherNu) {
  for (const double nu : {0.08, 0.12, 0.15}) {
    const Branch b = Continue(SoftGround(0.1), kPaperPidGains, StickSlip(Parameter::kNu, 0.1, nu));
    ASSERT_EQ(b.special_points.back().kind, SpecialKind::kEnd) << nu << ": " << b.message;
    const ContinuationPoint& end = b.points.back();
    ASSERT_NEAR(end.parameter, nu, 1e-12);
    const CycleSummary s = Simulated(nu);
    ASSERT_TRUE(s.periodic) << nu;
    EXPECT_NEAR(*end.period, s.period, 1e-6) << nu;  // absolute: 5e-10 relative
    EXPECT_NEAR(*end.dwell, s.stick_dwell, 1e-6) << nu;
  }
}

TEST(StickSlipContinuation, SensitivityJacobianAgreesWithCentralDifferences) {
  const Model m = SoftGround(0.1);
  const Controller c = ControllerWith(kPaperPidGains);
  for (const Parameter p : {Parameter::kNu, Parameter::kK3}) {
    const detail::Setting s = detail::SettingOf(m, c.gains, p, std::nullopt);
    const double p0 = s.base[static_cast<int>(p)];
    // The cycle's stick entry: Newton's start, from the simulation.
    const Branch b = Continue(m, kPaperPidGains, StickSlip(p, p0, p0 * 1.001));
    ASSERT_FALSE(b.points.empty());
    const Eigen::Vector3d x(b.points.front().alpha, 0.0, b.points.front().A);
    const double rtol = 1e-12;
    // events = 1: the stick phase to its exit (a large Jacobian: the blocked wheel is unstable);
    // 3: through the slip, the stick entry (saltation) and the next stick; -1: the whole map.
    const std::vector<int> structure = detail::StickSlipMap(s, x, p0, {}, 2, rtol).modes;
    ASSERT_EQ(structure.size(), 4u);  // stick, slip, stick, slip
    for (const int events : {1, 3, -1}) {
      const auto at = [&](const Eigen::Vector3d& y, double q) {
        return detail::StickSlipMap(s, y, q, structure, 2, rtol, events);
      };
      const detail::StickSlipReturn r = at(x, p0);
      ASSERT_TRUE(r.failure.empty()) << r.failure;
      // Small steps: the cycle sticks with |f| = 0.9924 nu (SOFT.md 3b), so a perturbation of
      // ~1e-3 changes the structure and the map's curvature is large; O(h^2) below 1e-6.
      const double h = 1e-7;
      Eigen::Matrix3d fd;
      Eigen::Vector3d fd_period;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[k] = h;
        const detail::StickSlipReturn plus = at(x + e, p0), minus = at(x - e, p0);
        fd.col(k) = (plus.x - minus.x) / (2 * h);
        fd_period[k] = (plus.period - minus.period) / (2 * h);
      }
      const double hp = 1e-6 * std::fabs(p0);
      const detail::StickSlipReturn plus = at(x, p0 + hp), minus = at(x, p0 - hp);
      const Eigen::Vector3d fd_p = (plus.x - minus.x) / (2 * hp);
      const double fd_period_p = (plus.period - minus.period) / (2 * hp);
      const auto tol = [](double scale) { return 1e-6 * std::max(1.0, scale); };
      EXPECT_LE((r.dx - fd).norm(), tol(fd.norm())) << events << "\n" << r.dx << "\n" << fd;
      EXPECT_LE((r.dp - fd_p).norm(), tol(fd_p.norm())) << events << "\n" << r.dp << "\n" << fd_p;
      EXPECT_LE((r.dperiod_dx - fd_period).norm(), tol(fd_period.norm()))
          << events << "\n" << r.dperiod_dx << "\n" << fd_period;
      EXPECT_NEAR(r.dperiod_dp, fd_period_p, tol(std::fabs(fd_period_p))) << events;
    }
  }
}

TEST(StickSlipContinuation, ContinuesInK3FromThePaperPoint) {
  const double k3 = 0.08;
  const Branch b = Continue(SoftGround(0.1), kPaperPidGains, StickSlip(Parameter::kK3, 0.05, k3));
  ASSERT_GE(b.points.size(), 2u) << b.message;
  EXPECT_NEAR(*b.points.front().period, 1925.186861, 1e-6 * 1925.186861);
  ASSERT_EQ(b.special_points.back().kind, SpecialKind::kEnd) << b.message;
  const ContinuationPoint& end = b.points.back();
  ASSERT_NEAR(end.parameter, k3, 1e-12);
  Gains g = kPaperPidGains;
  g.k3 = k3;
  const CycleSummary s = Simulated(0.1, g);
  ASSERT_TRUE(s.periodic);
  EXPECT_NEAR(*end.period, s.period, 1e-6 * s.period);
  EXPECT_NEAR(*end.dwell, s.stick_dwell, 1e-6);
}

TEST(StickSlipContinuation, LocatesTheStructureChangeWhereASlipPhaseGrazes) {
  // Lowering k1 from 1.25, a slip phase's interior minimum of |beta'| sinks to 0: past it the
  // wheel sticks there too, a cycle of another structure (more stick phases per period).
  const Branch b = Continue(SoftGround(0.1), kPaperPidGains, StickSlip(Parameter::kK1, 1.25, 1.0));
  const std::vector<SpecialPoint> change = OfKind(b, SpecialKind::kStructureChange);
  ASSERT_EQ(change.size(), 1u) << b.message;
  const double k1 = change[0].point.parameter;
  std::printf("structure change at k1 = %.12g: %s\n", k1, change[0].note.c_str());
  EXPECT_THAT(change[0].note, testing::HasSubstr("grazes beta' = 0"));
  EXPECT_EQ(b.points.back().special, SpecialKind::kStructureChange);  // the branch ends there
  EXPECT_GT(k1, 1.2027);
  EXPECT_LT(k1, 1.2028);
  // The simulation on either side, 1e-6 away: the same cycle just before, another just past.
  // (Closer, the simulation's steps straddle the shallow dip below beta' = 0 and miss it.)
  Gains g = kPaperPidGains;
  g.k1 = k1 + 1e-6;
  const CycleSummary before = Simulated(0.1, g);
  ASSERT_TRUE(before.periodic);
  EXPECT_NEAR(before.period, *change[0].point.period, 1e-5 * before.period);
  g.k1 = k1 - 1e-6;
  const CycleSummary past = Simulated(0.1, g);
  EXPECT_GT(std::fabs(past.period - *change[0].point.period), 0.1 * before.period);
}

TEST(StickSlipContinuation, TheFieldIsContinuousAtTheStickExit) {
  // stick_slip_map.cc applies the saltation matrix at every event; at a stick exit it must be the
  // identity: there f = s nu, so the slip field's beta'' = (f - nu s)/D = 0 and its alpha'' is
  // the stick's g_a (SOFT.md section 1).
  const Model m = SoftGround(0.1);
  const Controller c = ControllerWith(kPaperPidGains);
  SoftOptions o;
  o.tau_end = 2000.0;
  const SoftSummary run = SimulateSoft(m, c, State{-0.1, -0.1, 0.0, 0.0, 0.0}, o);
  int exits = 0;
  bool stuck = false;
  for (const Event& e : run.events) {
    if (e.kind == EventKind::kStick) stuck = true;
    if (e.kind != EventKind::kSlip || !stuck) continue;
    ++exits;
    const State& x = e.state;
    const double y[kFullDim] = {x.alpha, x.alpha_dot, x.beta, 0.0, x.A};
    double slip[kFullDim];
    FullRhs(m, c, y, slip, -m.nu() * e.mode_after);
    const Flow flow = Flow::Of(m, c);
    const double stick = StickAlphaDdot(flow, x.alpha, Torque(flow, x.alpha, x.alpha_dot, x.A));
    EXPECT_NEAR(slip[kBetaDot], 0.0, 1e-10);
    EXPECT_NEAR(slip[kAlphaDot], stick, 1e-10);
  }
  EXPECT_GE(exits, 1);
}

}  // namespace
}  // namespace wip

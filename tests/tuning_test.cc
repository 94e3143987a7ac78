#include "wip/tuning.h"

#include <cmath>

#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/basin.h"
#include "wip/linearize.h"
#include "wip/separatrix.h"

namespace wip {
namespace {

using testing::Pd;
using testing::Pid;

const Params kParams(reference::kZeta, reference::kRho);


TEST(Tune, DecayReachesTheCriticalDampingOptimum) {
  // PD on flat ground at fixed k1: lambda^2 + k2 S lambda + c = 0, c = k1 S - zeta/2 - 1. The
  // spectral abscissa is smallest, -sqrt(c), at critical damping k2* = 2 sqrt(c)/S
  // (golden_smooth.json horizontal_PD.P.cases[1] k2_focus_to_node = 0.5205412861444983).
  const Model m(kParams, Preset::kPaper);
  TuneOptions o;
  o.objective = TuneObjective::kDecay;
  o.damping_floor = 0.0;
  o.bounds = {{Parameter::kK2, 0.0, 2.0}};
  const TuneSummary s = Tune(m, Pd(1.5, 0.05), o);
  ASSERT_TRUE(s.feasible);
  const double c = 1.5 * 5.24 - 6.0;
  EXPECT_NEAR(s.objective, -std::sqrt(c), 1e-6);
  EXPECT_NEAR(s.gains.k2, 0.5205412861444983, 1e-3);  // flat minimum: the abscissa is a kink
  EXPECT_EQ(s.gains.k1, 1.5);
  EXPECT_EQ(s.status, TuneStatus::kOptimal);
  ASSERT_FALSE(s.history.empty());
  EXPECT_EQ(s.history.front().phase, TunePhase::kGlobal);
  EXPECT_EQ(s.history.back().phase, TunePhase::kLocal);  // COBYLA polishes ISRES's best
}

TEST(Tune, TheBasinObjectiveOfAPdControllerIsTheExactDampedBasin) {
  // k3 = 0: the planar flow, whose basin ExactBasin closes.
  const Model m(kParams, Preset::kPaper);
  TuneOptions o;
  o.objective = TuneObjective::kBasin;
  o.bounds = {{Parameter::kK2, 0.02, 0.5}};
  o.global_evaluations = 20;
  o.local_evaluations = 10;
  const TuneSummary s = Tune(m, Pd(1.5, 0.05), o);
  ASSERT_TRUE(s.feasible);
  Controller best = Pd(1.5, 0.05);
  best.gains = s.gains;
  EXPECT_NEAR(s.objective, ExactBasin(m, best, BasinOptions{}).area, 1e-12);
  EXPECT_GT(s.objective, ExactBasin(m, Pd(1.5, 0.05), BasinOptions{}).area);  // more damping, more caught
  // The paper's gains are PID (k3 = 0.05): the flow is 3-D and their objective is the caught area
  // of a 40 x 40 grid of (alpha, alpha', A = 0) on the ensemble engine, cell by cell the scalar
  // engine's up to boundary cells (at most 2 of 1600 here, each 9/1600 of area).
  Controller paper;
  paper.gains = kPaperPidGains;
  BasinOptions grid;
  grid.alpha_points = grid.alpha_dot_points = 40;
  grid.exact = false;
  grid.engine = Engine::kScalar;
  const double cell = 9.0 / 1600;
  EXPECT_NEAR(s.paper_objective, Basin(m, paper, grid).caught_area, 2 * cell + 1e-12);
  EXPECT_GT(s.paper_objective, 100 * cell);
}

TEST(Tune, IsReproducibleWithASeed) {
  const Model m(kParams, Preset::kPaper);
  TuneOptions o;
  o.objective = TuneObjective::kDecay;
  o.bounds = {{Parameter::kK1, 0.5, 5.0}, {Parameter::kK2, 0.01, 2.0}, {Parameter::kK3, 0.0, 1.0}};
  o.seed = 123;
  Controller c = Pd(1.5, 0.2);
  c.gains.k3 = 0.05;
  const TuneSummary a = Tune(m, c, o);
  const TuneSummary b = Tune(m, c, o);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ(a.history[i].objective, b.history[i].objective);
  }
  EXPECT_EQ(a.gains, b.gains);
  // Better than the paper's gains (spectral abscissa -0.1520).
  EXPECT_LT(a.objective, a.paper_objective);
  EXPECT_NEAR(a.paper_objective, -0.15198831831776283, 1e-10);
}

TEST(Tune, EveryFeasibleRecordedEvaluationRespectsTheConstraints) {
  const Model m(kParams, Preset::kPaper);
  TuneOptions o;
  o.objective = TuneObjective::kDecay;
  o.damping_floor = 0.4;
  o.hurwitz_margin = 0.05;
  o.bounds = {{Parameter::kK1, 0.5, 5.0}, {Parameter::kK2, 0.0, 2.0}, {Parameter::kK3, -0.5, 1.0}};
  Controller c = Pd(1.5, 0.2);
  c.gains.k3 = 0.05;
  const TuneSummary s = Tune(m, c, o);
  int feasible = 0;
  for (const TuneEvaluation& e : s.history) {
    if (!e.feasible) continue;
    ++feasible;
    Controller at = c;
    at.gains = e.gains;
    const Linearization l = Linearize(m, at);
    EXPECT_LE(l.spectral_abscissa, -0.05 + 1e-12);
    EXPECT_GE(l.damping_ratio, 0.4 - 1e-12);
    for (const GainBound& b : o.bounds) {
      const double v = GainOf(b.gain, e.gains);
      EXPECT_GE(v, b.lo);
      EXPECT_LE(v, b.hi);
    }
  }
  EXPECT_GT(feasible, 10);
}

TEST(Tune, IseWithinTorqueLimitsBeatsThePapersGains) {
  const Model m(kParams, Preset::kPaper);
  Controller c = Pd(1.5, 0.2);
  c.gains.k3 = 0.05;
  c.torque_limit = 2.0;
  c.wheel_speed_limit = 10.0;
  TuneOptions o;
  o.objective = TuneObjective::kIse;
  o.bounds = {{Parameter::kK1, 0.5, 5.0}, {Parameter::kK2, 0.01, 2.0}, {Parameter::kK3, 0.0, 0.5}};
  o.global_evaluations = 150;
  o.local_evaluations = 60;
  const TuneSummary s = Tune(m, c, o);
  ASSERT_TRUE(s.feasible);
  EXPECT_TRUE(s.paper_feasible);
  EXPECT_LT(s.objective, s.paper_objective);
}

// Issue 30: a study at zeta = 1e-3, rho = 1e3 ran its ISE tuning for over 10 min: the wheel mode
// near -4e6 held every Dormand-Prince run to ~3.6e7 steps (15 s). On the L-stable method each run
// takes hundreds of steps, every evaluation is scored, and the torque limit is still judged.
TEST(Tune, IseAtTheStiffExtremeScoresEveryEvaluation) {
  const Model m(Params(1e-3, 1e3), Preset::kPaper);
  Controller c = Pid(1.5, 0.2, 0.05);
  c.torque_limit = 2.0;
  c.wheel_speed_limit = 10.0;
  TuneOptions o;
  o.objective = TuneObjective::kIse;
  o.bounds = {{Parameter::kK1, 0.5, 5.0}, {Parameter::kK2, 0.01, 2.0}, {Parameter::kK3, 0.0, 1.0}};
  o.global_evaluations = 24;
  o.local_evaluations = 8;
  const TuneSummary s = Tune(m, c, o);
  ASSERT_TRUE(s.feasible);
  int scored = 0;
  for (const TuneEvaluation& e : s.history) {
    EXPECT_FALSE(e.failed) << e.index << " " << e.note;
    if (e.objective < 1e9) ++scored;  // not the infeasible score of a run that did not finish
  }
  EXPECT_EQ(scored, static_cast<int>(s.history.size()));
  EXPECT_LE(s.objective, s.paper_objective);
}

TEST(Tune, BadBoundsNameTheOption) {
  EXPECT_INVALID_ARGUMENT(ParseGainBound("k4:0:1"), "bound", "NAME in k1, k2, k3, h0");
  EXPECT_INVALID_ARGUMENT(ParseGainBound("k1:2:1"), "bound", "LO <= HI");
  EXPECT_INVALID_ARGUMENT(ParseTuneObjective("fast"), "objective", "decay, basin, ise, robust");
  TuneOptions o;
  EXPECT_INVALID_ARGUMENT(o.Validate(), "bound", "bound is missing");
  o.bounds = {{Parameter::kK2, 1.0, 0.5}};  // built in code, not parsed: still judged
  EXPECT_INVALID_ARGUMENT(o.Validate(), "bound", "bound k2 = 1:0.5 is not LO:HI", "LO <= HI");
}

}  // namespace
}  // namespace wip

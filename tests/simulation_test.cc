#include "wip/simulation.h"

#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/model.h"
#include "wip/simulate.h"
#include "wip/soft_simulate.h"

namespace wip {
namespace {

using testing::Pd;

const Params kParams(reference::kZeta, reference::kRho);
const Model kFlat(kParams, Preset::kPaper);
const Model kSoft(kParams, Preset::kPaper, Soft{0.1});
const State kTilt{0.5, 0.0, 0.0, 0.0, 0.0};

TEST(SimulationRequest, AnOptionOfAnotherGroundIsRefusedByTheRequestsRule) {
  EXPECT_INVALID_ARGUMENT(RequireSimulateOptionsUsed(kFlat, {"", 0.1, {}}), "noise",
                          "noise is given but surface = flat does not use it");
  EXPECT_INVALID_ARGUMENT(RequireSimulateOptionsUsed(kSoft, {"filippov", std::nullopt, {"delta"}}),
                          "delta", "allowed only with surface = soft, method = tanh");
  EXPECT_INVALID_ARGUMENT(RequireSimulateOptionsUsed(kSoft, {"tanh", 0.0, {"seed"}}), "seed",
                          "allowed only with surface = soft and noise > 0");
  EXPECT_INVALID_ARGUMENT(RequireSimulateOptionsUsed(kSoft, {"", std::nullopt, {"threshold"}}),
                          "threshold", "has no effect on soft ground");
  EXPECT_INVALID_ARGUMENT(RequireSimulateOptionsUsed(kFlat, {"", std::nullopt, {"hysteresis"}}),
                          "hysteresis", "surface = flat does not use it");
  RequireSimulateOptionsUsed(kSoft, {"tanh", 0.1, {"delta", "seed", "hysteresis"}});
  RequireSimulateOptionsUsed(kFlat, {"rk4", std::nullopt, {"equations", "threshold"}});
}

TEST(SimulationRequest, TheModelsGroundChoosesTheIntegratorAndItsDefaultMethod) {
  const SimulationRequest q;
  const SimulationPlan flat = PlanSimulation(kFlat, q);
  EXPECT_FALSE(flat.soft());
  EXPECT_EQ(flat.method(), "dopri5");
  const SimulationPlan soft = PlanSimulation(kSoft, q);
  EXPECT_TRUE(soft.soft());
  EXPECT_EQ(soft.method(), "filippov");
  // The fields both integrators have are the request's on either ground; the budget, where not
  // set, each integrator's own.
  const SoftOptions& so = std::get<SoftOptions>(soft.options);
  EXPECT_EQ(so.tau_end, q.tau_end);
  EXPECT_EQ(so.step, q.step);
  EXPECT_EQ(so.max_steps, SoftOptions{}.max_steps);
  EXPECT_EQ(std::get<SimulateOptions>(flat.options).max_steps, SimulateOptions{}.max_steps);
}

TEST(SimulationRequest, AGroundsOwnCopyOfASharedFieldIsRefusedNotLost) {
  SimulationRequest q;
  q.soft.tau_end = 500.0;  // the request's tau_end is the one every ground uses
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kSoft, q), "tau_end",
                          "tau_end is set on the request's soft options");
  q = SimulationRequest{};
  q.rigid.rtol = 1e-6;
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kFlat, q), "rtol",
                          "rtol is set on the request's rigid options");
  q = SimulationRequest{};
  q.soft.max_steps = 10;  // no request budget: the ground's own is kept
  EXPECT_EQ(std::get<SoftOptions>(PlanSimulation(kSoft, q).options).max_steps, 10);
  q.max_steps = 20;
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kSoft, q), "max_steps", "set the request's own max_steps");
}

TEST(SimulationRequest, ARunIsTheGroundsIntegratorsRunExactly) {
  SimulationRequest q;
  q.tau_end = 5.0;
  const SimulationResult flat = RunSimulation(kFlat, Pd(1.5, 0.05), kTilt, q);
  ASSERT_FALSE(flat.soft());
  SimulateOptions o;
  o.tau_end = 5.0;
  const SimulateSummary direct = Simulate(kFlat, Pd(1.5, 0.05), kTilt, o);
  const SimulateSummary& s = std::get<SimulateSummary>(flat.summary);
  EXPECT_EQ(s.final.alpha, direct.final.alpha);
  EXPECT_EQ(s.steps, direct.steps);

  q.method = SoftMethod::kTanh;
  const SimulationResult soft = RunSimulation(kSoft, Pd(1.5, 0.05), kTilt, q);
  ASSERT_TRUE(soft.soft());
  SoftOptions so;
  so.method = SoftMethod::kTanh;
  so.tau_end = 5.0;
  so.step = 1e-3;
  const SoftSummary sd = SimulateSoft(kSoft, Pd(1.5, 0.05), kTilt, so);
  const SoftSummary& ss = std::get<SoftSummary>(soft.summary);
  EXPECT_EQ(ss.final.alpha, sd.final.alpha);
  EXPECT_EQ(ss.steps, sd.steps);
}

TEST(SimulationRequest, AMethodIsJudgedAgainstTheTableOfTheModelsGround) {
  SimulationRequest q;
  q.method = std::string("rk4");
  EXPECT_EQ(PlanSimulation(kFlat, q).method(), "rk4");
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kSoft, q), "method",
                          "method = 'rk4' is unknown on soft ground: allowed filippov, naive-sign, "
                          "tanh, moreau-jean");
  q.method = Method::kRk78;  // an enum of the other ground reads as its name
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kSoft, q), "method", "method = 'rk78' is unknown on soft");
  q.method = std::string("moreau-jean");
  EXPECT_EQ(PlanSimulation(kSoft, q).method(), "moreau-jean");
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kFlat, q), "method",
                          "method = 'moreau-jean' is unknown: allowed dopri5, rk4, rk78, rosenbrock4");
  q.method = SoftMethod::kNaiveSign;
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kFlat, q), "method", "method = 'naive-sign' is unknown");
}

TEST(SimulationRequest, OptionsTheGroundDoesNotUseAreRefusedBeforeTheMethodAndDomains) {
  SimulationRequest q;
  q.noise = 0.1;
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kFlat, q), "noise", "surface = flat does not use it");
  q = SimulationRequest{};
  q.threshold = "alpha:0.2";  // given, whether or not `given` lists it
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kSoft, q), "threshold", "has no effect on soft ground");
  q.method = std::string("euler");  // refused for the threshold first
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kSoft, q), "threshold", "has no effect on soft ground");
  q = SimulationRequest{};
  q.given = {"delta"};
  q.method = std::string("filippov");
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kSoft, q), "delta", "method = tanh");
  q = SimulationRequest{};
  q.equations = "half";
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kFlat, q), "equations", "allowed full, reduced");
  q = SimulationRequest{};
  q.rtol = 2.0;
  EXPECT_INVALID_ARGUMENT(PlanSimulation(kSoft, q), "rtol", "rtol");
}

TEST(SimulationRequest, NoiseBecomesTheKicksOnSoftGround) {
  SimulationRequest q;
  q.noise = 1e-3;
  q.seed = 7;
  const SoftOptions o = std::get<SoftOptions>(PlanSimulation(kSoft, q).options);
  ASSERT_TRUE(o.kicks.has_value());
  EXPECT_EQ(o.kicks->amplitude, 1e-3);
  EXPECT_EQ(o.kicks->seed, 7u);
  q.noise = 0.0;
  EXPECT_FALSE(std::get<SoftOptions>(PlanSimulation(kSoft, q).options).kicks.has_value());
}

TEST(SimulationRequest, SamplesStreamWithTheirModeAndAPlanServesOnlyItsGround) {
  SimulationRequest q;
  q.tau_end = 1.0;
  q.rigid.dt_out = 0.25;
  std::vector<int> modes;
  q.on_sample = [&modes](const Sample&, int mode) { modes.push_back(mode); };
  const SimulationPlan plan = PlanSimulation(kFlat, q);
  const SimulationResult r = RunSimulation(kFlat, Pd(1.5, 0.05), kTilt, plan);
  EXPECT_TRUE(std::get<SimulateSummary>(r.summary).trajectory.empty());
  ASSERT_EQ(modes.size(), 5u);
  for (int m : modes) EXPECT_EQ(m, 1);
  EXPECT_INVALID_ARGUMENT(RunSimulation(kSoft, Pd(1.5, 0.05), kTilt, plan), "surface",
                          "the plan is for rigid ground but surface is soft");
}

}  // namespace
}  // namespace wip

#include "wip/equilibria.h"

#include <cmath>

#include "wip/classify.h"
#include "wip/dynamics.h"
#include "wip/folds.h"
#include "wip/soft_equilibria.h"

#include "test_utilities/golden.h"
#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"

namespace wip {
namespace {

using testing::Pd;

using testing::GoldenSmooth;
using testing::kRootTol;
using testing::PresetOfReference;

const Params kParams(reference::kZeta, reference::kRho);


EquilibriumType TypeOfReference(const std::string& s) {
  if (s == "saddle") return EquilibriumType::kSaddle;
  if (s == "center") return EquilibriumType::kCenter;
  if (s == "stable focus") return EquilibriumType::kStableFocus;
  if (s == "stable node") return EquilibriumType::kStableNode;
  if (s == "unstable focus") return EquilibriumType::kUnstableFocus;
  if (s == "unstable node") return EquilibriumType::kUnstableNode;
  return EquilibriumType::kNonHyperbolic;
}

// Every case of golden_smooth.json horizontal_PD and inclined_PD: count, roots, types for k2 = 0
// and k2 = 0.05, eigenvalues, energy levels and wheel accelerations.
void CheckCases(const nlohmann::json& cases, double eps) {
  for (const auto& c : cases) {
    const Preset preset = PresetOfReference(c["model"]);
    const double k1 = c["k1"];
    const Model m(kParams, preset, Incline{eps});
    for (double k2 : {0.0, 0.05}) {
      const std::string key = k2 == 0.0 ? "k2=0" : "k2=0.05";
      const EquilibriaSummary s = FindEquilibria(m, Pd(k1, k2));
      SCOPED_TRACE(::testing::Message() << c["model"] << " k1 " << k1 << " eps " << eps << " "
                                        << key);
      ASSERT_EQ(static_cast<int>(s.equilibria.size()), c["n_equilibria"].get<int>());
      EXPECT_TRUE(s.certified);
      for (size_t i = 0; i < s.equilibria.size(); ++i) {
        const auto& ref = c["equilibria"][i];
        const Equilibrium& e = s.equilibria[i];
        EXPECT_NEAR(e.alpha, ref["alpha"].get<double>(), kRootTol);
        EXPECT_NEAR(e.energy, ref["V"].get<double>(), 1e-10);
        EXPECT_NEAR(e.beta_ddot, ref["betaddot"].get<double>(), 1e-9);
        EXPECT_NEAR(e.stationary_slope, ref["dG"].get<double>(), 1e-9);
        EXPECT_EQ(e.type, TypeOfReference(ref[key]["classification"]));
        const auto& ev = ref[key]["eigenvalues"];
        ASSERT_EQ(e.eigenvalues.size(), ev.size());
        for (size_t j = 0; j < ev.size(); ++j) {
          // Reference order differs between cases; match each reference eigenvalue to the
          // nearest computed one.
          const std::complex<double> want(ev[j][0].get<double>(), ev[j][1].get<double>());
          double best = 1e300;
          for (const auto& got : e.eigenvalues) best = std::min(best, std::abs(got - want));
          EXPECT_LT(best, 1e-9) << want;
        }
        EXPECT_FALSE(e.tangent);
      }
    }
  }
}

TEST(FindEquilibria, FlatGroundMatchesReferenceForAllPresets) {
  for (const char* m : {"P", "A", "B"}) CheckCases(GoldenSmooth()["horizontal_PD"][m]["cases"], 0.0);
}

TEST(FindEquilibria, InclineMatchesReferenceForAllPresets) {
  for (const char* m : {"P", "A", "B"}) {
    const auto& block = GoldenSmooth()["inclined_PD"][m];
    CheckCases(block["cases"], block["eps"].get<double>());
  }
}

TEST(FindEquilibria, UncontrolledUprightIsASaddleWithEigenvaluesPlusMinusSqrt6) {
  const Model m(kParams, Preset::kPaper);
  const EquilibriaSummary s = FindEquilibria(m, Pd(0.0, 0.0), {-1.0, 1.0});
  ASSERT_EQ(s.equilibria.size(), 1u);
  EXPECT_EQ(s.equilibria[0].type, EquilibriumType::kSaddle);
  EXPECT_NEAR(s.equilibria[0].eigenvalues[0].real(), reference::kUncontrolledSaddleEigenvalue, 1e-12);
  EXPECT_NEAR(s.equilibria[0].eigenvalues[1].real(), -reference::kUncontrolledSaddleEigenvalue, 1e-12);
}

TEST(K1Threshold, MatchesTheClosedFormForAllPresets) {
  for (const char* name : {"P", "A", "B"}) {
    const Model m(kParams, PresetOfReference(name));
    EXPECT_NEAR(K1Threshold(m), GoldenSmooth()["horizontal_PD"][name]["k1_threshold"].get<double>(),
                1e-14);
  }
}

TEST(K1Threshold, EquilibriumCountChangesFromOneToThreeExactlyThere) {
  for (Preset p : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    const Model m(kParams, p);
    const double k = K1Threshold(m);
    EXPECT_EQ(FindEquilibria(m, Pd(k * (1 - 1e-6), 0.0)).equilibria.size(), 1u) << ToString(p);
    EXPECT_EQ(FindEquilibria(m, Pd(k * (1 + 1e-6), 0.0)).equilibria.size(), 3u) << ToString(p);
  }
}

TEST(K1Threshold, CountsOnTheReferenceGrid) {
  // golden_smooth.json horizontal_PD.<model>.equilibrium_counts_vs_k1
  for (const char* name : {"P", "A", "B"}) {
    const Model m(kParams, PresetOfReference(name));
    for (const auto& row : GoldenSmooth()["horizontal_PD"][name]["equilibrium_counts_vs_k1"]) {
      EXPECT_EQ(static_cast<int>(FindEquilibria(m, Pd(row[0], 0.0)).equilibria.size()),
                row[1].get<int>())
          << name << " k1 = " << row[0];
    }
  }
}

TEST(Fold, InclineSaddleNodeInK1MatchesReference) {
  for (const char* name : {"P", "B"}) {
    const auto& ref = GoldenSmooth()["inclined_PD"][name]["k1_saddle_node"];
    const Model m(kParams, PresetOfReference(name), Incline{0.2});
    const std::vector<Fold> folds = FindFolds(m, Pd(1.0, 0.0).gains, Parameter::kK1, 0.5, 3.0);
    ASSERT_EQ(folds.size(), 1u) << name;
    EXPECT_NEAR(folds[0].parameter, ref["k1"].get<double>(), 1e-10) << name;
    EXPECT_NEAR(folds[0].alpha, ref["alpha"].get<double>(), 1e-8) << name;
  }
}

TEST(Fold, EquilibriumCountChangesExactlyAtTheInclineFold) {
  const double k_fold = GoldenSmooth()["inclined_PD"]["P"]["k1_saddle_node"]["k1"];
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  EXPECT_EQ(FindEquilibria(m, Pd(k_fold - 1e-7, 0.0)).equilibria.size(), 1u);
  EXPECT_EQ(FindEquilibria(m, Pd(k_fold + 1e-7, 0.0)).equilibria.size(), 3u);
}

TEST(Fold, TangentRootAtTheFoldIsFoundAndFlagged) {
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  const Fold f = SolveFold(m, Pd(1.2, 0.0).gains, Parameter::kK1, 1.2, 0.4);
  ASSERT_TRUE(f.converged) << f.message;
  const EquilibriaSummary s = FindEquilibria(m, Pd(f.parameter, 0.0));
  ASSERT_EQ(s.equilibria.size(), 2u);
  const Equilibrium& t = s.equilibria[1];
  EXPECT_TRUE(t.tangent);
  EXPECT_FALSE(s.certified);  // the double root's cell is undecided, not proved (issue 11)
  EXPECT_EQ(t.type, EquilibriumType::kNonHyperbolic);
  EXPECT_NEAR(t.alpha, f.alpha, 1e-6);
}

TEST(Fold, LargestInclineForThreeEquilibriaInPhysicalL) {
  // golden_smooth.json eps_table_k1_1p5.B.eps_max and alpha_at_saddle_node
  const auto& ref = GoldenSmooth()["eps_table_k1_1p5"]["B"];
  const Model m(kParams, Preset::kPhysicalL);
  const std::vector<Fold> folds = FindFolds(m, Pd(1.5, 0.0).gains, Parameter::kEps, 0.0, 0.5);
  ASSERT_EQ(folds.size(), 1u);
  EXPECT_NEAR(folds[0].parameter, ref["eps_max"].get<double>(), 1e-10);
  EXPECT_NEAR(folds[0].alpha, ref["alpha_at_saddle_node"].get<double>(), 1e-7);
}

TEST(Fold, PaperPresetHasNoSaddleNodeInEpsUpToHalfPi) {
  // ERRATA row 36: the saddle-center-saddle triple persists; counts change only where the right
  // saddle leaves (-pi, pi), which is not a fold.
  const Model m(kParams, Preset::kPaper);
  EXPECT_TRUE(FindFolds(m, Pd(1.5, 0.0).gains, Parameter::kEps, 0.0, 1.5).empty());
}

// The functions equilibria, folds and the soft branches call are the ones `wip derive` proves
// (symbolic_test StationaryFunctionAndItsTwoDerivativesAreProvedOnEveryStraightGround): their
// results are those templates' values, bit for bit.
TEST(ProvedFunctions, EquilibriaSlopesAreTheProvedStationaryTaylorBitForBit) {
  for (Preset preset : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    const Model m(kParams, preset, Incline{0.2});
    const Controller c = Pd(2.0, 0.3);
    const Flow flow = Flow::Of(m, c);
    const EquilibriaSummary s = FindEquilibria(m, c);
    ASSERT_FALSE(s.equilibria.empty());
    for (const Equilibrium& e : s.equilibria) {
      EXPECT_EQ(e.stationary_slope, StationaryTaylor(flow, e.alpha).first) << ToString(preset);
      EXPECT_LT(std::fabs(StationaryFunction(flow, e.alpha)), 1e-13) << ToString(preset);
    }
  }
}

TEST(ProvedFunctions, AFoldIsADoubleZeroOfTheProvedStationaryFunction) {
  const Model m(kParams, Preset::kPhysicalL);
  const std::vector<Fold> folds = FindFolds(m, Pd(1.5, 0.0).gains, Parameter::kEps, 0.0, 0.5);
  ASSERT_EQ(folds.size(), 1u);
  const SecondOrder<double> g = StationaryTaylor(
      FlowOf<double>(Preset::kPhysicalL, kParams.zeta(), kParams.rho(), folds[0].parameter, 0.0,
                     1.5, 0.0, 0.0),
      folds[0].alpha);
  EXPECT_LT(std::fabs(g.value), 1e-12);
  EXPECT_LT(std::fabs(g.first), 1e-12);
  EXPECT_GT(std::fabs(g.second), 1e-3);  // a fold, not a cusp
}

TEST(ProvedFunctions, SoftBranchEquilibriaAreZerosOfTheProvedStationaryFunctionWithPhi) {
  const Model soft(kParams, Preset::kPaper, Soft{0.5});
  const Controller c = Pd(1.5, 0.2);
  const Flow flow = Flow::Of(soft.WithSurface(Flat{}), c);
  for (int branch : {1, -1}) {
    const double phi = -0.5 * branch;
    const auto eqs = BranchEquilibria(soft, c, branch);
    ASSERT_FALSE(eqs.empty());
    for (const BranchEquilibrium& b : eqs) {
      EXPECT_EQ(b.equilibrium.stationary_slope, StationaryTaylor(flow, b.equilibrium.alpha, phi).first);
      EXPECT_LT(std::fabs(StationaryFunction(flow, b.equilibrium.alpha, phi)), 1e-13);
    }
  }
}

TEST(ProvedFunctions, BlockedWheelEquilibriaAreZerosOfTheProvedBlockedWheelFunction) {
  // With h0 != 0 as well: the rest torque h0 + k1 alpha is the proved function's, and the friction
  // the wheel needs is |c_b h| there.
  for (double h0 : {0.0, 0.05}) {
    const Model soft(kParams, Preset::kPhysical, Soft{0.5});
    Controller c = Pd(1.2, 0.2);
    c.gains.h0 = h0;
    const Flow flow = Flow::Of(soft, c);
    const auto blocked = BlockedWheelEquilibria(soft, c);
    ASSERT_FALSE(blocked.empty());
    for (const BlockedEquilibrium& b : blocked) {
      EXPECT_LT(std::fabs(BlockedWheelFunction(flow, b.alpha)), 1e-15) << h0;
      EXPECT_EQ(b.required_friction, std::fabs(flow.c_b * (h0 + 1.2 * b.alpha))) << h0;
      const SecondOrder<double> g = BlockedWheelTaylor(flow, b.alpha);
      EXPECT_DOUBLE_EQ(g.first, std::cos(b.alpha) - flow.c_a * 1.2);  // the Jacobian's entry
    }
  }
}

TEST(Fold, AFoldAlongAParameterThatMovesNoEquilibriumIsRefusedByName) {
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  EXPECT_INVALID_ARGUMENT(FindFolds(m, Pd(1.5, 0.2).gains, Parameter::kK2, 0.0, 1.0), "parameter",
                          "k2 moves no equilibrium", "k1, h0, eps, zeta, rho");
  EXPECT_INVALID_ARGUMENT(SolveFold(m, Pd(1.5, 0.2).gains, Parameter::kK3, 0.1, 0.0), "parameter",
                          "k3 moves no equilibrium", "k1, h0, eps, zeta, rho");
}

TEST(Fold, AnEpsFoldFoundAsItsMirrorImageIsReportedInsideTheScannedRange) {
  // physical-l at k1 = 1, just above k1*: the eps folds at +-0.00504 are mirror images
  // (G(-a; -e) = -G(a; e) with h0 = 0); a scan of [0, pi/2) must report the positive one, a double
  // zero of the proved stationary function there.
  const Model m(kParams, Preset::kPhysicalL);
  const std::vector<Fold> folds = FindThresholdFolds(m, Pd(1.0, 0.0).gains).eps;
  ASSERT_FALSE(folds.empty());
  for (const Fold& f : folds) {
    EXPECT_GE(f.parameter, 0.0);
    EXPECT_LT(f.parameter, M_PI / 2);
    const SecondOrder<double> g = StationaryTaylor(
        FlowOf<double>(Preset::kPhysicalL, kParams.zeta(), kParams.rho(), f.parameter, 0.0, 1.0,
                       0.0, 0.0),
        f.alpha);
    EXPECT_LT(std::fabs(g.value), 1e-12);
    EXPECT_LT(std::fabs(g.first), 1e-12);
  }
}

TEST(Fold, ThresholdFoldsOnFlatGroundHaveNoK1Fold) {
  const Model m(kParams, Preset::kPhysicalL);
  const ThresholdFolds t = FindThresholdFolds(m, Pd(1.5, 0.0).gains);
  EXPECT_TRUE(t.k1.empty());
  ASSERT_FALSE(t.eps.empty());  // the first eps fold is eps_max
  const auto& ref = GoldenSmooth()["eps_table_k1_1p5"]["B"];
  EXPECT_NEAR(t.eps.front().parameter, ref["eps_max"].get<double>(), 1e-10);
}

TEST(FindEquilibria, PidEquilibriumIsUprightWithTheCharacteristicRoots) {
  // golden_smooth.json PID_linearised.P.roots at (k1, k2, k3) = (1.5, 0.2, 0.05)
  const Model m(kParams, Preset::kPaper);
  Controller c = Pd(1.5, 0.2);
  c.gains.k3 = 0.05;
  const EquilibriaSummary s = FindEquilibria(m, c);
  ASSERT_EQ(s.equilibria.size(), 1u);
  EXPECT_EQ(s.equilibria[0].alpha, 0.0);
  EXPECT_NEAR(s.equilibria[0].A, 0.0, 1e-15);
  const auto& roots = GoldenSmooth()["PID_linearised"]["P"]["roots"];
  for (const auto& r : roots) {
    const std::complex<double> want(r[0].get<double>(), r[1].get<double>());
    double best = 1e300;
    for (const auto& got : s.equilibria[0].eigenvalues) best = std::min(best, std::abs(got - want));
    EXPECT_LT(best, 1e-10);
  }
  EXPECT_EQ(s.equilibria[0].type, EquilibriumType::kStableFocus);
}

TEST(FindEquilibria, BadIntervalNamesTheRange) {
  const Model m(kParams, Preset::kPaper);
  EXPECT_INVALID_ARGUMENT(FindEquilibria(m, Pd(1.5, 0), {1.0, -1.0}), "range", "LO < HI");
}

// Issue 12, no silent NaN: an eigenvalue that is not finite gives no stability verdict.
TEST(ClassifyByEigenvalues, ANonFiniteEigenvalueIsUndeterminedNeverStable) {
  const double nan = std::nan("");
  EXPECT_EQ(ClassifyByEigenvalues({{nan, 0.0}, {-1.0, 0.0}}), EquilibriumType::kUndetermined);
  EXPECT_EQ(ClassifyByEigenvalues({{-1.0, INFINITY}, {-1.0, -INFINITY}}), EquilibriumType::kUndetermined);
  EXPECT_EQ(ToString(EquilibriumType::kUndetermined), "undetermined");
  EXPECT_EQ(ClassifyByEigenvalues({{-1.0, 0.0}, {-2.0, 0.0}}), EquilibriumType::kStableNode);
}

}  // namespace
}  // namespace wip

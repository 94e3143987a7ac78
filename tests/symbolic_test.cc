// The symbolic layer: the derivation against ERRATA.md section 2 (typed here from the document, not
// from the code), the library proved against the derivation, and the paper's printed equations
// with the verdicts of ERRATA.md section 1 and SOFT.md section 2.
#include "wip/symbolic.h"

#include <map>
#include <string>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_utilities/matchers.h"
#include "wip/error.h"

namespace wip {
namespace {

using ::testing::HasSubstr;

constexpr Preset kPresets[] = {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL};
constexpr SurfaceKind kSurfaces[] = {SurfaceKind::kFlat, SurfaceKind::kIncline,
                                     SurfaceKind::kSoft, SurfaceKind::kCurve};

// ERRATA.md 2.3, the generic reduced equation with the (sigma, gamma, p, q) of its table.
struct Generic {
  const char* theta;
  const char* gamma;
  const char* p;
  const char* q;
};
Generic GenericOf(Preset preset) {
  switch (preset) {
    case Preset::kPaper: return {"(alpha-eps)", "1", "(1/rho)", "(rho*(1+2/zeta))"};
    case Preset::kPhysical: return {"(alpha+eps)", "(1+zeta)", "1", "(rho*(1+2/zeta))"};
    case Preset::kPhysicalL: return {"(alpha+eps)", "(1+zeta)", "(1/rho)", "(1+2/zeta)"};
  }
  return {};
}
std::string ReducedAlphaDdotOfErrata(const Generic& g) {
  const std::string th = g.theta;
  return "((zeta+2)*sin(alpha) + " + std::string(g.gamma) + "*sin(eps)*cos(" + th +
         ") - zeta/2*alpha_dot^2*sin(2*" + th + ") - 2*(" + g.p + "*cos(" + th + ") + " + g.q +
         ")*h)/(2 + zeta*sin(" + th + ")^2)";
}

TEST(Derivation, ReducedInclineEquationsEqualErrataSection2_3ForEveryPreset) {
  for (Preset preset : kPresets) {
    const Generic g = GenericOf(preset);
    const std::string alpha_ddot = ReducedAlphaDdotOfErrata(g);
    EXPECT_EQ(DerivedDifference(preset, SurfaceKind::kIncline, "alpha_ddot", alpha_ddot), "0")
        << ToString(preset);
    const std::string th = g.theta;
    const std::string beta_ddot = "(-" + std::string(g.gamma) + "*sin(eps) + 2*" + g.p +
                                  "*h - zeta*((" + alpha_ddot + ")*cos(" + th +
                                  ") - alpha_dot^2*sin(" + th + ")))/((zeta+2)*rho)";
    EXPECT_EQ(DerivedDifference(preset, SurfaceKind::kIncline, "beta_ddot", beta_ddot), "0")
        << ToString(preset);
  }
}

TEST(Derivation, HorizontalEquationOfThePhysicalModelIsErrataSection2_3) {
  // "(2+zeta sin^2 a) a'' = (zeta+2) sin a - (zeta/2) a'^2 sin 2a - 2(cos a + rho(1+2/zeta)) h"
  EXPECT_EQ(DerivedDifference(Preset::kPhysical, SurfaceKind::kFlat, "alpha_ddot",
                              "((zeta+2)*sin(alpha) - zeta/2*alpha_dot^2*sin(2*alpha) - "
                              "2*(cos(alpha) + rho*(1+2/zeta))*h)/(2+zeta*sin(alpha)^2)"),
            "0");
}

TEST(Derivation, FullSystemOnACurveIsErrataSection2_2) {
  // Model A (S-convention): M [a'', b''] = [R1, R2], solved by Cramer's rule.
  const std::string th = "(alpha+z)";
  const std::string r1 = "(sin(alpha) + rho*z1*sin" + th + "*beta_dot^2 - 2*rho/zeta*h)";
  const std::string r2 = "(-(1+zeta)*sin(z) + zeta*sin" + th + "*alpha_dot^2 + 2*h)";
  EXPECT_EQ(DerivedDifference(Preset::kPhysical, SurfaceKind::kCurve, "alpha_ddot",
                              "((zeta+2)*" + r1 + " - cos" + th + "*" + r2 + ")/(2+zeta*sin" + th +
                                  "^2)"),
            "0");
  EXPECT_EQ(DerivedDifference(Preset::kPhysical, SurfaceKind::kCurve, "beta_ddot",
                              "(" + r2 + " - zeta*cos" + th + "*" + r1 + ")/(rho*(2+zeta*sin" + th +
                                  "^2))"),
            "0");
  // Model P, ERRATA 2.3 last paragraph: a'' + rho cos(a-z) b'' = sin a - rho z' sin(a-z) b'^2 -
  // (2 rho/zeta) h, zeta cos(a-z) a'' + (zeta+2) rho b'' = -sin z + zeta a'^2 sin(a-z) + (2/rho) h.
  const std::string pt = "(alpha-z)";
  const std::string p1 = "(sin(alpha) - rho*z1*sin" + pt + "*beta_dot^2 - 2*rho/zeta*h)";
  const std::string p2 = "(-sin(z) + zeta*alpha_dot^2*sin" + pt + " + 2/rho*h)";
  EXPECT_EQ(DerivedDifference(Preset::kPaper, SurfaceKind::kCurve, "alpha_ddot",
                              "((zeta+2)*" + p1 + " - cos" + pt + "*" + p2 + ")/(2+zeta*sin" + pt +
                                  "^2)"),
            "0");
}

TEST(Derivation, SoftBranchAddsMinusPhiCosAlphaToTheReducedEquation) {
  // SOFT.md section 1 with phi = -nu sgn: a alpha'' = ... + nu sgn cos(alpha).
  const Generic g = GenericOf(Preset::kPaper);
  std::string flat = ReducedAlphaDdotOfErrata(g);
  const std::string expected = "((zeta+2)*sin(alpha) - zeta/2*alpha_dot^2*sin(2*alpha) - "
                               "2*(1/rho*cos(alpha) + rho*(1+2/zeta))*h + nu*sgn*cos(alpha))/"
                               "(2+zeta*sin(alpha)^2)";
  EXPECT_EQ(DerivedDifference(Preset::kPaper, SurfaceKind::kSoft, "alpha_ddot", expected), "0");
}

TEST(Derivation, ADifferentEquationIsNotReportedEqual) {
  // The check can fail: the paper preset's incline equation is not the physical one.
  EXPECT_NE(DerivedDifference(Preset::kPaper, SurfaceKind::kIncline, "alpha_ddot",
                              ReducedAlphaDdotOfErrata(GenericOf(Preset::kPhysical))),
            "0");
}

TEST(Derivation, ConservationLawOfErrataSection2_4HasItsStatedRateForEveryPreset) {
  // E = (1 + (zeta/2) sin^2 th) a'^2 + V, V = (zeta+2) cos a - gamma sin eps sin th
  //     + k1 (2p (a sin th + cos th) + q a^2) + 2 h0 (p sin th + q a); dE/dtau = -2 k2 f a'^2.
  for (Preset preset : kPresets) {
    const Generic g = GenericOf(preset);
    const std::string th = g.theta, p = g.p, q = g.q;
    const std::string law = "(1 + zeta/2*sin(" + th + ")^2)*alpha_dot^2 + (zeta+2)*cos(alpha) - " +
                            g.gamma + "*sin(eps)*sin(" + th + ") + k1*(2*" + p + "*(alpha*sin(" +
                            th + ") + cos(" + th + ")) + " + q + "*alpha^2) + 2*h0*(" + p +
                            "*sin(" + th + ") + " + q + "*alpha)";
    const std::string rate = "-2*k2*(" + p + "*cos(" + th + ") + " + q + ")*alpha_dot^2";
    EXPECT_EQ(ConservationLawDifference(preset, SurfaceKind::kIncline, law, rate), "0")
        << ToString(preset);
    // With the wrong sign of the slope term the law is not conserved.
    std::string wrong = law;
    wrong.replace(wrong.find(" - " + std::string(g.gamma)), 3, " + ");
    EXPECT_NE(ConservationLawDifference(preset, SurfaceKind::kIncline, wrong, rate), "0");
  }
  // Model A spelled out (ERRATA 2.4, third bullet).
  EXPECT_EQ(ConservationLawDifference(
                Preset::kPhysical, SurfaceKind::kIncline,
                "(1+zeta/2*sin(alpha+eps)^2)*alpha_dot^2 + (zeta+2)*cos(alpha) - (1+zeta)*sin(eps)*"
                "sin(alpha+eps) + k1*(2*(alpha*sin(alpha+eps) + cos(alpha+eps)) + rho*(1+2/zeta)*"
                "alpha^2) + 2*h0*(sin(alpha+eps) + rho*(1+2/zeta)*alpha)",
                "-2*k2*(cos(alpha+eps) + rho*(1+2/zeta))*alpha_dot^2"),
            "0");
}

// SOFT.md section 1's torque coefficients (c_a, c_b) of each preset.
std::pair<std::string, std::string> SoftCoefficientsOf(Preset preset) {
  switch (preset) {
    case Preset::kPaper: return {"(2*rho/zeta)", "(2/rho)"};
    case Preset::kPhysical: return {"(2*rho/zeta)", "2"};
    case Preset::kPhysicalL: return {"(2/zeta)", "(2/rho)"};
  }
  return {};
}

TEST(Derivation, HoldingFrictionIsSoftSection1AndAFlippedSignIsNot) {
  // SOFT.md section 1: f = zeta sin a (a'^2 - cos a) + h (c_b + zeta c_a cos a), and unexpanded
  // f = zeta a'^2 sin a + c_b h - zeta cos a g_a, g_a = sin a - c_a h.
  for (Preset preset : kPresets) {
    const auto [ca, cb] = SoftCoefficientsOf(preset);
    for (SurfaceKind surface : {SurfaceKind::kFlat, SurfaceKind::kSoft}) {
      EXPECT_EQ(HoldingFrictionDifference(preset, surface,
                                          "zeta*sin(alpha)*(alpha_dot^2 - cos(alpha)) + h*(" + cb +
                                              " + zeta*" + ca + "*cos(alpha))"),
                "0")
          << ToString(preset) << " " << ToString(surface);
      const std::string g_a = "(sin(alpha) - " + ca + "*h)";
      EXPECT_EQ(HoldingFrictionDifference(preset, surface, "zeta*alpha_dot^2*sin(alpha) + " + cb +
                                                               "*h - zeta*cos(alpha)*" + g_a),
                "0");
      // The proof fails for a wrong friction: the body's reaction with its sign flipped.
      EXPECT_NE(HoldingFrictionDifference(preset, surface, "zeta*alpha_dot^2*sin(alpha) + " + cb +
                                                               "*h + zeta*cos(alpha)*" + g_a),
                "0");
    }
  }
  // StickFriction has no slope term: it is the friction of a path z = 0 only.
  EXPECT_INVALID_ARGUMENT(HoldingFrictionDifference(Preset::kPaper, SurfaceKind::kIncline, "0"),
                          "surface", "allowed flat, soft");
}

TEST(Derivation, FrictionRateIsDfDtauAlongTheStickFlowAndWithoutTheIntegralsRateIsNot) {
  // f' with a'' = g_a = sin a - c_a h, beta' = 0, A' = alpha: h' = k1 a' + k2 g_a + k3 alpha.
  const std::string h = "(h0 + k1*alpha + k2*alpha_dot + k3*A)";
  for (Preset preset : kPresets) {
    const auto [ca, cb] = SoftCoefficientsOf(preset);
    const std::string g_a = "(sin(alpha) - " + ca + "*" + h + ")";
    auto rate = [&](const std::string& h_dot) {
      return "zeta*cos(alpha)*alpha_dot^3 + 2*zeta*sin(alpha)*alpha_dot*" + g_a +
             " - zeta*(cos(alpha)^2 - sin(alpha)^2)*alpha_dot + " + h_dot + "*(" + cb + " + zeta*" +
             ca + "*cos(alpha)) - " + h + "*zeta*" + ca + "*sin(alpha)*alpha_dot";
    };
    EXPECT_EQ(StickFrictionRateDifference(preset, SurfaceKind::kSoft,
                                          rate("(k1*alpha_dot + k2*" + g_a + " + k3*alpha)")),
              "0")
        << ToString(preset);
    // Forgetting A' = alpha (the integral's torque k3 alpha) fails.
    EXPECT_NE(StickFrictionRateDifference(preset, SurfaceKind::kSoft,
                                          rate("(k1*alpha_dot + k2*" + g_a + ")")),
              "0");
  }
}

TEST(Simplifier, TrigonometricIdentitiesSimplifyToZeroAndDistinctFunctionsDoNot) {
  EXPECT_EQ(SimplifiedDifference("sin(2*alpha)", "2*sin(alpha)*cos(alpha)"), "0");
  EXPECT_EQ(SimplifiedDifference("cos(eps-alpha)", "cos(alpha-eps)"), "0");
  EXPECT_EQ(SimplifiedDifference("sin(alpha)^2", "1-cos(alpha)^2"), "0");
  EXPECT_EQ(SimplifiedDifference("sin(3*alpha+eps)",
                                 "sin(3*alpha)*cos(eps)+cos(3*alpha)*sin(eps)"),
            "0");
  EXPECT_EQ(SimplifiedDifference("1/(1+cos(alpha))", "(1-cos(alpha))/sin(alpha)^2"), "0");
  EXPECT_NE(SimplifiedDifference("sin(alpha)", "cos(alpha)"), "0");
  EXPECT_NE(SimplifiedDifference("alpha*sin(alpha)", "sin(alpha)"), "0");
}

// Every right-hand side, law and polynomial of the library, for every preset and ground.
TEST(LibraryProof, EveryRightHandSideLawAndPolynomialIsProvedForEveryPresetAndSurface) {
  for (Preset preset : kPresets) {
    for (SurfaceKind surface : kSurfaces) {
      DeriveOptions o;
      o.preset = preset;
      o.surface = surface;
      o.random_states = 0;
      const Derivation d = Derive(o);
      ASSERT_FALSE(d.checks.empty());
      for (const SymbolicCheck& c : d.checks) {
        EXPECT_TRUE(c.passed) << c.name << ": " << c.difference;
        if (c.states == 0) {
          EXPECT_EQ(c.difference, "0") << c.name;  // an exact proof
        }
      }
    }
  }
}

TEST(LibraryProof, ConservationLawRatesAndMotorPowerAreAmongTheProofs) {
  DeriveOptions o;
  o.surface = SurfaceKind::kIncline;
  o.random_states = 0;
  const Derivation d = Derive(o);
  std::map<std::string, bool> proved;
  for (const SymbolicCheck& c : d.checks) proved[c.name] = c.passed;
  EXPECT_TRUE(proved.at("dE_eps/dtau = 0 uncontrolled (paper incline)"));
  EXPECT_TRUE(proved.at("dcalE_eps/dtau = ConservationLawRate, PD + h0 (paper incline)"));
  EXPECT_TRUE(proved.at("dH/dtau = MotorPower + rho phi beta' (paper incline)"));
  o.surface = SurfaceKind::kSoft;
  proved.clear();
  for (const SymbolicCheck& c : Derive(o).checks) proved[c.name] = c.passed;
  EXPECT_TRUE(proved.at("dcalE_nu (branch sgn)/dtau = ConservationLawRate, PD + h0 (paper soft)"));
}

// The DC motor (motor.h, symbolic/motor.cc): Q_alpha = -mu and Q_beta = +mu, FullRhs with a
// symbolic motor (two rows) equal to the Euler-Lagrange equations with them, the compensation (two
// rows) and the power (two): eight exact proofs on each rigid ground of the physical presets, none
// for the paper's model (no action-reaction pair) or soft ground (refused with a motor).
TEST(LibraryProof, TheMotorsForcesAndPowerAreProvedOnEveryRigidGroundOfThePhysicalPresets) {
  for (Preset preset : kPresets) {
    for (SurfaceKind surface : kSurfaces) {
      DeriveOptions o;
      o.preset = preset;
      o.surface = surface;
      o.random_states = 0;
      int motor = 0;
      for (const SymbolicCheck& c : Derive(o).checks) {
        if (c.name.find("motor") == std::string::npos) continue;
        ++motor;
        EXPECT_TRUE(c.passed) << c.name << ": " << c.difference;
        EXPECT_EQ(c.difference, "0") << c.name;
      }
      const bool carried = preset != Preset::kPaper && surface != SurfaceKind::kSoft;
      EXPECT_EQ(motor, carried ? 8 : 0) << ToString(preset) << " " << ToString(surface);
    }
  }
}

// Whether each exact check of the derivation of `preset` on `surface` passed, by name.
std::map<std::string, bool> ExactChecksOf(Preset preset, SurfaceKind surface) {
  DeriveOptions o;
  o.preset = preset;
  o.surface = surface;
  o.random_states = 0;
  std::map<std::string, bool> proved;
  for (const SymbolicCheck& c : Derive(o).checks) proved[c.name] = c.passed;
  return proved;
}

TEST(LibraryProof, StationaryFunctionAndItsTwoDerivativesAreProvedOnEveryStraightGround) {
  // The G that equilibria, folds, the soft branches and the report call (dynamics.h), and the
  // G', G'' they take from StationaryTaylor: the proof instantiates these very templates.
  for (Preset preset : kPresets) {
    for (SurfaceKind surface :
         {SurfaceKind::kFlat, SurfaceKind::kIncline, SurfaceKind::kSoft}) {
      const std::map<std::string, bool> proved = ExactChecksOf(preset, surface);
      const std::string where = std::string(ToString(preset)) + " " + std::string(ToString(surface));
      EXPECT_TRUE(proved.at("StationaryFunction G = a alpha'' at alpha' = 0 (" + where + ")"));
      EXPECT_TRUE(proved.at("StationaryTaylor G' = dG/dalpha (" + where + ")"));
      EXPECT_TRUE(proved.at("StationaryTaylor G'' = d2G/dalpha2 (" + where + ")"));
    }
  }
}

TEST(LibraryProof, TheBlockedWheelAndItsRestFunctionAreProvedOnEveryGround) {
  // The stick mode's alpha'', the blocked-wheel equilibria's g and its g', g'' (dynamics.h), which
  // soft/ and uneven.cc call: the proof instantiates these very templates, curved paths included.
  for (Preset preset : kPresets) {
    for (SurfaceKind surface : kSurfaces) {
      const std::map<std::string, bool> proved = ExactChecksOf(preset, surface);
      const std::string where = std::string(ToString(preset)) + " " + std::string(ToString(surface));
      EXPECT_TRUE(proved.at("StickAlphaDdot = alpha'' with beta' = beta'' = 0 (" + where + ")"));
      EXPECT_TRUE(proved.at("BlockedWheelFunction g = alpha'' at rest under PD + h0 (" + where + ")"));
      EXPECT_TRUE(proved.at("BlockedWheelTaylor g' = dg/dalpha (" + where + ")"));
      EXPECT_TRUE(proved.at("BlockedWheelTaylor g'' = d2g/dalpha2 (" + where + ")"));
    }
  }
}

TEST(LibraryProof, TheStickSlipLawIsProvedOnFlatAndSoftGround) {
  // dynamics.h StickFriction, StickFrictionRate (the library's code on a dual of expressions) and,
  // on soft ground, the rest rule: the sgn that holds the wheel is f/nu, and each slip branch at
  // rest has s beta'' = (s f - nu)/D.
  for (Preset preset : kPresets) {
    for (SurfaceKind surface : kSurfaces) {
      const std::map<std::string, bool> proved = ExactChecksOf(preset, surface);
      const std::string where = std::string(ToString(preset)) + " " + std::string(ToString(surface));
      const bool flat_path = surface == SurfaceKind::kFlat || surface == SurfaceKind::kSoft;
      const std::string friction = "StickFriction f = -phi holding beta' = beta'' = 0 (" + where + ")";
      ASSERT_EQ(proved.count(friction), flat_path ? 1u : 0u) << friction;
      if (!flat_path) continue;
      EXPECT_TRUE(proved.at(friction));
      EXPECT_TRUE(proved.at("StickFrictionRate = df/dtau along the stick flow (" + where + ")"));
      if (surface != SurfaceKind::kSoft) continue;
      EXPECT_TRUE(proved.at("rest: the sgn in Sgn(0) that holds the wheel = StickFriction/nu, so "
                            "stick iff |f| <= nu (" + where + ")"));
      for (const char* s : {"+", "-"}) {
        EXPECT_TRUE(proved.at(std::string("SLIP(") + s + "1) at rest: " + s + "beta'' = (" + s +
                              "f - nu)/D, D = rho(2 + zeta sin^2 alpha) > 0: starts on side " + s +
                              " iff " + s + "f > nu (" + where + ")"));
      }
    }
  }
}

TEST(LibraryProof, SymbolicAndNumericRightHandSidesAgreeAt1000RandomStatesPerPreset) {
  for (Preset preset : kPresets) {
    for (SurfaceKind surface : kSurfaces) {
      DeriveOptions o;
      o.preset = preset;
      o.surface = surface;
      o.random_states = 1000;
      o.seed = 2026;
      int numeric = 0;
      for (const SymbolicCheck& c : Derive(o).checks) {
        if (c.states == 0 || c.name.rfind("PID", 0) == 0) continue;
        ++numeric;
        EXPECT_EQ(c.states, 1000) << c.name;
        EXPECT_LE(c.numeric_difference, 1e-13) << c.name;
        EXPECT_TRUE(c.passed) << c.name;
      }
      // FullRhs; the reduced flow off a curve; StickFrictionRate on Jets on flat and soft ground;
      // ModeAtRest on soft ground.
      const std::map<SurfaceKind, int> expected = {{SurfaceKind::kFlat, 3},
                                                   {SurfaceKind::kIncline, 2},
                                                   {SurfaceKind::kSoft, 4},
                                                   {SurfaceKind::kCurve, 1}};
      EXPECT_EQ(numeric, expected.at(surface)) << ToString(preset) << " " << ToString(surface);
    }
  }
}

TEST(LibraryProof, PaperModelIsNotTheSectionTwoLagrangianAndPhysicalModelsAre) {
  for (Preset preset : kPresets) {
    DeriveOptions o;
    o.preset = preset;
    o.random_states = 0;
    const Derivation d = Derive(o);
    ASSERT_EQ(d.properties.size(), 2u);
    for (const SymbolicCheck& p : d.properties) {
      EXPECT_EQ(p.passed, preset != Preset::kPaper) << ToString(preset) << " " << p.name;
    }
  }
}

// ---- the paper, checked -------------------------------------------------------------------------

std::map<std::string, PaperVerdict> Verdicts() {
  std::map<std::string, PaperVerdict> m;
  for (const PaperVerdict& v : CheckPaper()) m[v.name()] = v;
  return m;
}

TEST(PaperCheck, PrintedCalEpsIsATypoOfFactorTwoAndCalENuWithCosineIsNotConserved) {
  const auto v = Verdicts();
  const PaperVerdict& eps = v.at("formulaForConservationLawOnSlantedSurface (calE_eps)");
  EXPECT_EQ(eps.verdict, Verdict::kTypo);  // ERRATA row 32: "typo (factor 2)", as an equation
  EXPECT_THAT(eps.fix, HasSubstr("factor 2"));  // ERRATA row 32: "2 alpha sin" -> "alpha sin"
  const PaperVerdict& nu = v.at("calE_nu");
  EXPECT_EQ(nu.verdict, Verdict::kNotConserved);
  // SOFT D6: dE_nu/dtau = sqrt(2) nu s alpha' sin(alpha + pi/4) off the stated rate.
  EXPECT_EQ(SimplifiedDifference(nu.difference, "nu*sgn*alpha_dot*(sin(alpha)+cos(alpha))"), "0");
}

TEST(PaperCheck, PidCubicWithoutK1AndWithStab1AreFlaggedAndTheirDifferencesNamed) {
  const auto v = Verdicts();
  const PaperVerdict& cubic = v.at("PID characteristic equation");
  EXPECT_EQ(cubic.verdict, Verdict::kWrong);
  // ERRATA row 50: the lambda coefficient loses k1, (k1 s - zeta/2 - 1) against (s - zeta/2 - 1).
  EXPECT_EQ(SimplifiedDifference(cubic.difference, "(k1-1)*(2*rho/zeta+rho+1/rho)*lambda"), "0");
  EXPECT_EQ(v.at("EqPendulumOnWheel1WithStab1").verdict, Verdict::kInconsistent);
  EXPECT_THAT(v.at("EqPendulumOnWheel1WithStab1").fix, HasSubstr("EqPendulumOnWheel1WithStab"));
}

TEST(PaperCheck, EqPendulumOnWheel0AndTheBranchIntegralAreConfirmed) {
  const auto v = Verdicts();
  EXPECT_EQ(v.at("EqPendulumOnWheel0").verdict, Verdict::kAgrees);
  EXPECT_TRUE(v.at("EqPendulumOnWheel0").agrees_with_physics);
  EXPECT_EQ(v.at("A^+- (branch fixed point of the integral)").verdict, Verdict::kAgrees);
}

TEST(PaperCheck, TheoremThreeWheelAccelerationIsTheErrataValue) {
  // ERRATA row 41: beta'' = 0.2614978230 at (alpha_0, 0), zeta = 10, rho = 0.2, eps = 0.2, k1 = 1.5.
  const auto verdicts = Verdicts();
  const PaperVerdict& t = verdicts.at("theoremAboutStabPDOnSlantedLine (beta'' = 0 at (alpha_0, 0))");
  EXPECT_EQ(t.verdict, Verdict::kWrong);
  EXPECT_NEAR(t.numeric_difference, 0.2614978230, 1e-10);
}

// ERRATA.md section 1 and SOFT.md section 2, row by row, in the verdicts of symbolic.h.
TEST(PaperCheck, EveryVerdictReproducesErrataAndSoftRows) {
  const std::map<std::string, Verdict> expected = {
      {"eqForPendulumOnWheelFull (alpha row)", Verdict::kAgrees},        // row 6: correct (v' = -r b' sin z)
      {"eqForPendulumOnWheelFull (beta row)", Verdict::kWrong},          // row 7: wrong
      {"EqPendulum (rho = 0)", Verdict::kWrong},                         // row 8: misleading (zeta -> 0)
      {"EqPendulumOnWheel0", Verdict::kAgrees},                          // row 9: correct
      {"EqPendulumOnWheel1", Verdict::kWrong},                           // row 10: physically wrong
      {"E (pendulum)", Verdict::kAgrees},                                // row 11: correct
      {"E_0", Verdict::kAgrees},                                         // row 12: correct
      {"E_eps", Verdict::kAgrees},                                       // row 13: consistent with row 10
      {"stationary equation on the incline", Verdict::kAgrees},          // row 15: consistent with row 10
      {"alpha_s = arctan(...)", Verdict::kTypo},                         // row 16: sign error
      {"wheel acceleration beta''_s on the incline", Verdict::kWrong},   // row 17: physically wrong
      {"eqForPendulumOnWheelFullWithStab (torque terms)", Verdict::kInconsistent},  // row 19
      {"eqForPendulumOnWheelFullWithStab (alpha row)", Verdict::kTypo},  // row 20: typo
      {"eqForPendulumOnWheelFullWithStab (beta row)", Verdict::kWrong},  // row 21: wrong (row 7)
      {"EqPendulumOnWheel0WithStab", Verdict::kAgrees},                  // row 22: consistent with P
      {"calE_0", Verdict::kTypo},                                        // row 23: unbalanced parenthesis
      {"stationary points on the horizontal", Verdict::kAgrees},         // row 24: correct
      {"conditonForPendulumOnHorizontalSurface (k1 threshold)", Verdict::kAgrees},  // row 25
      {"dcalE_0/dtau", Verdict::kAgrees},                                // row 28: correct
      {"EqPendulumOnWheel1WithStab", Verdict::kAgrees},                  // row 30: consistent with P
      {"EqPendulumOnWheel1WithStab1", Verdict::kInconsistent},           // row 31: inconsistent with row 30
      {"formulaForConservationLawOnSlantedSurface (calE_eps)", Verdict::kTypo},  // row 32
      {"EqForEquilibriumPointsOnSlanetedLine", Verdict::kAgrees},        // row 33: correct for row 30
      {"EqForStabPointsOnSlantedLine", Verdict::kAgrees},                // row 34: correct
      {"f_eps (dcalE_eps/dtau = -2 k2 alpha'^2 f_eps)", Verdict::kAgrees},  // row 39: correct
      {"theoremAboutStabPDOnSlantedLine (beta'' = 0 at (alpha_0, 0))", Verdict::kWrong},  // row 41
      {"wheel acceleration at alpha_0^+- (PD on a slip branch)", Verdict::kAgrees},  // SOFT 2: correct
      {"eqForPendulumOnWheelFullWithStabAndDump (alpha row)", Verdict::kTypo},  // row 43, D1: sign
      {"EqForPendulumWith BlockedWheel", Verdict::kTypo},                // row 42, D2: factor 2
      {"EqForPendulumWith BlockedWheel (stable iff k1 > zeta/rho)", Verdict::kTypo},  // SOFT D3
      {"EqForPendulumWith BlockedWheel (stick iff 2 k1 rho |alpha| <= nu)", Verdict::kWrong},  // D4
      {"third-order equation for A", Verdict::kAgrees},                  // row 44: consistent
      {"branch equation (sgn beta' constant)", Verdict::kAgrees},        // SOFT 2: checks out
      {"calE_nu", Verdict::kNotConserved},                               // SOFT D6: not conserved
      {"EqForStationaryPointsOnSoftLineForPD", Verdict::kAgrees},        // SOFT 2: checks out
      {"A^+- (branch fixed point of the integral)", Verdict::kAgrees},   // row 45: correct
      {"dcalE_0/dtau with the integral term", Verdict::kAgrees},         // row 48: correct
      {"linearised PID equation", Verdict::kWrong},                      // row 49: wrong (k1 lost)
      {"PID characteristic equation", Verdict::kWrong},                  // row 50: wrong (k1 lost)
      {"conditionsForStabilityPID (first: k1 s > zeta/2 + 1)", Verdict::kAgrees},  // row 51: first correct
      {"conditionsForStabilityPID (second: k3 < k2 s)", Verdict::kWrong},  // row 51: second wrong
  };
  const auto v = Verdicts();
  EXPECT_EQ(v.size(), expected.size());
  for (const auto& [label, verdict] : expected) {
    ASSERT_TRUE(v.count(label)) << label;
    EXPECT_EQ(v.at(label).verdict, verdict) << label << ": " << ToString(v.at(label).verdict)
                                             << " (" << v.at(label).fix << ")";
  }
  // Physically wrong but consistent with the paper's own model (ERRATA rows 7, 10, 17, 19, 21).
  for (const char* label : {"eqForPendulumOnWheelFull (beta row)", "EqPendulumOnWheel1",
                            "wheel acceleration beta''_s on the incline",
                            "eqForPendulumOnWheelFullWithStab (torque terms)",
                            "eqForPendulumOnWheelFullWithStab (beta row)"}) {
    EXPECT_TRUE(v.at(label).agrees_with_paper_model) << label;
    EXPECT_FALSE(v.at(label).agrees_with_physics) << label;
  }
}

TEST(PaperCheck, MalformedDataFileNamesTheEntryAndTheProblem) {
  EXPECT_INVALID_ARGUMENT(CheckPaper("[[equation]]\nlabel = 'x'\nkind = 'law'\nprinted = 'alpha +'\n",
                                     "bad.toml"),
                          "equation", "bad.toml:1");
  EXPECT_INVALID_ARGUMENT(CheckPaper("[[equation]]\nlabel = 'x'\nkind = 'guess'\nprinted = '0'\n",
                                     "bad.toml"),
                          "kind", "guess");
  EXPECT_INVALID_ARGUMENT(CheckPaper("[[equation]]\nlabel = 'x'\nkind = 'law'\nprinted = 'q'\n",
                                     "bad.toml"),
                          "equation", "q");
  EXPECT_INVALID_ARGUMENT(CheckPaper("[[equation]]\nlabel = 'x'\nkind = 'law'\ncolour = 'red'\n",
                                     "bad.toml"),
                          "colour", "unknown key");
  EXPECT_INVALID_ARGUMENT(CheckPaper("title = 'empty'\n", "bad.toml"), "equation", "no [[equation]]");
}

TEST(PaperCheck, BadOptionsAreRejectedWithTheField) {
  DeriveOptions o;
  o.random_states = -1;
  EXPECT_INVALID_ARGUMENT(Derive(o), "states", "[0, 1e6]");
  EXPECT_INVALID_ARGUMENT(ParseSurfaceKind("ice"), "surface", "flat, incline, soft, curve");
}

}  // namespace
}  // namespace wip

#include "wip/model.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "test_utilities/matchers.h"
#include "wip/field_mention.h"
#include "wip/model_choice.h"
#include "test_utilities/reference.h"

namespace wip {
namespace {

const Params kPaperParams(reference::kZeta, reference::kRho);

// ERRATA.md section 2.3: (sigma, gamma, p, q) = P (+1, 1, 1/rho, rho(1+2/zeta)),
// A (-1, 1+zeta, 1, rho(1+2/zeta)), B (-1, 1+zeta, 1/rho, 1+2/zeta).
TEST(Coefficients, PaperPresetIsModelP) {
  const Coefficients k = CoefficientsOf(Preset::kPaper, kPaperParams);
  EXPECT_EQ(k.sigma, 1.0);
  EXPECT_EQ(k.gamma, 1.0);
  EXPECT_DOUBLE_EQ(k.p, 1.0 / 0.2);
  EXPECT_DOUBLE_EQ(k.q, 0.2 * (1 + 2.0 / 10));
  EXPECT_DOUBLE_EQ(k.c_a, 2 * 0.2 / 10);  // -2 rho h / zeta in the alpha equation
  EXPECT_DOUBLE_EQ(k.c_b, 2 / 0.2);       // +2 h / rho in the beta equation
}

TEST(Coefficients, PhysicalPresetIsModelA) {
  const Coefficients k = CoefficientsOf(Preset::kPhysical, kPaperParams);
  EXPECT_EQ(k.sigma, -1.0);
  EXPECT_DOUBLE_EQ(k.gamma, 11.0);
  EXPECT_DOUBLE_EQ(k.p, 1.0);
  EXPECT_DOUBLE_EQ(k.q, 0.2 * 1.2);
}

TEST(Coefficients, PhysicalLPresetIsModelB) {
  const Coefficients k = CoefficientsOf(Preset::kPhysicalL, kPaperParams);
  EXPECT_EQ(k.sigma, -1.0);
  EXPECT_DOUBLE_EQ(k.gamma, 11.0);
  EXPECT_DOUBLE_EQ(k.p, 5.0);
  EXPECT_DOUBLE_EQ(k.q, 1.2);
}

TEST(Coefficients, PidSumsMatchReference) {
  // golden_smooth.json PID_linearised.*.s = p + q
  auto s = [](Preset p) {
    const Coefficients k = CoefficientsOf(p, kPaperParams);
    return k.p + k.q;
  };
  EXPECT_NEAR(s(Preset::kPaper), reference::kPaperS, 1e-14);
  EXPECT_NEAR(s(Preset::kPhysical), reference::kPhysicalS, 1e-14);
  EXPECT_NEAR(s(Preset::kPhysicalL), reference::kPhysicalLS, 1e-14);
}

TEST(Coefficients, PhysicalTorquesAreAnActionReactionPair) {
  // Q_alpha = -zeta c_a h, Q_beta = rho c_b h: equal and opposite for A and B (ERRATA row 19),
  // not for the paper's system.
  for (Preset p : {Preset::kPhysical, Preset::kPhysicalL}) {
    const Coefficients k = CoefficientsOf(p, kPaperParams);
    EXPECT_NEAR(10.0 * k.c_a, 0.2 * k.c_b, 1e-15) << ToString(p);
  }
  const Coefficients k = CoefficientsOf(Preset::kPaper, kPaperParams);
  EXPECT_GT(std::fabs(10.0 * k.c_a - 0.2 * k.c_b), 1.0);
}

TEST(Preset, NamesRoundTrip) {
  for (Preset p : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    EXPECT_EQ(ParsePreset(ToString(p)), p);
  }
  EXPECT_INVALID_ARGUMENT(ParsePreset("Paper"), "model", "'Paper' is unknown", "paper, physical");
}

TEST(Model, InclineAngleIsValidated) {
  EXPECT_INVALID_ARGUMENT(Model(kPaperParams, Preset::kPaper, Incline{2.0}), "eps", "eps = 2",
                          "(-1.5708, 1.5708)");
  EXPECT_INVALID_ARGUMENT(Model(kPaperParams, Preset::kPaper, Soft{-0.1}), "nu", "nu = -0.1",
                          "[0, 100]");
}

TEST(Model, CachesSlopeAndResistance) {
  const Model incline(kPaperParams, Preset::kPaper, Incline{0.2});
  EXPECT_EQ(incline.eps(), 0.2);
  EXPECT_TRUE(incline.is_straight());
  const Model soft(kPaperParams, Preset::kPaper, Soft{0.1});
  EXPECT_EQ(soft.nu(), 0.1);
  EXPECT_EQ(soft.eps(), 0.0);
  const Model copy = soft;  // copies keep their own cache
  EXPECT_EQ(copy.nu(), 0.1);
}

TEST(Curve, BumpsSpecParsesAndDifferentiates) {
  const Curve c = ParseCurve("bumps:0.1,0.5");
  EXPECT_NEAR(c.z(1.0), 0.1 * std::sin(0.5), 1e-15);
  const double h = 1e-5;
  EXPECT_NEAR(c.z_prime(1.0), (c.z(1.0 + h) - c.z(1.0 - h)) / (2 * h), 1e-10);
  EXPECT_NEAR(c.z_second(1.0), (c.z_prime(1.0 + h) - c.z_prime(1.0 - h)) / (2 * h), 1e-10);
  EXPECT_EQ(c.description, "bumps:0.1,0.5");
}

TEST(Curve, MalformedSpecNamesTheOption) {
  EXPECT_INVALID_ARGUMENT(ParseCurve("bumps:0.1"), "curve", "bumps:AMP,WAVENUMBER");
  EXPECT_INVALID_ARGUMENT(ParseCurve("sine:1,2"), "curve", "'sine:1,2' is malformed");
  EXPECT_INVALID_ARGUMENT(ParseCurve("bumps:x,2"), "curve", "malformed");
  EXPECT_INVALID_ARGUMENT(ParseCurve("bumps:3,2"), "curve amplitude", "out of range");
}

TEST(ModelChoice, TheGainsNotGivenAreTheAnalysisDefaultsOnItsGround) {
  ModelChoice c;
  c.surface = "soft";
  const ModelAndController soft = Resolve(c, GainCase::kPhasePlane);
  EXPECT_EQ(soft.model.nu(), kDefaultNu);
  EXPECT_EQ(soft.controller.gains, kPaperPidGains);  // soft ground: the paper's PID controller
  c = ModelChoice{};
  c.k2 = 0.3;
  c.surface = "incline";
  c.eps = 0.1;
  const ModelAndController incline = Resolve(c, GainCase::kPid);
  EXPECT_EQ(incline.model.eps(), 0.1);
  EXPECT_EQ(incline.controller.gains, (Gains{kPaperPidGains.k1, 0.3, kPaperPidGains.k3, 0.0}));
}

TEST(ModelChoice, AGroundParameterGivenOnAnotherGroundIsRefusedByName) {
  ModelChoice c;
  c.eps = 0.1;
  EXPECT_INVALID_ARGUMENT(Resolve(c, GainCase::kPid), "eps", "surface = flat does not use it",
                          "allowed only with surface = incline");
  c = ModelChoice{};
  c.surface = "curve";
  EXPECT_INVALID_ARGUMENT(Resolve(c, GainCase::kPid), "curve",
                          "curve is missing: surface = curve needs curve = bumps:AMP,WAVENUMBER");
  c.surface = "moon";
  EXPECT_INVALID_ARGUMENT(Resolve(c, GainCase::kPid), "surface", "'moon' is unknown",
                          "flat, incline, soft, curve");
  c = ModelChoice{};
  c.k1 = NAN;
  EXPECT_INVALID_ARGUMENT(Resolve(c, GainCase::kPid), "k1", "k1");
}

// A robot file in the test's temporary directory (robot_file.h's keys).
std::string RobotFileForTest() {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "wip_model_test_robot.toml";
  std::ofstream(path) << "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\n"
                         "pendulum_length = 0.4\n";
  return path.string();
}

TEST(ModelChoice, ARobotFileSetsZetaAndRhoRefusesThemBesideItAndKeepsItsSiUnits) {
  ModelChoice c;
  c.params_file = RobotFileForTest();
  const ModelAndController r = Resolve(c, GainCase::kPid);
  EXPECT_DOUBLE_EQ(r.model.zeta(), 10.0);  // m/M = 5/0.5
  EXPECT_DOUBLE_EQ(r.model.rho(), 0.2);    // r/l = 0.08/0.4
  ASSERT_TRUE(r.si.has_value());
  EXPECT_EQ(r.si->preset(), Preset::kPhysical);
  c.zeta = 10.0;  // even the file's own value: given beside it
  EXPECT_INVALID_ARGUMENT(Resolve(c, GainCase::kPid), "zeta",
                          "zeta is given but params sets zeta from the robot file",
                          "pendulum_mass = zeta M");
  c.zeta.reset();
  c.rho = 0.3;
  try {
    Resolve(c, GainCase::kPid);
    ADD_FAILURE() << "rho beside a robot file is refused";
  } catch (const invalid_argument& e) {
    EXPECT_EQ(e.field(), "rho");
    // Each face spells the field it names: the CLI's --params.
    EXPECT_EQ(SpelledMessage(e, [](const Mention& m) { return AsFlagText("--" + m.name, m); }),
              "rho is given but --params sets rho from the robot file: allowed one of them (an "
              "identified rho: set the file's wheel_radius = rho l)");
  }
  EXPECT_FALSE(Resolve(ModelChoice{}, GainCase::kPid).si.has_value());
}

TEST(ModelChoice, AnOptionOfAnotherGroundIsRefusedByTheRequestsRule) {
  ModelChoice c;
  const Model flat = Resolve(c, GainCase::kPhasePlane).model;
  c.surface = "soft";
  const Model soft = Resolve(c, GainCase::kPhasePlane).model;
  EXPECT_INVALID_ARGUMENT(RequireEquilibriaOptionsUsed(flat, 1), "branch",
                          "branch is given but surface = flat does not use it: allowed only with "
                          "surface = soft");
  EXPECT_INVALID_ARGUMENT(RequireEquilibriaOptionsUsed(soft, 2), "branch", "branch = 2 is out of range");
  RequireEquilibriaOptionsUsed(soft, -1);
  RequireEquilibriaOptionsUsed(flat, 0);
}

}  // namespace
}  // namespace wip

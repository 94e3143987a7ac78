// The one conversion unit (si.h): a robot whose SI numbers are worked by hand below, for each
// preset's torque scale, and the round trips SI -> dimensionless -> SI.
#include "wip/si.h"

#include "test_utilities/matchers.h"
#include "wip/robot_file.h"

namespace wip {
namespace {

// m = 5 kg, M = 0.5 kg, r = 0.08 m, l = 0.4 m, g = 10 m/s^2: zeta = 10, rho = 0.2,
// T = sqrt(l/g) = sqrt(0.04) = 0.2 s, U = 2 M r g = 2 * 0.5 * 0.08 * 10 = 0.8 N m (paper, physical),
// U = 2 M l g = 2 * 0.5 * 0.4 * 10 = 4 N m (physical-l), M g r = 0.5 * 10 * 0.08 = 0.4 N m.
PhysicalRobot HandRobot() {
  PhysicalRobot robot;
  robot.pendulum_mass = 5.0;
  robot.wheel_mass = 0.5;
  robot.wheel_radius = 0.08;
  robot.pendulum_length = 0.4;
  robot.gravity = 10.0;
  return robot;
}

constexpr double kTol = 1e-12;

TEST(SiUnits, TimeAndTorqueUnitsAreTheHandWorkedOnesForEachPreset) {
  const SiUnits physical(HandRobot(), Preset::kPhysical);
  const SiUnits paper(HandRobot(), Preset::kPaper);
  const SiUnits physical_l(HandRobot(), Preset::kPhysicalL);
  for (const SiUnits* si : {&physical, &paper, &physical_l}) {
    EXPECT_NEAR(si->time_scale(), 0.2, kTol);
  }
  EXPECT_NEAR(physical.torque_unit(), 0.8, kTol);
  EXPECT_NEAR(paper.torque_unit(), 0.8, kTol);
  EXPECT_NEAR(physical_l.torque_unit(), 4.0, kTol);
  EXPECT_TRUE(physical.physical());
  EXPECT_TRUE(physical_l.physical());
  EXPECT_FALSE(paper.physical());  // no action-reaction torque (ERRATA.md 0.1)
}

TEST(SiUnits, GainsAreUk1UTk2AndUk3OverT) {
  // k1 = 1.5, k2 = 0.05, k3 = 0.2, h0 = 0.1 under U = 0.8 N m, T = 0.2 s:
  // Kp = 0.8 * 1.5 = 1.2 N m/rad, Kd = 0.8 * 0.2 * 0.05 = 0.008 N m s/rad,
  // Ki = 0.8 * 0.2 / 0.2 = 0.8 N m/(rad s), mu0 = 0.8 * 0.1 = 0.08 N m.
  const SiUnits si(HandRobot(), Preset::kPhysical);
  const SiGains g = si.ToSi(Gains{1.5, 0.05, 0.2, 0.1});
  EXPECT_NEAR(g.kp, 1.2, kTol);
  EXPECT_NEAR(g.kd, 0.008, kTol);
  EXPECT_NEAR(g.ki, 0.8, kTol);
  EXPECT_NEAR(g.mu0, 0.08, kTol);
}

TEST(SiUnits, PhysicalLWithGainsTimesRhoGivesTheSameSiGainsAsPhysical) {
  // ERRATA.md section 0: B with gains k equals A with gains k/rho; here k_B = rho k_A with
  // rho = 0.2, so under U = 4 N m: Kp = 4 * 0.3 = 1.2, Kd = 4 * 0.2 * 0.01 = 0.008,
  // Ki = 4 * 0.04 / 0.2 = 0.8: the same motor.
  const SiUnits si(HandRobot(), Preset::kPhysicalL);
  const SiGains g = si.ToSi(Gains{0.3, 0.01, 0.04, 0.02});
  EXPECT_NEAR(g.kp, 1.2, kTol);
  EXPECT_NEAR(g.kd, 0.008, kTol);
  EXPECT_NEAR(g.ki, 0.8, kTol);
  EXPECT_NEAR(g.mu0, 0.08, kTol);
}

TEST(SiUnits, TimesWheelSpeedsTorquesAndRollingResistanceAreTheHandWorkedOnes) {
  const SiUnits si(HandRobot(), Preset::kPhysical);
  EXPECT_NEAR(si.Seconds(10.0), 2.0, kTol);            // t = T tau = 0.2 * 10
  EXPECT_NEAR(si.RatePerSecond(3.0), 15.0, kTol);      // d beta/dt = beta'/T = 3 / 0.2 rad/s
  EXPECT_NEAR(si.GroundSpeed(3.0), 1.2, kTol);         // r d beta/dt = 0.08 * 15 m/s
  EXPECT_NEAR(si.Torque(0.5), 0.4, kTol);              // mu = U h = 0.8 * 0.5 N m
  EXPECT_NEAR(si.RollingResistance(0.1), 0.04, kTol);  // nu M g r = 0.1 * 0.4 N m
  const SiUnits si_l(HandRobot(), Preset::kPhysicalL);
  EXPECT_NEAR(si_l.Torque(0.5), 2.0, kTol);            // mu = 2 M l g h = 4 * 0.5 N m
  EXPECT_NEAR(si_l.RollingResistance(0.1), 0.04, kTol);  // the ground's unit is M g r for any preset
  EXPECT_NEAR(si.Nu(0.04), 0.1, kTol);                 // and back: 0.04 N m / 0.4 N m
  EXPECT_NEAR(si_l.Nu(2.0), 5.0, kTol);
}

TEST(SiUnits, TheRobotsLimitsAgreeWithTheConversionBothWays) {
  PhysicalRobot robot = HandRobot();
  robot.torque_limit = 1.6;        // N m: h = 1.6 / 0.8 = 2 (physical), 1.6 / 4 = 0.4 (physical-l)
  robot.wheel_speed_limit = 40.0;  // rad/s: beta' = 40 * 0.2 = 8
  const SiUnits si(robot, Preset::kPhysical);
  EXPECT_NEAR(*robot.DimensionlessTorqueLimit(TorqueScale::kWheelRadius), 2.0, kTol);
  EXPECT_NEAR(*robot.DimensionlessTorqueLimit(TorqueScale::kPendulumLength), 0.4, kTol);
  EXPECT_NEAR(*robot.DimensionlessWheelSpeedLimit(), 8.0, kTol);
  EXPECT_NEAR(si.Torque(*robot.DimensionlessTorqueLimit(TorqueScale::kWheelRadius)), 1.6, kTol);
  EXPECT_NEAR(si.RatePerSecond(*robot.DimensionlessWheelSpeedLimit()), 40.0, kTol);
}

TEST(SiUnits, SiToDimensionlessToSiIsTheIdentity) {
  for (Preset preset : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    const SiUnits si(HandRobot(), preset);
    const SiGains in{0.37, -0.021, 1.9, 0.05};
    const SiGains out = si.ToSi(si.FromSi(in));
    EXPECT_NEAR(out.kp, in.kp, 1e-15);
    EXPECT_NEAR(out.kd, in.kd, 1e-15);
    EXPECT_NEAR(out.ki, in.ki, 1e-15);
    EXPECT_NEAR(out.mu0, in.mu0, 1e-15);
    const Gains k{1.5, 0.05, 0.2, 0.1};
    const Gains back = si.FromSi(si.ToSi(k));
    EXPECT_NEAR(back.k1, k.k1, 1e-14);
    EXPECT_NEAR(back.k2, k.k2, 1e-14);
    EXPECT_NEAR(back.k3, k.k3, 1e-14);
    EXPECT_NEAR(back.h0, k.h0, 1e-14);
    EXPECT_NEAR(si.Tau(si.Seconds(7.25)), 7.25, 1e-14);
    EXPECT_NEAR(si.RatePerTau(si.RatePerSecond(3.5)), 3.5, 1e-14);
    EXPECT_NEAR(si.DimensionlessTorque(si.Torque(0.3)), 0.3, 1e-14);
  }
}

TEST(SiUnits, AnInvalidRobotIsRefusedByField) {
  PhysicalRobot robot = HandRobot();
  robot.wheel_radius = -1.0;
  EXPECT_INVALID_ARGUMENT((void)SiUnits(robot, Preset::kPhysical), "wheel_radius", "wheel_radius = -1");
}

TEST(RobotFile, AControllerSectionGivesTheGainsInSi) {
  const RobotFile file = ParseRobotFile(
      "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\npendulum_length = 0.4\n"
      "gravity = 10\n[controller]\nkp = 1.2\nkd = 0.008\nki = 0.8\n", "robot.toml");
  ASSERT_TRUE(file.controller.kp && file.controller.kd && file.controller.ki);
  EXPECT_EQ(*file.controller.kp, 1.2);
  EXPECT_EQ(*file.controller.kd, 0.008);
  EXPECT_EQ(*file.controller.ki, 0.8);
  EXPECT_EQ(file.robot.wheel_radius, 0.08);
}

TEST(RobotFile, AnUnknownControllerKeyIsRefusedWithItsLine) {
  EXPECT_INVALID_ARGUMENT(
      ParseRobotFile("[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\n"
                     "pendulum_length = 0.4\n[controller]\nkq = 1\n", "robot.toml"),
      "params", "robot.toml:7:", "controller.kq", "allowed kp, kd, ki");
}

TEST(RobotFile, AControllerSectionGivesTheDigitalControllerInSeconds) {
  const RobotFile file = ParseRobotFile(
      "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\npendulum_length = 0.4\n"
      "gravity = 10\n[controller]\nsample_period_s = 0.01\ndelay_fraction = 0.5\n"
      "derivative = \"difference\"\nderivative_filter_s = 0.004\nanti_windup = \"clamp\"\n",
      "robot.toml");
  const SiController& c = file.controller;
  EXPECT_EQ(c.sample_period_s, 0.01);
  EXPECT_FALSE(c.delay_s);
  EXPECT_EQ(c.delay_fraction, 0.5);
  EXPECT_EQ(c.derivative, DerivativeSource::kDifference);
  EXPECT_EQ(c.derivative_filter_s, 0.004);
  EXPECT_EQ(c.anti_windup, AntiWindup::kClamp);
  EXPECT_FALSE(c.kp);
  // The round trip through the one conversion: T = 0.2 s, 10 ms = 0.05 tau and back.
  const SiUnits si(file.robot, Preset::kPhysical);
  EXPECT_NEAR(si.Tau(*c.sample_period_s), 0.05, 1e-15);
  EXPECT_NEAR(si.Seconds(si.Tau(*c.sample_period_s)), 0.01, 1e-15);
  EXPECT_NEAR(si.Seconds(si.Tau(*c.derivative_filter_s)), 0.004, 1e-15);
}

TEST(RobotFile, BothDelaysAreRefusedNamingTheLaterKey) {
  EXPECT_INVALID_ARGUMENT(
      ParseRobotFile("[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\n"
                     "pendulum_length = 0.4\n[controller]\ndelay_s = 0.01\ndelay_fraction = 1\n",
                     "robot.toml"),
      "params", "robot.toml:8:", "controller.delay_fraction = 1", "controller.delay_s = 0.01",
      "one of them");
}

}  // namespace
}  // namespace wip

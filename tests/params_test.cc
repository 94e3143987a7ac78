#include "wip/params.h"

#include <cmath>
#include <limits>

#include "test_utilities/matchers.h"

namespace wip {
namespace {

TEST(Params, AcceptsPositiveValues) {
  const Params p(10.0, 0.2);
  EXPECT_EQ(p.zeta(), 10.0);
  EXPECT_EQ(p.rho(), 0.2);
}

TEST(Params, RejectsNonPositiveZetaWithFieldValueAndRange) {
  // Issue 12: the documented domain (limits.h) is [1e-6, 1e6], no longer (0, inf).
  EXPECT_INVALID_ARGUMENT(Params(-1.0, 0.2), "zeta", "zeta = -1", "[0.001, 1000]");
  EXPECT_INVALID_ARGUMENT(Params(0.0, 0.2), "zeta", "zeta = 0", "[0.001, 1000]");
  EXPECT_INVALID_ARGUMENT(Params(1e308, 0.2), "zeta", "zeta = 1e+308", "[0.001, 1000]");
  EXPECT_INVALID_ARGUMENT(Params(10.0, 1e-320), "rho", "[0.001, 1000]");
}

TEST(Params, RejectsNonFiniteRho) {
  EXPECT_INVALID_ARGUMENT(Params(10.0, std::nan("")), "rho", "rho", "not a finite number");
  EXPECT_INVALID_ARGUMENT(Params(10.0, std::numeric_limits<double>::infinity()), "rho", "rho");
}

TEST(PhysicalRobot, RatiosAreZetaAndRho) {
  PhysicalRobot robot;
  robot.pendulum_mass = 2.0;
  robot.wheel_mass = 0.2;
  robot.wheel_radius = 0.05;
  robot.pendulum_length = 0.25;
  const Params p = robot.ToParams();
  EXPECT_DOUBLE_EQ(p.zeta(), 10.0);
  EXPECT_DOUBLE_EQ(p.rho(), 0.2);
}

TEST(PhysicalRobot, TimeAndTorqueScalesFollowTheNondimensionalisation) {
  PhysicalRobot robot;
  robot.pendulum_mass = 2.0;
  robot.wheel_mass = 0.2;
  robot.wheel_radius = 0.05;
  robot.pendulum_length = 0.25;
  robot.gravity = 9.81;
  robot.torque_limit = 0.5;        // N m
  robot.wheel_speed_limit = 40.0;  // rad/s
  EXPECT_DOUBLE_EQ(robot.TimeScale(), std::sqrt(0.25 / 9.81));  // tau = sqrt(g/l) t
  EXPECT_DOUBLE_EQ(robot.TorqueUnit(TorqueScale::kWheelRadius), 2 * 0.2 * 0.05 * 9.81);
  EXPECT_DOUBLE_EQ(robot.TorqueUnit(TorqueScale::kPendulumLength), 2 * 0.2 * 0.25 * 9.81);
  EXPECT_DOUBLE_EQ(*robot.DimensionlessTorqueLimit(TorqueScale::kWheelRadius),
                   0.5 / (2 * 0.2 * 0.05 * 9.81));
  EXPECT_DOUBLE_EQ(*robot.DimensionlessWheelSpeedLimit(), 40.0 * std::sqrt(0.25 / 9.81));
}

TEST(PhysicalRobot, RoundTripThroughParamsIsExact) {
  const Params p(10.0, 0.2);
  const PhysicalRobot robot = RobotFromParams(p, 0.25, 0.2);
  const Params back = robot.ToParams();
  EXPECT_NEAR(back.zeta(), p.zeta(), 1e-15);
  EXPECT_NEAR(back.rho(), p.rho(), 1e-15);
}

TEST(PhysicalRobot, ValidationNamesTheField) {
  PhysicalRobot robot;
  robot.pendulum_mass = 2.0;
  robot.wheel_mass = 0.2;
  robot.wheel_radius = -0.05;
  robot.pendulum_length = 0.25;
  EXPECT_INVALID_ARGUMENT(robot.Validate(), "wheel_radius", "wheel_radius = -0.05", "[1e-06, 1e+06]");
  robot.wheel_radius = 0.05;
  robot.torque_limit = 0.0;
  EXPECT_INVALID_ARGUMENT(robot.Validate(), "torque_limit", "torque_limit = 0");
}

}  // namespace
}  // namespace wip

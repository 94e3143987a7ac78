// The DC motor (motor.h): its units against values worked by hand, its torque-speed line at stall
// and at the no-load speed, the clamp at the supply, the back-EMF compensation, the ideal source
// it leaves alone, the energy balance it drives, and the values and analyses it refuses.
#include "wip/motor.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "wip/basin.h"
#include "wip/control.h"
#include "wip/dynamics.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/invariants.h"
#include "wip/linearize.h"
#include "wip/robot_file.h"
#include "wip/si.h"
#include "wip/simulate.h"
#include "wip/simulation.h"

namespace wip {
namespace {

// tests/data/reference/motor_units.py: kt = 0.05 N m/A, R = 2 ohm, ke = 0.05 V s/rad, G = 30,
// V_s = 12 V on si_test.cc's robot (T_s = 0.2 s, U = 0.8 N m physical, 4 N m physical-l).
SiMotor HandMotor() {
  SiMotor m;
  m.torque_constant = 0.05;
  m.resistance = 2.0;
  m.back_emf = 0.05;
  m.gear_ratio = 30.0;
  m.supply_voltage = 12.0;
  return m;
}
PhysicalRobot HandRobot() {
  PhysicalRobot r;
  r.pendulum_mass = 5.0;
  r.wheel_mass = 0.5;
  r.wheel_radius = 0.08;
  r.pendulum_length = 0.4;
  r.gravity = 10.0;
  return r;
}
constexpr double kStallNm = 9.0;          // G kt V_s / R
constexpr double kNoLoadRadPerS = 8.0;    // V_s / (G ke)
constexpr double kSlopeNmsPerRad = 1.125;  // G^2 kt ke / R
constexpr double kTol = 1e-13;

Motor HandMotorIn(Preset preset) {
  const SiUnits si(HandRobot(), preset);
  return MotorOf(HandMotor(), si.torque_unit(), si.time_scale());
}

TEST(MotorUnits, StallTorqueNoLoadSpeedAndSlopeAreTheHandValues) {
  const SiMotor m = HandMotor();
  EXPECT_NEAR(m.StallTorque(), kStallNm, kTol);
  EXPECT_NEAR(m.NoLoadSpeed(), kNoLoadRadPerS, kTol);
  EXPECT_NEAR(m.Damping(), kSlopeNmsPerRad, kTol);
}

TEST(MotorUnits, DimensionlessDampingAndStallTorqueAreTheHandValuesInEachPreset) {
  // motor_units.py: physical c_m = 7.03125, h_s = 11.25; physical-l c_m = 1.40625, h_s = 2.25.
  const Motor a = HandMotorIn(Preset::kPhysical);
  EXPECT_NEAR(a.damping, 7.03125, kTol);
  EXPECT_NEAR(a.stall_torque, 11.25, kTol);
  const Motor b = HandMotorIn(Preset::kPhysicalL);
  EXPECT_NEAR(b.damping, 1.40625, kTol);
  EXPECT_NEAR(b.stall_torque, 2.25, kTol);
  // The no-load speed in tau units is omega_0 T_s = 1.6 in both.
  EXPECT_NEAR(a.NoLoadSpeed(), 1.6, kTol);
  EXPECT_NEAR(b.NoLoadSpeed(), 1.6, kTol);
  ASSERT_TRUE(a.si.has_value());
  EXPECT_EQ(a.si->gear_ratio, 30.0);
}

TEST(MotorTorqueSpeedLine, FullVoltageGivesTheStallTorqueAtRestAndNothingAtTheNoLoadSpeed) {
  for (Preset preset : {Preset::kPhysical, Preset::kPhysicalL}) {
    const SiUnits si(HandRobot(), preset);
    const Motor m = HandMotorIn(preset);
    const double full = 10.0 * m.stall_torque;  // a command beyond the supply: full voltage
    const double at_rest = MotorTorque(full, 0.0, m.damping, m.stall_torque, false);
    EXPECT_NEAR(si.Torque(at_rest), kStallNm, 1e-12);
    const double omega0 = si.RatePerTau(kNoLoadRadPerS);  // 8 rad/s in tau units
    EXPECT_NEAR(MotorTorque(full, omega0, m.damping, m.stall_torque, false), 0.0, 1e-12);
    // Halfway along the line: half the stall torque; reversed voltage mirrors it.
    EXPECT_NEAR(si.Torque(MotorTorque(full, 0.5 * omega0, m.damping, m.stall_torque, false)),
                0.5 * kStallNm, 1e-12);
    EXPECT_NEAR(si.Torque(MotorTorque(-full, -0.5 * omega0, m.damping, m.stall_torque, false)),
                -0.5 * kStallNm, 1e-12);
  }
}

TEST(MotorTorqueSpeedLine, TheVoltageIsClampedAtTheSupply) {
  const Motor m = HandMotorIn(Preset::kPhysical);
  const double w = 0.3;
  EXPECT_EQ(MotorVoltageTorque(2.0 * m.stall_torque, w, m.damping, m.stall_torque, false),
            m.stall_torque);
  EXPECT_EQ(MotorVoltageTorque(-2.0 * m.stall_torque, w, m.damping, m.stall_torque, false),
            -m.stall_torque);
  EXPECT_EQ(MotorVoltageTorque(0.5 * m.stall_torque, w, m.damping, m.stall_torque, false),
            0.5 * m.stall_torque);
  // Uncompensated, the back-EMF takes c_m w off the voltage's torque.
  EXPECT_NEAR(MotorTorque(1.0, w, m.damping, m.stall_torque, false), 1.0 - m.damping * w, kTol);
}

TEST(MotorCompensation, CancelsTheBackEmfBelowSaturationAndNotBeyond) {
  const Motor m = HandMotorIn(Preset::kPhysical);
  for (double w : {-0.4, -0.1, 0.0, 0.2, 0.5}) {
    for (double h : {-3.0, -0.5, 0.0, 1.0, 4.0}) {
      ASSERT_LT(std::fabs(h + m.damping * w), m.stall_torque);
      EXPECT_NEAR(MotorTorque(h, w, m.damping, m.stall_torque, true), h, 1e-14) << h << " " << w;
    }
  }
  // Beyond the supply the compensation saturates: the line h_s - c_m w again.
  const double w = 1.0;
  EXPECT_NEAR(MotorTorque(m.stall_torque, w, m.damping, m.stall_torque, true),
              m.stall_torque - m.damping * w, kTol);
}

// The full right-hand side applies the motor at the relative speed beta' - alpha'.
TEST(MotorFlow, FullRhsUsesTheMotorTorqueAtTheRelativeSpeed) {
  const Model model(Params(10.0, 0.2), Preset::kPhysical);
  Controller ideal = ControllerWith(Gains{3.0, 0.5, 0.0, 0.1});
  Controller motor = ideal;
  motor.motor = HandMotorIn(Preset::kPhysical);
  const double y[kFullDim] = {0.1, -0.2, 0.3, 0.4, 0.0};
  const double h_c = Torque(ideal, y[kAlpha], y[kAlphaDot], y[kIntegral]);
  const double h = MotorTorque(h_c, y[kBetaDot] - y[kAlphaDot], motor.motor->damping,
                               motor.motor->stall_torque, false);
  // The ideal flow with the delivered torque as its constant torque gives the same accelerations.
  Controller equivalent = ControllerWith(Gains{0.0, 0.0, 0.0, h});
  double a[kFullDim], b[kFullDim];
  FullRhs(model, motor, y, a);
  FullRhs(model, equivalent, y, b);
  for (int i = 0; i < kFullDim; ++i) EXPECT_NEAR(a[i], b[i], 1e-14) << i;
  EXPECT_TRUE(Flow::Of(model, motor).motorised);
  EXPECT_FALSE(Flow::Of(model, ideal).motorised);
}

SimulateOptions TightOptions(double tau_end) {
  SimulateOptions o;
  o.tau_end = tau_end;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.detect_fall = false;
  return o;
}

// A motor with no back-EMF (c_m = 0) and an unreachable supply is the ideal source, bit for bit:
// h - 0 omega = h exactly, so the motor's code path changes no result it should not.
TEST(MotorFlow, AMotorWithoutBackEmfOrLimitIsBitIdenticalToTheIdealSource) {
  const Model model(Params(10.0, 0.2), Preset::kPhysical);
  Controller ideal = ControllerWith(Gains{3.0, 0.5, 0.1, 0.0});
  Controller motor = ideal;
  motor.motor = Motor{0.0, 1e300, false};
  State x0;
  x0.alpha = 0.2;
  x0.beta_dot = 0.3;
  const SimulateSummary a = Simulate(model, ideal, x0, TightOptions(5.0));
  const SimulateSummary b = Simulate(model, motor, x0, TightOptions(5.0));
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.final.alpha, b.final.alpha);
  EXPECT_EQ(a.final.alpha_dot, b.final.alpha_dot);
  EXPECT_EQ(a.final.beta, b.final.beta);
  EXPECT_EQ(a.final.beta_dot, b.final.beta_dot);
  EXPECT_EQ(a.final.A, b.final.A);
}

// The energy balance along a trajectory: H(tau) - H(0) = integral of the motor's power
// MotorPower(h) = U-ratio (h_V w - c_m w^2) (invariants.h), integrated beside the state by RK4.
struct Augmented {
  std::array<double, kFullDim + 1> y;  // the state and the work done
};
Augmented Rate(const Model& model, const Controller& c, const Augmented& x) {
  Augmented d;
  FullRhs(model, c, x.y.data(), d.y.data());
  const double h_c = Torque(c, x.y[kAlpha], x.y[kAlphaDot], x.y[kIntegral]);
  const double w = x.y[kBetaDot] - x.y[kAlphaDot];
  const double h = MotorTorque(h_c, w, c.motor->damping, c.motor->stall_torque, c.motor->compensated);
  d.y[kFullDim] = MotorPower(model, h, x.y[kAlphaDot], x.y[kBetaDot]);
  return d;
}
Augmented Step(const Model& model, const Controller& c, const Augmented& x, double dt) {
  auto axpy = [](const Augmented& a, double s, const Augmented& b) {
    Augmented r;
    for (size_t i = 0; i < a.y.size(); ++i) r.y[i] = a.y[i] + s * b.y[i];
    return r;
  };
  const Augmented k1 = Rate(model, c, x), k2 = Rate(model, c, axpy(x, dt / 2, k1)),
                  k3 = Rate(model, c, axpy(x, dt / 2, k2)), k4 = Rate(model, c, axpy(x, dt, k3));
  Augmented r;
  for (size_t i = 0; i < x.y.size(); ++i) {
    r.y[i] = x.y[i] + dt / 6 * (k1.y[i] + 2 * k2.y[i] + 2 * k3.y[i] + k4.y[i]);
  }
  return r;
}

TEST(MotorEnergy, TheEnergyChangesByTheMotorsWorkAlongATrajectory) {
  for (Preset preset : {Preset::kPhysical, Preset::kPhysicalL}) {
    const Model model(Params(10.0, 0.2), preset);
    Controller c = ControllerWith(Gains{4.0, 1.0, 0.0, 0.0});
    c.motor = HandMotorIn(preset);
    c.motor->stall_torque = 2.0;  // the clamp acts on part of the run
    Augmented x{{0.4, 0.0, 0.0, 0.5, 0.0, 0.0}};
    const double h0 = FullEnergy(model, x.y.data());
    const double dt = 1e-3;
    for (int i = 0; i < 3000; ++i) x = Step(model, c, x, dt);
    const double h1 = FullEnergy(model, x.y.data());
    // The balance is exact for the flow; RK4 keeps it to its local error, O(dt^5) on smooth steps
    // and O(dt^3) on the few steps across the clamp's kink.
    EXPECT_NEAR(h1 - h0, x.y[kFullDim], 1e-8) << ToString(preset);
    EXPECT_GT(std::fabs(x.y[kFullDim]), 1e-2) << "the motor did work";
    // The library's integrator runs the same motorised flow.
    State x0;
    x0.alpha = 0.4;
    x0.beta_dot = 0.5;
    const SimulateSummary s = Simulate(model, c, x0, TightOptions(3.0));
    EXPECT_NEAR(s.final.alpha, x.y[kAlpha], 1e-6);  // RK4's error at the kinks, O(dt^2)
    EXPECT_NEAR(s.final.beta_dot, x.y[kBetaDot], 1e-6);
  }
}

TEST(MotorEnergy, WithNoVoltageTheBackEmfOnlyDissipates) {
  const Model model(Params(10.0, 0.2), Preset::kPhysical);
  Controller c = ControllerWith(Gains{0.0, 0.0, 0.0, 0.0});
  c.motor = HandMotorIn(Preset::kPhysical);
  Augmented x{{0.0, 0.5, 0.0, -1.0, 0.0, 0.0}};  // hanging near upright is not needed: any motion
  double previous = FullEnergy(model, x.y.data());
  for (int i = 0; i < 200; ++i) {
    x = Step(model, c, x, 1e-3);
    const double h = FullEnergy(model, x.y.data());
    EXPECT_LE(h, previous + 1e-12) << i;  // dH/dtau = -U-ratio c_m w^2 <= 0
    previous = h;
  }
}

TEST(MotorRefusal, BadSiValuesAreRefusedNamingTheKeyAndRange) {
  auto field_of = [](SiMotor m) {
    try {
      m.Validate();
    } catch (const invalid_argument& e) {
      return e.field() + ": " + e.what();
    }
    return std::string("accepted");
  };
  SiMotor m = HandMotor();
  m.resistance = -2.0;
  EXPECT_EQ(field_of(m).rfind("resistance_ohm: ", 0), 0u) << field_of(m);
  m = HandMotor();
  m.torque_constant = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field_of(m).rfind("torque_constant_N_m_per_A: ", 0), 0u) << field_of(m);
  m = HandMotor();
  m.gear_ratio = 0.0;
  EXPECT_NE(field_of(m).find("gear_ratio: gear_ratio = 0 is out of range: allowed [0.001, 10000]"),
            std::string::npos)
      << field_of(m);
  m = HandMotor();
  m.gear_ratio = 2e4;
  EXPECT_EQ(field_of(m).rfind("gear_ratio: ", 0), 0u);
  m = HandMotor();
  m.supply_voltage = 0.0;
  EXPECT_EQ(field_of(m).rfind("supply_voltage_V: ", 0), 0u);
  m = HandMotor();
  m.back_emf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(field_of(m).rfind("back_emf_V_s_per_rad: ", 0), 0u);
  EXPECT_EQ(field_of(HandMotor()), "accepted");
}

TEST(MotorRefusal, ATorqueLimitAboveTheStallTorqueIsInconsistent) {
  Controller c = ControllerWith(Gains{});
  c.motor = HandMotorIn(Preset::kPhysical);  // h_s = 11.25
  c.torque_limit = 11.0;
  EXPECT_NO_THROW(c.Validate());
  c.torque_limit = 12.0;
  try {
    c.Validate();
    FAIL() << "accepted a torque limit above the stall torque";
  } catch (const invalid_argument& e) {
    EXPECT_EQ(e.field(), "torque_limit");
    EXPECT_NE(std::string(e.what()).find("stall torque"), std::string::npos) << e.what();
  }
}

TEST(MotorRefusal, TheReducedEquationsAndTheAnalysesOnThemRefuseAMotor) {
  const Model model(Params(10.0, 0.2), Preset::kPhysical);
  Controller c = ControllerWith(Gains{3.0, 0.5, 0.0, 0.0});
  c.motor = HandMotorIn(Preset::kPhysical);
  auto refused = [](auto&& run) {
    try {
      run();
    } catch (const invalid_argument& e) {
      return e.field() == "motor" && std::string(e.what()).find("allowed") != std::string::npos;
    }
    return false;
  };
  SimulateOptions reduced = TightOptions(1.0);
  reduced.equations = Equations::kReduced;
  EXPECT_TRUE(refused([&] { Simulate(model, c, State{0.1}, reduced); }));
  EXPECT_TRUE(refused([&] { Linearize(model, c); }));
  EXPECT_TRUE(refused([&] { FindEquilibria(model, c); }));
  EXPECT_TRUE(refused([&] { Basin(model, c, BasinOptions{}); }));
  EXPECT_TRUE(refused([&] { RequireIdealTorque(c, "rh"); }));
  EXPECT_NO_THROW(Simulate(model, c, State{0.1}, TightOptions(1.0)));
  // The firmware's compensation under a period would be sampled and held: not modelled, refused.
  DigitalController sampled;
  sampled.sample_period = 0.05;
  EXPECT_NO_THROW(SimulateSampled(model, c, sampled, State{0.1}, TightOptions(1.0), nullptr));
  Controller compensated = c;
  compensated.motor->compensated = true;
  EXPECT_TRUE(refused([&] {
    SimulateSampled(model, compensated, sampled, State{0.1}, TightOptions(1.0), nullptr);
  }));
}

TEST(MotorRobotFile, TheMotorTableIsReadAndItsBadValuesNamedWithTheirLine) {
  const std::string robot =
      "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\npendulum_length = 0.4\n"
      "gravity = 10\n";
  const std::string motor =
      "[motor]\ntorque_constant_N_m_per_A = 0.05\nresistance_ohm = 2\nback_emf_V_s_per_rad = 0.05\n"
      "gear_ratio = 30\nsupply_voltage_V = 12\nback_emf_compensation = true\n";
  const RobotFile f = ParseRobotFile(robot + motor, "r.toml");
  ASSERT_TRUE(f.motor.has_value());
  EXPECT_EQ(f.motor_line, 7);
  EXPECT_NEAR(f.motor->StallTorque(), kStallNm, kTol);
  EXPECT_TRUE(f.motor->compensation);
  auto message = [&](const std::string& text) {
    try {
      ParseRobotFile(text, "r.toml");
    } catch (const invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string bad = robot + motor;
  bad.replace(bad.find("resistance_ohm = 2"), 18, "resistance_ohm = -2");
  EXPECT_NE(message(bad).find("r.toml:9: motor.resistance_ohm = -2"), std::string::npos)
      << message(bad);
  EXPECT_NE(message(robot + motor + "brushes = 2\n").find("motor.brushes"), std::string::npos);
  EXPECT_NE(message(robot + "[motor]\nresistance_ohm = 2\n").find("torque_constant_N_m_per_A"),
            std::string::npos);
  bad = robot + motor;
  bad.replace(bad.find("gear_ratio = 30"), 15, "gear_ratio = 0");
  EXPECT_NE(message(bad).find("motor.gear_ratio"), std::string::npos) << message(bad);
  bad = robot + motor;
  bad.replace(bad.find("supply_voltage_V = 12"), 21, "supply_voltage_V = nan");
  EXPECT_NE(message(bad).find("motor.supply_voltage_V"), std::string::npos) << message(bad);
}

}  // namespace
}  // namespace wip

// A physical robot read from a TOML file (the --params option and study files):
//   [robot]
//   pendulum_mass = 2.0      # m, kg
//   wheel_mass = 0.2         # M, kg (rim)
//   wheel_radius = 0.05      # r, m
//   pendulum_length = 0.25   # l, m
//   gravity = 9.81           # optional
//   torque_limit = 1.5       # optional, N m
//   wheel_speed_limit = 40   # optional, rad/s
//   [controller]             # optional: the gains in SI (si.h), each optional
//   kp = 0.6                 # N m/rad     (k1 = kp / U)
//   kd = 0.01                # N m s/rad   (k2 = kd / (U T))
//   ki = 0.1                 # N m/(rad s) (k3 = ki T / U)
//   sample_period_s = 0.01   # the digital controller (digital.h), each optional: T in s, 0 or
//   delay_s = 0.005          #   absent continuous; D in s, or delay_fraction = R (D = R T), not
//   derivative = "gyro"      #   both; "gyro" | "difference"; derivative_filter_s, TF in s;
//   anti_windup = "none"     #   "none" | "clamp". The times become tau = t / sqrt(l/g) (si.h).
//   [motor]                  # optional: the DC motor (motor.h), all six keys
//   torque_constant_N_m_per_A = 0.05   # kt, > 0
//   resistance_ohm = 2.0               # R, > 0
//   back_emf_V_s_per_rad = 0.05        # ke, > 0
//   gear_ratio = 30                    # G, [1e-3, 1e4]
//   supply_voltage_V = 12              # V_s, > 0
//   back_emf_compensation = false      # the firmware adds G ke omega to the voltage
// Unknown keys and bad values throw wip::invalid_argument naming the key and its line.
#pragma once

#include <optional>
#include <string>

#include "wip/control.h"
#include "wip/motor.h"
#include "wip/params.h"

namespace wip {

// The gains a robot file's [controller] gives in SI, each where given.
struct SiController {
  std::optional<double> kp;  // N m/rad
  std::optional<double> kd;  // N m s/rad
  std::optional<double> ki;  // N m/(rad s)
  int kp_line = 0, kd_line = 0, ki_line = 0;  // where each was read, for messages
  // The digital controller, each where given, times in s; checked against the limits of
  // DigitalController (limits.h, in tau) at the file's time unit, and delay_s with
  // delay_fraction refused, when the file is read.
  std::optional<double> sample_period_s, delay_s, delay_fraction, derivative_filter_s;
  std::optional<DerivativeSource> derivative;
  std::optional<AntiWindup> anti_windup;
};

struct RobotFile {
  std::string source;  // the file's name, for messages
  PhysicalRobot robot;
  SiController controller;
  std::optional<SiMotor> motor;  // the [motor] table, validated (SiMotor::Validate), where given
  int motor_line = 0;            // the [motor] header's line, for messages
};

RobotFile LoadRobotFile(const std::string& path);
RobotFile ParseRobotFile(const std::string& toml_text, const std::string& source_name);
// The [robot] table alone (a [controller] is read and checked, then dropped).
PhysicalRobot LoadRobot(const std::string& path);
PhysicalRobot ParseRobot(const std::string& toml_text, const std::string& source_name);

}  // namespace wip

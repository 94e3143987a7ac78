// A physical robot read from a TOML file (the --params option and study files):
//   [robot]
//   pendulum_mass = 2.0      # m, kg
//   wheel_mass = 0.2         # M, kg (rim)
//   wheel_radius = 0.05      # r, m
//   pendulum_length = 0.25   # l, m
//   gravity = 9.81           # optional
//   torque_limit = 1.5       # optional, N m
//   wheel_speed_limit = 40   # optional, rad/s
// Unknown keys and bad values throw wip::invalid_argument naming the key and its line.
#pragma once

#include <string>

#include "wip/params.h"

namespace wip {

PhysicalRobot LoadRobot(const std::string& path);
PhysicalRobot ParseRobot(const std::string& toml_text, const std::string& source_name);

}  // namespace wip

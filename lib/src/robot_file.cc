#include "wip/robot_file.h"

#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "wip/error.h"

namespace wip {

PhysicalRobot ParseRobot(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw invalid_argument("params", fmt::format("{}:{}: {}", source, e.source().begin.line,
                                                 e.description()));
  }
  const toml::table* robot = root["robot"].as_table();
  if (robot == nullptr) {
    throw invalid_argument("params", fmt::format("{}: missing [robot] table", source));
  }
  for (auto&& [key, node] : root) {
    if (key.str() != "robot") {
      throw invalid_argument(std::string(key.str()),
                             fmt::format("{}:{}: unknown key '{}': allowed [robot]", source,
                                         node.source().begin.line, key.str()));
    }
  }
  static const std::set<std::string> kKeys = {"pendulum_mass", "wheel_mass",   "wheel_radius",
                                              "pendulum_length", "gravity",    "torque_limit",
                                              "wheel_speed_limit"};
  PhysicalRobot r;
  std::set<std::string> seen;
  for (auto&& [key, node] : *robot) {
    const std::string k(key.str());
    const auto line = node.source().begin.line;
    if (!kKeys.count(k)) {
      throw invalid_argument(k, fmt::format("{}:{}: unknown key 'robot.{}': allowed {}", source,
                                            line, k, fmt::join(kKeys, ", ")));
    }
    const auto value = node.value<double>();
    if (!value) {
      throw invalid_argument(k, fmt::format("{}:{}: robot.{} must be a number", source, line, k));
    }
    try {
      RequirePositive(k, *value);
    } catch (const invalid_argument& e) {
      throw invalid_argument(k, fmt::format("{}:{}: robot.{}", source, line, e.what()));
    }
    seen.insert(k);
    if (k == "pendulum_mass") r.pendulum_mass = *value;
    if (k == "wheel_mass") r.wheel_mass = *value;
    if (k == "wheel_radius") r.wheel_radius = *value;
    if (k == "pendulum_length") r.pendulum_length = *value;
    if (k == "gravity") r.gravity = *value;
    if (k == "torque_limit") r.torque_limit = *value;
    if (k == "wheel_speed_limit") r.wheel_speed_limit = *value;
  }
  for (const char* required : {"pendulum_mass", "wheel_mass", "wheel_radius", "pendulum_length"}) {
    if (!seen.count(required)) {
      throw invalid_argument(required, fmt::format("{}: robot.{} is required", source, required));
    }
  }
  r.Validate();
  return r;
}

PhysicalRobot LoadRobot(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw invalid_argument("params", fmt::format("cannot read '{}'", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseRobot(ss.str(), path);
}

}  // namespace wip

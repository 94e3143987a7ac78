#include "wip/robot_file.h"

#include <fmt/format.h>

#include "toml_reader.h"
#include "wip/error.h"
#include "wip/io.h"

namespace wip {
namespace {

// The [controller] table: kp, kd, ki in SI, any finite number (the dimensionless gains they give
// are validated by the controller once the preset's torque unit is known).
SiController ReadController(const detail::TomlReader& r, const toml::table& table) {
  SiController c;
  for (auto&& [key, node] : table) {
    const std::string k(key.str()), name = "controller." + k;
    if (k != "kp" && k != "kd" && k != "ki") {
      r.Fail(name, node, "is an unknown key: allowed kp, kd, ki");
    }
    const double v = r.Number(name, node, -1e12, 1e12);
    (k == "kp" ? c.kp : k == "kd" ? c.kd : c.ki) = v;
    (k == "kp" ? c.kp_line : k == "kd" ? c.kd_line : c.ki_line) =
        static_cast<int>(node.source().begin.line);
  }
  return c;
}

}  // namespace

RobotFile ParseRobotFile(const std::string& text, const std::string& source) {
  const detail::TomlReader reader{source, "params"};
  const toml::table root = detail::ParseToml(reader, text);
  for (auto&& [key, node] : root) {
    if (key.str() != "robot" && key.str() != "controller") {
      reader.Fail(std::string(key.str()), node, "is an unknown key: allowed [robot], [controller]");
    }
    if (!node.is_table()) {
      reader.Fail(std::string(key.str()), node, "is not a table: allowed [robot], [controller]");
    }
  }
  const toml::table* robot = root["robot"].as_table();
  if (robot == nullptr) {
    throw invalid_argument("params", fmt::format("{}:1: [robot] is missing: allowed a file with a "
                                                 "[robot] table", source));
  }
  RobotFile file{source, detail::ReadRobotTable(reader, *robot, "robot."), {}};
  if (const toml::table* controller = root["controller"].as_table()) {
    file.controller = ReadController(reader, *controller);
  }
  return file;
}

PhysicalRobot ParseRobot(const std::string& text, const std::string& source) {
  return ParseRobotFile(text, source).robot;
}

RobotFile LoadRobotFile(const std::string& path) {
  return ParseRobotFile(ReadTextFile("params", path), path);
}

PhysicalRobot LoadRobot(const std::string& path) { return LoadRobotFile(path).robot; }

}  // namespace wip

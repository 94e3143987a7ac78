#include "wip/robot_file.h"

#include <fmt/format.h>

#include "toml_reader.h"
#include "wip/error.h"
#include "wip/io.h"

namespace wip {

PhysicalRobot ParseRobot(const std::string& text, const std::string& source) {
  const detail::TomlReader reader{source, "params"};
  const toml::table root = detail::ParseToml(reader, text);
  for (auto&& [key, node] : root) {
    if (key.str() != "robot") {
      reader.Fail(std::string(key.str()), node, "is an unknown key: allowed [robot]");
    }
  }
  const toml::table* robot = root["robot"].as_table();
  if (robot == nullptr) {
    throw invalid_argument("params", fmt::format("{}:1: [robot] is missing: allowed a file with a "
                                                 "[robot] table", source));
  }
  return detail::ReadRobotTable(reader, *robot, "robot.");
}

PhysicalRobot LoadRobot(const std::string& path) {
  return ParseRobot(ReadTextFile("params", path), path);
}

}  // namespace wip

#include "wip/robot_file.h"

#include <fmt/format.h>

#include "toml_reader.h"
#include "wip/error.h"
#include "wip/enum_names.h"
#include "wip/io.h"
#include "wip/limits.h"
#include "wip/si.h"

namespace wip {
namespace {

// A [controller] name in `table` (control.h's enums), refused naming the key and its line.
template <typename E, std::size_t N>
E NameFromFile(const detail::TomlReader& r, const std::string& name, const toml::node& node,
               const EnumName<E> (&table)[N]) {
  const std::string text = r.String(name, node);
  try {
    return ValueIn(table, name, text);
  } catch (const invalid_argument& e) {
    r.Fail(name, node, e.what());
  }
}

// The [controller] table: kp, kd, ki in SI, any finite number (the dimensionless gains they give
// are validated by the controller once the preset's torque unit is known); the digital
// controller's times in s within DigitalController's limits (limits.h, tau) at the robot's time
// unit, which no preset changes (si.h: tau = t / sqrt(l/g)), and its names.
SiController ReadController(const detail::TomlReader& r, const toml::table& table,
                            const PhysicalRobot& robot) {
  const SiUnits si(robot, Preset::kPhysical);  // its time unit alone is read
  SiController c;
  const toml::node* delay_node = nullptr;
  const toml::node* fraction_node = nullptr;
  for (auto&& [key, node] : table) {
    const std::string k(key.str()), name = "controller." + k;
    const bool gain = k == "kp" || k == "kd" || k == "ki";
    if (gain) {
      const double v = r.Number(name, node, -1e12, 1e12);
      (k == "kp" ? c.kp : k == "kd" ? c.kd : c.ki) = v;
      (k == "kp" ? c.kp_line : k == "kd" ? c.kd_line : c.ki_line) =
          static_cast<int>(node.source().begin.line);
    } else if (k == "sample_period_s") {
      const double v = r.Number(name, node, 0.0, si.Seconds(limits::kMaxSamplePeriod));
      if (v > 0.0 && v < si.Seconds(limits::kMinSamplePeriod)) {
        r.Fail(name, node, fmt::format("{} = {:g} is out of range: allowed 0 (continuous) or [{:g}, "
                                       "{:g}] s", name, v, si.Seconds(limits::kMinSamplePeriod),
                                       si.Seconds(limits::kMaxSamplePeriod)));
      }
      c.sample_period_s = v;
    } else if (k == "delay_s") {
      c.delay_s = r.Number(name, node, 0.0, si.Seconds(limits::kMaxDelay));
      delay_node = &node;
    } else if (k == "delay_fraction") {
      c.delay_fraction = r.Number(name, node, 0.0, limits::kMaxDelaySamples);
      fraction_node = &node;
    } else if (k == "derivative_filter_s") {
      c.derivative_filter_s = r.Number(name, node, 0.0, si.Seconds(limits::kMaxSamplePeriod));
    } else if (k == "derivative") {
      c.derivative = NameFromFile(r, name, node, kDerivativeSourceNames);
    } else if (k == "anti_windup") {
      c.anti_windup = NameFromFile(r, name, node, kAntiWindupNames);
    } else {
      r.Fail(name, node, "is an unknown key: allowed kp, kd, ki, sample_period_s, delay_s, "
                         "delay_fraction, derivative, derivative_filter_s, anti_windup");
    }
  }
  if (delay_node != nullptr && fraction_node != nullptr) {
    r.Fail("controller.delay_fraction", *fraction_node, fmt::format(
        "controller.delay_fraction = {:g} is given with controller.delay_s = {:g} (line {}): allowed "
        "one of them (D = R T)", *c.delay_fraction, *c.delay_s, delay_node->source().begin.line));
  }
  if (c.sample_period_s && c.delay_s && *c.sample_period_s > 0.0 &&
      *c.delay_s > limits::kMaxDelaySamples * *c.sample_period_s) {
    r.Fail("controller.delay_s", *delay_node, fmt::format(
        "controller.delay_s = {:g} is out of range: allowed [0, {:g}] s ({:g} sample periods of "
        "{:g} s at most)", *c.delay_s, limits::kMaxDelaySamples * *c.sample_period_s,
        limits::kMaxDelaySamples, *c.sample_period_s));
  }
  return c;
}

// The [motor] table (motor.h SiMotor): the five numbers, each positive and finite (the gear ratio
// in [kMinGearRatio, kMaxGearRatio]), needed; back_emf_compensation optional (false).
SiMotor ReadMotor(const detail::TomlReader& r, const toml::table& table, int header_line) {
  constexpr double kBig = 1e12;  // beyond any motor in SI: a bound that keeps the products finite
  SiMotor m;
  bool seen[5] = {false, false, false, false, false};
  static const char* const kKeys[5] = {"torque_constant_N_m_per_A", "resistance_ohm",
                                       "back_emf_V_s_per_rad", "gear_ratio", "supply_voltage_V"};
  double* const values[5] = {&m.torque_constant, &m.resistance, &m.back_emf, &m.gear_ratio,
                             &m.supply_voltage};
  for (auto&& [key, node] : table) {
    const std::string k(key.str()), name = "motor." + k;
    int i = 0;
    while (i < 5 && k != kKeys[i]) ++i;
    if (i == 3) {
      m.gear_ratio = r.Number(name, node, kMinGearRatio, kMaxGearRatio);
    } else if (i < 5) {
      *values[i] = r.Number(name, node, 0.0, kBig, true);
    } else if (k == "back_emf_compensation") {
      m.compensation = r.Bool(name, node);
    } else {
      r.Fail(name, node, "is an unknown key: allowed torque_constant_N_m_per_A, resistance_ohm, "
                         "back_emf_V_s_per_rad, gear_ratio, supply_voltage_V, "
                         "back_emf_compensation");
    }
    if (i < 5) seen[i] = true;
  }
  for (int i = 0; i < 5; ++i) {
    if (!seen[i]) {
      throw invalid_argument("motor." + std::string(kKeys[i]),
                             fmt::format("{}:{}: [motor] has no {}: allowed a [motor] with all of "
                                         "torque_constant_N_m_per_A, resistance_ohm, "
                                         "back_emf_V_s_per_rad, gear_ratio, supply_voltage_V",
                                         r.source, header_line, kKeys[i]));
    }
  }
  try {
    m.Validate();
  } catch (const invalid_argument& e) {
    throw invalid_argument(e.field(), fmt::format("{}:{}: {}", r.source, header_line, e.what()));
  }
  return m;
}

}  // namespace

RobotFile ParseRobotFile(const std::string& text, const std::string& source) {
  const detail::TomlReader reader{source, "params"};
  const toml::table root = detail::ParseToml(reader, text);
  for (auto&& [key, node] : root) {
    if (key.str() != "robot" && key.str() != "controller" && key.str() != "motor") {
      reader.Fail(std::string(key.str()), node,
                  "is an unknown key: allowed [robot], [controller], [motor]");
    }
    if (!node.is_table()) {
      reader.Fail(std::string(key.str()), node,
                  "is not a table: allowed [robot], [controller], [motor]");
    }
  }
  const toml::table* robot = root["robot"].as_table();
  if (robot == nullptr) {
    throw invalid_argument("params", fmt::format("{}:1: [robot] is missing: allowed a file with a "
                                                 "[robot] table", source));
  }
  RobotFile file{source, detail::ReadRobotTable(reader, *robot, "robot."), {}, {}, 0};
  if (const toml::table* controller = root["controller"].as_table()) {
    file.controller = ReadController(reader, *controller, file.robot);
  }
  if (const toml::table* motor = root["motor"].as_table()) {
    file.motor_line = static_cast<int>(motor->source().begin.line);
    file.motor = ReadMotor(reader, *motor, file.motor_line);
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

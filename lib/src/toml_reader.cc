#include "toml_reader.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/limits.h"

namespace wip::detail {

void TomlReader::Fail(const std::string& key, const toml::node& node, const std::string& what) const {
  throw invalid_argument(field, fmt::format("{}:{}: {}", source, node.source().begin.line,
                                            what.rfind(key, 0) == 0 ? what : key + " " + what));
}

void TomlReader::Record(const std::string& key, const toml::node& node) const {
  if (lines != nullptr) (*lines)[key] = static_cast<int>(node.source().begin.line);
}

double TomlReader::Number(const std::string& key, const toml::node& node, double lo, double hi,
                          bool open_lo, bool open_hi) const {
  // value<T>() only of a node's own kind: toml++ converts otherwise (a huge float to int64 is UB,
  // found by fuzz/study_parser_fuzzer).
  const auto v = node.is_number() ? node.value<double>() : std::nullopt;
  if (!v) {
    Fail(key, node, fmt::format("is not a number: allowed a number in {}{:g}, {:g}{}", open_lo ? "(" : "[",
                                lo, hi, open_hi ? ")" : "]"));
  }
  try {
    RequireInRange(key, *v, lo, hi, !open_lo, !open_hi);
  } catch (const invalid_argument& e) {
    Fail(key, node, e.what());
  }
  Record(key, node);
  return *v;
}

std::vector<double> TomlReader::Numbers(const std::string& key, const toml::node& node,
                                        size_t min_size, size_t max_size, double lo, double hi,
                                        bool open_ends) const {
  const toml::array* a = node.as_array();
  if (a == nullptr) {
    Fail(key, node, fmt::format("is not an array: allowed an array of {} to {} numbers", min_size, max_size));
  }
  if (a->size() < min_size || a->size() > max_size) {
    Fail(key, node, fmt::format("has {} entries: allowed {} to {} numbers", a->size(), min_size,
                                max_size));
  }
  std::vector<double> out;
  for (const toml::node& item : *a) out.push_back(Number(key, item, lo, hi, open_ends, open_ends));
  Record(key, node);
  return out;
}

std::array<double, 3> TomlReader::Gains(const std::string& key, const toml::node& node) const {
  const auto v = Numbers(key, node, 3, 3, -limits::kMaxGain, limits::kMaxGain);
  return {v[0], v[1], v[2]};
}

long TomlReader::Integer(const std::string& key, const toml::node& node, long lo, long hi) const {
  const auto v = node.is_integer() ? node.value<int64_t>() : std::nullopt;
  if (!v) {
    Fail(key, node, fmt::format("is not an integer: allowed a whole number in [{}, {}]", lo, hi));
  }
  if (*v < lo || *v > hi) {
    Fail(key, node, fmt::format("{} = {} is out of range: allowed [{}, {}]", key, *v, lo, hi));
  }
  Record(key, node);
  return static_cast<long>(*v);
}

bool TomlReader::Bool(const std::string& key, const toml::node& node) const {
  const auto v = node.is_boolean() ? node.value<bool>() : std::nullopt;
  if (!v) Fail(key, node, "is not a boolean: allowed true or false");
  Record(key, node);
  return *v;
}

std::string TomlReader::String(const std::string& key, const toml::node& node) const {
  const auto v = node.is_string() ? node.value<std::string>() : std::nullopt;
  if (!v) Fail(key, node, "is not a string: allowed a quoted string");
  if (v->size() > 1000) Fail(key, node, fmt::format("has {} characters: allowed at most 1000", v->size()));
  Record(key, node);
  return *v;
}

toml::table ParseToml(const TomlReader& reader, const std::string& text) {
  try {
    return toml::parse(text, reader.source);
  } catch (const toml::parse_error& e) {
    throw invalid_argument(reader.field, fmt::format("{}:{}: {}: allowed a TOML document",
                                                     reader.source, e.source().begin.line,
                                                     e.description()));
  }
}

PhysicalRobot ReadRobotTable(const TomlReader& r, const toml::table& table, const std::string& prefix) {
  static const std::set<std::string> kKeys = {"pendulum_mass",   "wheel_mass", "wheel_radius",
                                              "pendulum_length", "gravity",    "torque_limit",
                                              "wheel_speed_limit"};
  PhysicalRobot robot;
  std::map<std::string, const toml::node*> nodes;
  for (auto&& [key, node] : table) {
    const std::string k(key.str()), name = prefix + k;
    if (!kKeys.count(k)) r.Fail(name, node, fmt::format("is an unknown key: allowed {}", fmt::join(kKeys, ", ")));
    nodes[k] = &node;
    const bool mass = k == "pendulum_mass" || k == "wheel_mass";
    const bool length = k == "wheel_radius" || k == "pendulum_length";
    const bool limit = k == "torque_limit" || k == "wheel_speed_limit";
    const double lo = mass || length ? 1e-6 : k == "gravity" ? 1e-2 : 0.0;
    const double hi = mass ? 1e9 : length ? 1e6 : k == "gravity" ? 1e3 : 1e12;
    const double v = r.Number(name, node, lo, hi, limit, false);
    if (k == "pendulum_mass") robot.pendulum_mass = v;
    if (k == "wheel_mass") robot.wheel_mass = v;
    if (k == "wheel_radius") robot.wheel_radius = v;
    if (k == "pendulum_length") robot.pendulum_length = v;
    if (k == "gravity") robot.gravity = v;
    if (k == "torque_limit") robot.torque_limit = v;
    if (k == "wheel_speed_limit") robot.wheel_speed_limit = v;
  }
  for (const char* required : {"pendulum_mass", "wheel_mass", "wheel_radius", "pendulum_length"}) {
    if (!nodes.count(required)) {
      throw invalid_argument(r.field, fmt::format("{}:{}: {}{} is missing: allowed a number > 0 (a "
                                                  "[robot] table needs pendulum_mass, wheel_mass, "
                                                  "wheel_radius, pendulum_length)", r.source,
                                                  table.source().begin.line, prefix, required));
    }
  }
  // zeta = m/M and rho = r/l must lie in the model's domain: name both keys and their lines.
  auto ratio = [&](const char* a, const char* b, double va, double vb, const char* derived) {
    const double v = va / vb;
    if (v >= limits::kMinRatio && v <= limits::kMaxRatio) return;
    const auto la = nodes.at(a)->source().begin.line, lb = nodes.at(b)->source().begin.line;
    throw invalid_argument(r.field, fmt::format("{}:{}-{}: {}{} = {:g} over {}{} = {:g} gives {} = {:g}: "
                                                "allowed {} in [{:g}, {:g}]", r.source, std::min(la, lb),
                                                std::max(la, lb), prefix, a, va, prefix, b, vb, derived,
                                                v, derived, limits::kMinRatio, limits::kMaxRatio));
  };
  ratio("pendulum_mass", "wheel_mass", robot.pendulum_mass, robot.wheel_mass, "zeta");
  ratio("wheel_radius", "pendulum_length", robot.wheel_radius, robot.pendulum_length, "rho");
  try {
    robot.Validate();
  } catch (const invalid_argument& e) {
    const auto at = nodes.find(e.field());
    if (at == nodes.end()) throw invalid_argument(r.field, fmt::format("{}: {}", r.source, e.what()));
    r.Fail(prefix + e.field(), *at->second, prefix + e.what());
  }
  return robot;
}

}  // namespace wip::detail

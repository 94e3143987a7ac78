#include "wip/study.h"

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "wip/error.h"

namespace wip {

Study PaperStudy() { return Study{}; }

namespace {

struct Reader {
  const std::string& source;
  [[noreturn]] void Fail(const std::string& key, const toml::node& node, const std::string& what) const {
    throw invalid_argument(key, fmt::format("{}:{}: {}: {}", source, node.source().begin.line, key,
                                            what));
  }
  double Number(const std::string& key, const toml::node& node) const {
    const auto v = node.value<double>();
    if (!v || !node.is_number()) Fail(key, node, "must be a number");
    try {
      RequireFinite(key, *v);
    } catch (const invalid_argument& e) {
      Fail(key, node, e.what());
    }
    return *v;
  }
  double Positive(const std::string& key, const toml::node& node) const {
    const double v = Number(key, node);
    if (!(v > 0)) Fail(key, node, fmt::format("{:g} is out of range: allowed (0, inf)", v));
    return v;
  }
  std::vector<double> Numbers(const std::string& key, const toml::node& node, size_t min_size) const {
    const toml::array* a = node.as_array();
    if (a == nullptr) Fail(key, node, "must be an array of numbers");
    std::vector<double> out;
    for (const toml::node& item : *a) out.push_back(Number(key, item));
    if (out.size() < min_size) Fail(key, node, fmt::format("needs at least {} numbers", min_size));
    return out;
  }
  std::array<double, 3> Gains(const std::string& key, const toml::node& node) const {
    const auto v = Numbers(key, node, 3);
    if (v.size() != 3) Fail(key, node, "must be [k1, k2, k3]");
    return {v[0], v[1], v[2]};
  }
  int Integer(const std::string& key, const toml::node& node, int lo, int hi) const {
    const auto v = node.value<int64_t>();
    if (!v || !node.is_integer()) Fail(key, node, "must be an integer");
    if (*v < lo || *v > hi) Fail(key, node, fmt::format("{} is out of range: allowed [{}, {}]", *v, lo, hi));
    return static_cast<int>(*v);
  }
  bool Bool(const std::string& key, const toml::node& node) const {
    const auto v = node.value<bool>();
    if (!v || !node.is_boolean()) Fail(key, node, "must be true or false");
    return *v;
  }
};

}  // namespace

Study ParseStudy(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw invalid_argument("study", fmt::format("{}:{}: {}", source, e.source().begin.line,
                                                e.description()));
  }
  Study s;
  s.source = source;
  const Reader r{source};
  static const std::map<std::string, std::set<std::string>> kSchema = {
      {"model", {"zeta", "rho", "presets"}},
      {"robot", {"pendulum_mass", "wheel_mass", "wheel_radius", "pendulum_length", "gravity",
                 "torque_limit", "wheel_speed_limit"}},
      {"phase_plane", {"k1", "k2", "portrait_tilts"}},
      {"incline", {"eps", "k1_graphical", "eps_table"}},
      {"soft", {"nu_branches", "nu_pd", "nu_pid", "pd_gains", "pid_gains", "tau"}},
      {"pid", {"gains", "map_points", "map_k2_max", "map_k3_max"}},
      {"tuning", {"enabled", "evaluations", "seed"}},
  };
  for (auto&& [key, node] : root) {
    const std::string k(key.str());
    if (k == "title") {
      const auto v = node.value<std::string>();
      if (!v) r.Fail(k, node, "must be a string");
      s.title = *v;
      continue;
    }
    const auto schema = kSchema.find(k);
    if (schema == kSchema.end()) {
      r.Fail(k, node, "unknown key: allowed title, [model], [robot], [phase_plane], [incline], "
                      "[soft], [pid], [tuning]");
    }
    const toml::table* table = node.as_table();
    if (table == nullptr) r.Fail(k, node, "must be a table");
    for (auto&& [sub, value] : *table) {
      const std::string name = k + "." + std::string(sub.str());
      if (!schema->second.count(std::string(sub.str()))) {
        r.Fail(name, value, fmt::format("unknown key: allowed {}", fmt::join(schema->second, ", ")));
      }
      const std::string leaf(sub.str());
      if (k == "model") {
        if (leaf == "zeta") s.zeta = r.Positive(name, value);
        if (leaf == "rho") s.rho = r.Positive(name, value);
        if (leaf == "presets") {
          const toml::array* a = value.as_array();
          if (a == nullptr || a->empty()) r.Fail(name, value, "must be a non-empty array of names");
          s.presets.clear();
          for (const toml::node& item : *a) {
            const auto n = item.value<std::string>();
            if (!n) r.Fail(name, item, "must be preset names");
            try {
              s.presets.push_back(ParsePreset(*n));
            } catch (const invalid_argument& e) {
              r.Fail(name, item, e.what());
            }
          }
        }
      } else if (k == "robot") {
        if (!s.robot) s.robot = PhysicalRobot{};
        const double v = r.Positive(name, value);
        if (leaf == "pendulum_mass") s.robot->pendulum_mass = v;
        if (leaf == "wheel_mass") s.robot->wheel_mass = v;
        if (leaf == "wheel_radius") s.robot->wheel_radius = v;
        if (leaf == "pendulum_length") s.robot->pendulum_length = v;
        if (leaf == "gravity") s.robot->gravity = v;
        if (leaf == "torque_limit") s.robot->torque_limit = v;
        if (leaf == "wheel_speed_limit") s.robot->wheel_speed_limit = v;
      } else if (k == "phase_plane") {
        if (leaf == "k1") s.k1 = r.Number(name, value);
        if (leaf == "k2") s.k2 = r.Number(name, value);
        if (leaf == "portrait_tilts") s.portrait_tilts = r.Numbers(name, value, 1);
      } else if (k == "incline") {
        if (leaf == "eps") {
          s.eps = r.Number(name, value);
          if (!(std::fabs(s.eps) < M_PI / 2)) r.Fail(name, value, "is out of range: allowed |eps| < pi/2");
        }
        if (leaf == "k1_graphical") s.k1_graphical = r.Numbers(name, value, 1);
        if (leaf == "eps_table") s.eps_table = r.Numbers(name, value, 1);
      } else if (k == "soft") {
        if (leaf == "nu_branches") s.nu_branches = r.Positive(name, value);
        if (leaf == "nu_pd") s.nu_pd = r.Positive(name, value);
        if (leaf == "nu_pid") s.nu_pid = r.Positive(name, value);
        if (leaf == "pd_gains") s.soft_pd_gains = r.Gains(name, value);
        if (leaf == "pid_gains") s.soft_pid_gains = r.Gains(name, value);
        if (leaf == "tau") s.soft_tau = r.Positive(name, value);
      } else if (k == "pid") {
        if (leaf == "gains") s.pid_gains = r.Gains(name, value);
        if (leaf == "map_points") s.map_points = r.Integer(name, value, 2, 400);
        if (leaf == "map_k2_max") s.map_k2_max = r.Positive(name, value);
        if (leaf == "map_k3_max") s.map_k3_max = r.Positive(name, value);
      } else if (k == "tuning") {
        if (leaf == "enabled") s.tuning = r.Bool(name, value);
        if (leaf == "evaluations") s.tuning_evaluations = r.Integer(name, value, 10, 100000);
        if (leaf == "seed") s.tuning_seed = static_cast<unsigned>(r.Integer(name, value, 0, 1 << 30));
      }
    }
  }
  if (s.robot) {
    try {
      s.robot->Validate();
    } catch (const invalid_argument& e) {
      throw invalid_argument(e.field(), fmt::format("{}: [robot] {}", source, e.what()));
    }
  }
  return s;
}

Study LoadStudy(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw invalid_argument("study", fmt::format("cannot read study file '{}'", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseStudy(ss.str(), path);
}

}  // namespace wip

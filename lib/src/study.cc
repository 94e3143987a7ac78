#include "wip/study.h"

#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "toml_reader.h"
#include "wip/control.h"
#include "wip/error.h"
#include "wip/io.h"
#include "wip/identify.h"
#include "wip/limits.h"
#include "wip/si.h"

namespace wip {

Study PaperStudy() { return Study{}; }

double GainScale(Preset p, double rho) { return p == Preset::kPhysical ? 1.0 / rho : 1.0; }

std::string_view ToString(GainSource source) { return NameIn(kGainSourceNames, source); }

Preset Study::RobotPreset() const {
  return key_lines.count("model.presets") ? presets.front() : Preset::kPhysical;
}

std::string Study::Where(const std::string& key) const {
  const auto at = key_lines.find(key);
  return at == key_lines.end() ? source : fmt::format("{}:{}", source, at->second);
}

namespace {

constexpr double kG = limits::kMaxGain;
constexpr size_t kMaxList = 64;  // entries of any list of a study (tilts, gains, eps values)
constexpr double kMaxRunTau = 1e4;  // a report run's length: at dt 0.1, 1e5 rows of a CSV

// The bounds [lo, hi] of a tuned gain: two gains, lo <= hi (as wip tune --bound).
std::array<double, 2> ReadRange(const detail::TomlReader& r, const std::string& name,
                                const toml::node& value) {
  const std::vector<double> v = r.Numbers(name, value, 2, 2, -kG, kG);
  if (!(v[0] <= v[1])) r.Fail(name, value, "is not [lo, hi]: allowed two gains, the lower first");
  return {v[0], v[1]};
}

void ReadModel(const detail::TomlReader& r, const std::string& leaf, const std::string& name,
               const toml::node& value, Study* s) {
  if (leaf == "zeta") s->zeta = r.Number(name, value, limits::kMinRatio, limits::kMaxRatio);
  if (leaf == "rho") s->rho = r.Number(name, value, limits::kMinRatio, limits::kMaxRatio);
  if (leaf == "presets") {
    const toml::array* a = value.as_array();
    if (a == nullptr || a->empty() || a->size() > 3) {
      r.Fail(name, value, "is not an array of 1 to 3 preset names: allowed " +
                              AllowedNames(kPresetNames));
    }
    s->presets.clear();
    for (const toml::node& item : *a) {
      const std::string preset = r.String(name, item);
      try {
        s->presets.push_back(ParsePreset(preset));
      } catch (const invalid_argument& e) {
        r.Fail(name, item, e.what());
      }
    }
    r.Record(name, value);
  }
}

void ReadSection(const detail::TomlReader& r, const std::string& section, const std::string& leaf,
                 const std::string& name, const toml::node& value, Study* s) {
  if (section == "model") {
    ReadModel(r, leaf, name, value, s);
  } else if (section == "phase_plane") {
    if (leaf == "k1") s->k1 = r.Number(name, value, -kG, kG);
    if (leaf == "k2") s->k2 = r.Number(name, value, -kG, kG);
    if (leaf == "portrait_tilts") {
      s->portrait_tilts = r.Numbers(name, value, 1, kMaxList, -M_PI / 2, M_PI / 2, true);
    }
    if (leaf == "tau") s->portrait_tau = r.Number(name, value, 1.0, kMaxRunTau);
  } else if (section == "incline") {
    if (leaf == "eps") s->eps = r.Number(name, value, -M_PI / 2, M_PI / 2, true, true);
    if (leaf == "k1_graphical") s->k1_graphical = r.Numbers(name, value, 1, kMaxList, -kG, kG);
    if (leaf == "eps_table") {
      s->eps_table = r.Numbers(name, value, 1, kMaxList, -M_PI / 2, M_PI / 2, true);
    }
    if (leaf == "caught_tau") s->caught_tau = r.Number(name, value, 1.0, kMaxRunTau);
  } else if (section == "soft") {
    if (leaf == "nu_branches") s->nu_branches = r.Number(name, value, 0.0, 100.0, true);
    if (leaf == "nu_pd") s->nu_pd = r.Number(name, value, 0.0, 100.0, true);
    if (leaf == "nu_pid") s->nu_pid = r.Number(name, value, 0.0, 100.0, true);
    if (leaf == "pd_gains") s->soft_pd_gains = r.Gains(name, value);
    if (leaf == "pid_gains") s->soft_pid_gains = r.Gains(name, value);
    if (leaf == "tau") s->soft_tau = r.Number(name, value, 10.0, 1e5);
    if (leaf == "noise_runs") s->noise_runs = static_cast<int>(r.Integer(name, value, 1, 1000));
    // The robot's floor in N m: a finite number here, judged with the robot (nu = nu_N_m / (M g r)
    // in [0, 100]) by ValidateStudy, whose message gives the range in N m.
    if (leaf == "nu_N_m") {
      const auto v = value.is_number() ? value.value<double>() : std::nullopt;
      if (!v || !std::isfinite(*v)) {
        r.Fail(name, value, "is not a finite number: allowed a rolling resistance in N m, in [0, 100 "
                            "M g r] (nu in [0, 100])");
      }
      r.Record(name, value);
      s->nu_N_m = *v;
    }
  } else if (section == "controller") {
    // SI gains as a robot file's [controller] reads them, or the dimensionless gains; the
    // dimensionless gains the SI ones give are judged with the robot (ValidateStudy).
    StudyController& c = *s->controller;
    const bool si = leaf == "kp" || leaf == "kd" || leaf == "ki";
    const double v = si ? r.Number(name, value, -1e12, 1e12) : r.Number(name, value, -kG, kG);
    (leaf == "kp"   ? c.kp
     : leaf == "kd" ? c.kd
     : leaf == "ki" ? c.ki
     : leaf == "k1" ? c.k1
     : leaf == "k2" ? c.k2
                    : c.k3) = v;
  } else if (section == "identify") {
    if (!s->identify) s->identify = StudyIdentify{};
    if (leaf == "data") {
      const toml::array* a = value.as_array();
      if (a == nullptr || a->empty() || a->size() > kMaxList) {
        r.Fail(name, value, fmt::format("is not an array of 1 to {} log file names: allowed "
                                        "[\"run.csv\", ...]", kMaxList));
      }
      s->identify->data.clear();
      for (const toml::node& item : *a) s->identify->data.push_back(r.String(name, item));
      r.Record(name, value);
    }
    if (leaf == "fit") {
      s->identify->fit = r.String(name, value);
      try {
        ParseFitList(s->identify->fit);
      } catch (const invalid_argument& e) {
        r.Fail(name, value, e.what());
      }
    }
  } else if (section == "pid") {
    if (leaf == "gains") s->pid_gains = r.Gains(name, value);
    if (leaf == "map_points") s->map_points = static_cast<int>(r.Integer(name, value, 2, 400));
    if (leaf == "map_k2_max") s->map_k2_max = r.Number(name, value, 0.0, kG, true);
    if (leaf == "map_k3_max") s->map_k3_max = r.Number(name, value, 0.0, kG, true);
    if (leaf == "k3_rows") s->pid_k3_rows = r.Numbers(name, value, 0, kMaxList, -kG, kG);
    if (leaf == "run_tau") s->pid_run_tau = r.Number(name, value, 1.0, kMaxRunTau);
  } else if (section == "digital") {
    // tau, or s for a robot study (judged with the robot's time unit by ValidateStudy)
    if (leaf == "sample_period") {
      s->digital_sample_period =
          r.Number(name, value, limits::kMinSamplePeriod, limits::kMaxSamplePeriod);
    }
    if (leaf == "sample_period_s") s->digital_sample_period_s = r.Number(name, value, 0.0, 1e3, true);
  } else if (section == "tuning") {
    if (leaf == "enabled") s->tuning = r.Bool(name, value);
    if (leaf == "evaluations") s->tuning_evaluations = static_cast<int>(r.Integer(name, value, 10, 100000));
    if (leaf == "seed") s->tuning_seed = static_cast<unsigned>(r.Integer(name, value, 0, 1 << 30));
    if (leaf == "k1_range") s->tuning_k1 = ReadRange(r, name, value);
    if (leaf == "k2_range") s->tuning_k2 = ReadRange(r, name, value);
    if (leaf == "k3_range") s->tuning_k3 = ReadRange(r, name, value);
    if (leaf == "torque_limit") s->tuning_torque_limit = r.Number(name, value, 0.0, 1e6, true);
    if (leaf == "wheel_speed_limit") s->tuning_wheel_speed_limit = r.Number(name, value, 0.0, 1e6, true);
  }
}

}  // namespace

Study ParseStudy(const std::string& text, const std::string& source) {
  Study s;
  s.source = source;
  const detail::TomlReader r{source, "study", &s.key_lines};
  const toml::table root = detail::ParseToml(r, text);
  static const std::map<std::string, std::set<std::string>> kSchema = {
      {"model", {"zeta", "rho", "presets"}},
      {"robot", {}},  // the keys of a robot file (robot_file.h)
      {"phase_plane", {"k1", "k2", "portrait_tilts", "tau"}},
      {"incline", {"eps", "k1_graphical", "eps_table", "caught_tau"}},
      {"soft", {"nu_branches", "nu_pd", "nu_pid", "pd_gains", "pid_gains", "tau", "noise_runs",
                "nu_N_m"}},
      {"controller", {"kp", "kd", "ki", "k1", "k2", "k3"}},
      {"identify", {"data", "fit"}},
      {"pid", {"gains", "map_points", "map_k2_max", "map_k3_max", "k3_rows", "run_tau"}},
      {"tuning", {"enabled", "evaluations", "seed", "k1_range", "k2_range", "k3_range",
                  "torque_limit", "wheel_speed_limit"}},
      {"digital", {"sample_period", "sample_period_s"}},
  };
  for (auto&& [key, node] : root) {
    const std::string k(key.str());
    if (k == "title") {
      s.title = r.String(k, node);
      continue;
    }
    if (k == "paper_claims") {
      s.paper_claims = r.Bool(k, node);
      continue;
    }
    const auto schema = kSchema.find(k);
    if (schema == kSchema.end()) {
      r.Fail(k, node, "is an unknown key: allowed title, paper_claims, [model], [robot], [controller], "
                      "[identify], [phase_plane], [incline], [soft], [pid], [tuning], [digital]");
    }
    const toml::table* table = node.as_table();
    if (table == nullptr) r.Fail(k, node, "is not a table: allowed a [" + k + "] section");
    if (k == "robot") {
      s.robot = detail::ReadRobotTable(r, *table, "robot.");
      r.Record("robot", node);
      continue;
    }
    if (k == "controller") {
      s.controller = StudyController{};  // an empty [controller]: every gain 0
      r.Record("controller", node);
    }
    if (k == "identify") {
      s.identify = StudyIdentify{};
      r.Record("identify", node);
    }
    for (auto&& [sub, value] : *table) {
      const std::string leaf(sub.str()), name = k + "." + leaf;
      if (!schema->second.count(leaf)) {
        r.Fail(name, value, fmt::format("is an unknown key: allowed {}", fmt::join(schema->second, ", ")));
      }
      ReadSection(r, k, leaf, name, value, &s);
    }
  }
  ValidateStudy(s);
  return s;
}

namespace {

// A robot study's own keys: they need the [robot]; a gain is given in one form; the gains the SI
// ones give and the floor's nu lie in their domains; without a [controller] the gains are tuned.
void ValidateRobotKeys(const Study& s) {
  if (s.digital_sample_period && s.digital_sample_period_s) {
    throw invalid_argument("study", fmt::format("{}: digital.sample_period_s and "
                                                "digital.sample_period give the same period: "
                                                "allowed one of them",
                                                s.Where("digital.sample_period_s")));
  }
  if (!s.robot) {
    for (const char* key : {"controller", "soft.nu_N_m", "paper_claims", "identify",
                            "digital.sample_period_s"}) {
      const std::string k = key;
      if (k == "controller"    ? s.controller.has_value()
          : k == "soft.nu_N_m" ? s.nu_N_m.has_value()
          : k == "identify"    ? s.identify.has_value()
          : k == "digital.sample_period_s" ? s.digital_sample_period_s.has_value()
                               : s.paper_claims.has_value()) {
        throw invalid_argument("study", fmt::format("{}: {} is a robot study's key: allowed only with "
                                                    "a [robot] section", s.Where(key), key));
      }
    }
    return;
  }
  const SiUnits si(*s.robot, s.RobotPreset());
  if (s.identify && (s.identify->data.empty() || s.identify->fit.empty())) {
    throw invalid_argument("study", fmt::format("{}: [identify] needs data and fit: allowed data = "
                                                "[\"log.csv\", ...] and fit = \"zeta,rho\" (of {})",
                                                s.Where("identify"), AllowedNames(kFitParameterNames)));
  }
  if (s.identify && !s.controller) {
    throw invalid_argument("study", fmt::format("{}: [identify] fits the model to runs under the "
                                                "study's controller: allowed with a [controller] "
                                                "section (the gains of the logged runs)",
                                                s.Where("identify")));
  }
  if (s.controller) {
    const StudyController& c = *s.controller;
    const std::pair<const std::optional<double>*, const std::optional<double>*> forms[] = {
        {&c.kp, &c.k1}, {&c.kd, &c.k2}, {&c.ki, &c.k3}};
    const char* names[][2] = {{"kp", "k1"}, {"kd", "k2"}, {"ki", "k3"}};
    for (int i = 0; i < 3; ++i) {
      const std::string key = std::string("controller.") + names[i][0];
      if (forms[i].first->has_value() && forms[i].second->has_value()) {
        throw invalid_argument("study", fmt::format("{}: {} and controller.{} give the same gain: "
                                                    "allowed one of them", s.Where(key), key,
                                                    names[i][1]));
      }
      if (!forms[i].first->has_value()) continue;
      const double v = **forms[i].first;
      const double k = i == 0 ? si.K1(v) : i == 1 ? si.K2(v) : si.K3(v);
      if (!(std::fabs(k) <= kG)) {
        throw invalid_argument(
            "study", fmt::format("{}: {} = {:g} gives the gain k{} = {:g} for preset {}: allowed "
                                 "|k{}| <= {:g}, so |{}| <= {:g}",
                                 s.Where(key), key, v, i + 1, k, ToString(s.RobotPreset()), i + 1,
                                 kG, names[i][0],
                                 kG * std::fabs(v / k)));
      }
    }
  } else if (!s.tuning) {
    throw invalid_argument("study", fmt::format("{}: tuning.enabled = false leaves a robot study "
                                                "without gains: allowed a [controller] section, or "
                                                "tuning enabled", s.Where("tuning.enabled")));
  }
  if (s.digital_sample_period_s) {
    const double tau = si.Tau(*s.digital_sample_period_s);
    if (!(tau >= limits::kMinSamplePeriod && tau <= limits::kMaxSamplePeriod)) {
      throw invalid_argument("study", fmt::format(
          "{}: digital.sample_period_s = {:g} gives T = {:g} tau (time unit {:g} s): allowed "
          "digital.sample_period_s in [{:g}, {:g}] s", s.Where("digital.sample_period_s"),
          *s.digital_sample_period_s, tau, si.time_scale(),
          si.Seconds(limits::kMinSamplePeriod), si.Seconds(limits::kMaxSamplePeriod)));
    }
  }
  if (s.nu_N_m) {
    const double unit = si.RollingResistance(1.0), nu = *s.nu_N_m / unit;
    if (!(nu >= 0.0 && nu <= limits::kMaxNu)) {
      throw invalid_argument("study", fmt::format("{}: soft.nu_N_m = {:g} gives nu = {:g} (M g r = {:g} "
                                                  "N m): allowed soft.nu_N_m in [0, {:g}] N m",
                                                  s.Where("soft.nu_N_m"), *s.nu_N_m, nu, unit,
                                                  limits::kMaxNu * unit));
    }
  }
}

}  // namespace

void ValidateStudy(const Study& s) {
  ValidateRobotKeys(s);
  const Params params = s.params();
  // Each preset's gains are the study's gains times the preset's scale (1/rho for physical): the
  // scaled gain must lie in the controller's domain, and the message names the key that set it.
  auto gain = [&](const std::string& key, double value, Preset p) {
    const double scaled = value * GainScale(p, params.rho());
    if (!(std::fabs(scaled) <= kG)) {
      // Name the key where the file sets it, else the ratio that scaled the default.
      const bool in_file = s.key_lines.count(key) > 0;
      const std::string rho_key = s.robot ? "robot" : "model.rho";
      throw invalid_argument("study", fmt::format("{}: {} = {:g}{} gives the gain {:g} for preset {} "
                                                  "(scaled by 1/rho = {:g}, rho = {:g} from {}): "
                                                  "allowed |gain| <= {:g}, so |{}| <= {:g}",
                                                  s.Where(in_file ? key : rho_key), key, value,
                                                  in_file ? "" : " (the default)", scaled, ToString(p),
                                                  GainScale(p, params.rho()), params.rho(),
                                                  s.Where(rho_key), kG, key,
                                                  kG / GainScale(p, params.rho())));
    }
  };
  std::vector<Preset> presets = s.presets;
  presets.push_back(Preset::kPaper);  // the report's incline loop is always the paper's
  for (Preset p : presets) {
    gain("phase_plane.k1", s.k1, p);
    gain("phase_plane.k2", s.k2, p);
    for (double k1 : s.k1_graphical) gain("incline.k1_graphical", k1, p);
    for (double k : s.pid_gains) gain("pid.gains", k, p);
    for (double k : s.soft_pd_gains) gain("soft.pd_gains", k, p);
    for (double k : s.soft_pid_gains) gain("soft.pid_gains", k, p);
    gain("pid.map_k2_max", s.map_k2_max, p);
    gain("pid.map_k3_max", s.map_k3_max, p);
  }
  // The tuning box, [lo, hi] per gain and unscaled (the tuning runs on the first preset's own
  // gains): a study built in code is held to what the file reader demands.
  for (const auto& [key, range] : {std::pair{"tuning.k1_range", s.tuning_k1},
                                   std::pair{"tuning.k2_range", s.tuning_k2},
                                   std::pair{"tuning.k3_range", s.tuning_k3}}) {
    if (!(range[0] <= range[1]) || !(std::fabs(range[0]) <= kG) || !(std::fabs(range[1]) <= kG)) {
      throw invalid_argument("study", fmt::format("{}: {} = [{:g}, {:g}] is not [lo, hi]: allowed two "
                                                  "gains in [-{:g}, {:g}], the lower first",
                                                  s.Where(key), key, range[0], range[1], kG, kG));
    }
  }
}

Study LoadStudy(const std::string& path) { return ParseStudy(ReadTextFile("study", path), path); }

}  // namespace wip

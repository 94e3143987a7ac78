// A study: which presets and parameters, and the analyses of the report with their options
// (TOML, read with toml++). reports/paper.toml is the default study, the paper's own cases.
// Unknown keys and bad values are errors naming the key and its line.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "wip/model.h"
#include "wip/params.h"

namespace wip {

struct Study {
  std::string title = "The wheeled inverted pendulum, recomputed";
  std::string source = "built-in paper study";  // file name, for provenance
  // [model]
  double zeta = 10.0, rho = 0.2;
  std::optional<PhysicalRobot> robot;             // [robot] overrides zeta, rho
  std::vector<Preset> presets = {Preset::kPaper, Preset::kPhysicalL, Preset::kPhysical};
  // [phase_plane] flat ground, PD
  double k1 = 1.5, k2 = 0.05;
  std::vector<double> portrait_tilts = {0.3, 0.6, 0.84, 0.86, 1.0};
  // [incline]
  double eps = 0.2;
  std::vector<double> k1_graphical = {0.3, 2.0};
  std::vector<double> eps_table = {0.0, 0.05, 0.1, 0.2, 0.3};
  // [soft]
  double nu_branches = 0.5, nu_pd = 0.05, nu_pid = 0.1;
  std::array<double, 3> soft_pd_gains = {1.5, 0.2, 0.0};
  std::array<double, 3> soft_pid_gains = {1.5, 0.2, 0.05};
  double soft_tau = 4000.0;
  // [pid]
  std::array<double, 3> pid_gains = {1.5, 0.2, 0.05};
  int map_points = 61;
  double map_k2_max = 1.0, map_k3_max = 1.0;
  // [tuning]
  bool tuning = true;
  int tuning_evaluations = 300;
  unsigned tuning_seed = 1;

  Params params() const { return robot ? robot->ToParams() : Params(zeta, rho); }
};

Study PaperStudy();
Study ParseStudy(const std::string& toml_text, const std::string& source_name);
Study LoadStudy(const std::string& path);

}  // namespace wip

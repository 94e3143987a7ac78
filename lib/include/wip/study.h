// A study: which presets and parameters, and the analyses of the report with their options
// (TOML, read with toml++). reports/paper.toml is the default study, the paper's own cases.
// Unknown keys and bad values are errors naming the key and its line.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wip/control.h"
#include "wip/enum_names.h"
#include "wip/model.h"
#include "wip/params.h"

namespace wip {

// A robot study's [controller]: the gains of its report, each in SI (kp N m/rad, kd N m s/rad,
// ki N m/(rad s), si.h) or dimensionless (k1, k2, k3), one form a gain; a gain not named is 0.
struct StudyController {
  std::optional<double> kp, kd, ki;
  std::optional<double> k1, k2, k3;
};

// A robot study's [identify]: its logged runs (CSV, identify.h; a relative path is the study
// file's directory's) and what to fit to them.
struct StudyIdentify {
  std::vector<std::string> data;  // data: the logs' paths, as written
  std::string fit;                // fit: "zeta,rho", ParseFitList's form
};

// Where a robot report's gains came from.
enum class GainSource { kControllerSi, kControllerDimensionless, kTuned };
inline constexpr EnumName<GainSource> kGainSourceNames[] = {
    {GainSource::kControllerSi, "the study's [controller] in SI"},
    {GainSource::kControllerDimensionless, "the study's [controller] dimensionless"},
    {GainSource::kTuned, "tuned"},
};
std::string_view ToString(GainSource source);

struct Study {
  std::string title = "The wheeled inverted pendulum, recomputed";
  std::string source = "built-in paper study";  // file name, for provenance
  // [model]
  double zeta = 10.0, rho = 0.2;
  std::optional<PhysicalRobot> robot;             // [robot] overrides zeta, rho
  std::vector<Preset> presets = {Preset::kPaper, Preset::kPhysicalL, Preset::kPhysical};
  // [phase_plane] flat ground, PD
  double k1 = kPaperPdGains.k1, k2 = kPaperPdGains.k2;
  std::vector<double> portrait_tilts = {0.3, 0.6, 0.84, 0.86, 1.0};
  double portrait_tau = 40.0;        // tau: each portrait trajectory's length
  // [incline]
  double eps = 0.2;
  std::vector<double> k1_graphical = {0.3, 2.0};
  std::vector<double> eps_table = {0.0, 0.05, 0.1, 0.2, 0.3};
  double caught_tau = 150.0;         // caught_tau: the run caught from inside the loop
  // [soft]
  double nu_branches = 0.5, nu_pd = 0.05, nu_pid = 0.1;
  std::array<double, 3> soft_pd_gains = PidTriple(kPaperSoftPdGains);
  std::array<double, 3> soft_pid_gains = PidTriple(kPaperPidGains);
  double soft_tau = 4000.0;
  int noise_runs = 8;                // noise_runs: noisy runs of the PID cycle's switch times
  double noise = 1e-5;               // their kick amplitude (no study key: CycleOptions' domain)
  double noise_horizon = 2000.0;     // each noisy run's length (no study key, as noise)
  // [pid]
  std::array<double, 3> pid_gains = PidTriple(kPaperPidGains);
  std::vector<double> pid_k3_rows = {0.3, 0.45, 0.5};  // k3_rows: Routh-Hurwitz rows after k3
  double pid_run_tau = 400.0;        // run_tau: each row's nonlinear run
  int map_points = 61;
  double map_k2_max = 1.0, map_k3_max = 1.0;
  // [tuning]
  bool tuning = true;
  int tuning_evaluations = 300;
  unsigned tuning_seed = 1;
  std::array<double, 2> tuning_k1 = {0.5, 5.0};   // k1_range: [lo, hi] of each tuned gain
  std::array<double, 2> tuning_k2 = {0.01, 2.0};  // k2_range
  std::array<double, 2> tuning_k3 = {0.0, 1.0};   // k3_range
  double tuning_torque_limit = 2.0;        // torque_limit: |h| <= this in the ise runs
  double tuning_wheel_speed_limit = 10.0;  // wheel_speed_limit: |beta'| <= this
  // [digital] (the digital loop's section, issue 27): the sample period at which it also gives
  // the spectral radius and the largest delay; sample_period in tau, or sample_period_s in s (a
  // robot study's, one of them). None: the paper's section gives T_max and the delay margin only,
  // a robot's its largest delay at kDefaultRobotSamplePeriodS.
  std::optional<double> digital_sample_period, digital_sample_period_s;

  // A robot study's own keys (study.h's robot report; none of them without a [robot]):
  std::optional<StudyController> controller;  // [controller]; none: the report tunes the gains
  std::optional<double> nu_N_m;               // [soft] nu_N_m: the floor's rolling resistance, N m
  std::optional<bool> paper_claims;           // paper_claims: the paper's sections and claims
  std::optional<StudyIdentify> identify;      // [identify]: fit the robot to its logs

  std::map<std::string, int> key_lines;  // line of each key read from the file (messages)

  Params params() const { return robot ? robot->ToParams() : Params(zeta, rho); }
  // The paper's sections (flat, incline, PID, soft, presets, tuning, continuation, errata, claims):
  // a study without a [robot] is the paper's; a robot study has them only with paper_claims = true.
  bool PaperSections() const { return paper_claims.value_or(!robot.has_value()); }
  // The preset of a robot study's own section: the first of [model] presets where the file names
  // them, else physical (a robot's torque is one motor's, mu = 2 M r g h).
  Preset RobotPreset() const;
  // "FILE:LINE" of a key read from the file, else the source name.
  std::string Where(const std::string& key) const;
};

// A robot's loop period where its study names none: 10 ms, the 100 Hz loop of a hobby robot's
// firmware (issue 27).
inline constexpr double kDefaultRobotSamplePeriodS = 0.01;

// The gain scale of a preset: physical (mu = 2 M r g h) needs the paper's gains divided by rho to
// act like physical-l (mu = 2 M l g h) at the paper's gains (ERRATA.md, table of models).
double GainScale(Preset p, double rho);

// Judges the study as a whole before any work: every value the report derives (each preset's
// scaled gains) must lie in its domain; throws wip::invalid_argument("study") naming FILE:LINE: key.
void ValidateStudy(const Study& study);

Study PaperStudy();
Study ParseStudy(const std::string& toml_text, const std::string& source_name);
Study LoadStudy(const std::string& path);

}  // namespace wip

// The report's computation: a study in, typed results out, one struct a section (compute, then
// render: STYLE.md practice 19). Every number the report writes is a field here or the study's;
// the CSV and LaTeX renderers (report.h) and the claims (claims.h) only read these, and no section
// computes what another already has (the flat and incline loops of each preset, for example, are
// traced once and read by the flat, incline, presets-compared and claims sections).
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wip/claims.h"
#include "wip/digital.h"
#include "wip/continuation.h"
#include "wip/equilibria.h"
#include "wip/folds.h"
#include "wip/identify.h"
#include "wip/linearize.h"
#include "wip/model.h"
#include "wip/parallel.h"
#include "wip/basin.h"
#include "wip/routh_hurwitz.h"
#include "wip/si.h"
#include "wip/separatrix.h"
#include "wip/simulate.h"
#include "wip/soft_cycle.h"
#include "wip/soft_equilibria.h"
#include "wip/soft_simulate.h"
#include "wip/stability_map.h"
#include "wip/study.h"
#include "wip/symbolic.h"
#include "wip/tuning.h"

namespace wip {

// Roots of the report's equilibrium searches: certified, or cells left undecided (certify.h).
struct Certification {
  long certified_roots = 0;
  long undecided_cells = 0;
};

// ---- section 2: the model (ERRATA.md 2.3) ----
struct PresetCoefficients {
  Preset preset = Preset::kPaper;
  Coefficients coefficients;
  double k1_threshold = 0.0;  // (zeta + 2) / (2 (p + q)) on flat ground
};
struct ModelSection {
  std::vector<PresetCoefficients> presets;  // paper, physical, physical-l
};
// The row of a preset; throws std::logic_error when the section does not hold it.
const PresetCoefficients& CoefficientsOf(const ModelSection& model, Preset preset);

// ---- section 4: flat ground, PD at the study's gains times GainScale ----
struct FlatPreset {
  Preset preset = Preset::kPaper;
  double k1 = 0.0, k2 = 0.0;              // the study's k1, k2 scaled for the preset
  SeparatrixSummary separatrix;           // of the k2 = 0 flow
  std::vector<Equilibrium> conservative;  // k2 = 0
  std::vector<Equilibrium> damped;        // at k2
};
struct FlatSection {
  std::vector<std::vector<Sample>> portrait;  // main preset: each portrait tilt, then its mirror
  std::vector<FlatPreset> presets;            // the study's presets, the main one first
  Certification certification;
};

// ---- section 5: the incline ----
// The level set of a saddle: |alpha'| along alpha, negative where the level is not reached.
struct LevelSetCurve {
  std::vector<double> alpha, speed;
};
// The crossings of one line k1 alpha with the graphical curve: the equilibria at that k1, k2 = 0.
struct GraphicalLine {
  double k1 = 0.0;             // scaled
  std::vector<double> values;  // k1 alpha on the section's grid
  std::vector<Equilibrium> crossings;
};
struct InclinePreset {
  Preset preset = Preset::kPaper;
  double k1 = 0.0;                        // scaled
  std::vector<SeparatrixSummary> by_eps;  // at each eps of the study's eps_table, k2 = 0 flow
  SeparatrixSummary at_eps;               // at the study's eps (a copy of by_eps where listed)
  std::vector<Fold> eps_folds;            // centre and saddle merge: the largest eps of a loop
};
struct InclineSection {
  double k2 = 0.0;                           // main preset, scaled: the caught run's damping
  std::vector<double> alpha, curve;          // k1 alpha = N / (2 f) (EqForStabPointsOnSlantedLine)
  std::vector<GraphicalLine> lines;          // one per study k1_graphical
  std::vector<LevelSetCurve> other_saddles;  // loops of the main preset that bound no region
  std::vector<Sample> caught;                // from inside the main loop at k2 (none: no loop)
  std::vector<InclinePreset> presets;        // the study's presets, the main one first
  std::vector<Fold> k1_folds;                // main preset: three equilibria iff k1 above
  SeparatrixSummary paper_loop;              // paper preset at eps, k1 (the claims')
  Certification certification;
};

// ---- the PID: linearization, Routh-Hurwitz, the (k2, k3) map ----
struct PidRow {
  double k3 = 0.0;
  PidConditions conditions;
  Linearization linearization;
  Termination nonlinear = Termination::kReachedEnd;  // the reduced PID run from a small tilt
};
struct PidSection {
  Preset preset = Preset::kPaper;  // the main preset
  std::array<double, 3> gains{};   // the study's PID gains, unscaled
  Linearization linearization;     // at those gains
  PidConditions conditions;
  std::vector<std::complex<double>> printed_roots;  // of the paper's printed cubic
  double exact_slope = 0.0;  // k1 S - zeta/2 - 1: the exact boundary is k3 = slope k2
  std::vector<PidRow> rows;  // the study's k3, then pid.k3_rows
  MapSummary map;
  std::vector<std::array<double, 2>> boundary;  // the map's boundary, sorted
};

// ---- section 6: soft ground ----
struct SoftBranchRoot {
  int branch = 1;  // sgn beta' of the slip branch
  BranchEquilibrium root;
};
struct SoftSection {
  Preset preset = Preset::kPaper;                            // the main preset
  double gain_scale = 1.0;                                   // its gains are the study's times this
  double k1 = 0.0;                                           // of the branch curves, scaled
  std::vector<double> alpha, rhs_plus, rhs_minus, k1_alpha;  // the branch curves at nu_branches
  std::vector<SoftBranchRoot> roots;                         // branch +1, then -1
  SoftSummary pd;                                            // PD at nu_pd
  double pd_beta_ddot = 0.0;                                 // on the final slip branch
  double pd_line_misfit = 0.0;  // of the best line through beta on the fit window
  std::vector<std::pair<double, double>> pd_beta_window;  // (tau, beta) on the fit window
  SoftSummary pid;                                        // PID at nu_pid
  CycleSummary cycle;
  InclusionCheck inclusion;
  std::vector<Sample> zoom;  // the first stick phase
  std::vector<int> zoom_modes;
  std::vector<Sample> limit_cycle;  // one period after the transient (none: no cycle)
  Certification certification;
};

// ---- continuation (continuation.h): bifurcation curves and cycle branches, main preset ----
// One run of Continue; no branch where it found no starting point (message: why).
struct ContinuationRun {
  std::optional<Branch> branch;
  std::string message;
};
struct ContinuationSection {
  Preset preset = Preset::kPaper;
  std::array<double, 3> gains{};  // the PID section's (the study's, unscaled)
  double k3_bound = 0.0;  // the Routh-Hurwitz bound k2 (k1 S - zeta/2 - 1) on flat ground
  double k1_from = 0.0, k1_to = 0.0;  // the k1 range of the two-parameter curves
  double fold_eps = 0.0;              // the fold curve starts on the k1 branch at this slope
  double hopf_eps = 0.0;              // the Hopf curve starts at this slope, heads for -hopf_eps
  double cycle_eps = 0.0;             // the incline of the second cycle branch
  ContinuationRun equilibria_k3;      // PID equilibria in k3 on flat ground: the Hopf point
  ContinuationRun fold_curve;         // PD (k3 = 0) folds in (k1, eps)
  ContinuationRun hopf_curve;         // PID Hopf points in (k1, eps) at the study's k2, k3
  ContinuationRun cycles_flat;        // the cycles born at the flat Hopf point, in k3
  ContinuationRun cycles_incline;     // the same on the incline cycle_eps
  ContinuationRun stick_slip;         // the soft ground's stick-slip cycle (the soft section's
                                      // gains and nu_pid) continued in nu
  double nu_to = 0.0;                 // the nu range of stick_slip: [nu_pid, nu_to]
};

// ---- the presets side by side ----
struct ComparedPreset {
  Preset preset = Preset::kPaper;
  double k1 = 0.0;                    // the study's phase-plane k1, scaled
  std::array<double, 3> pid_gains{};  // the study's PID gains, scaled
  Linearization linearization;        // flat, at pid_gains (the PID section's where equal)
  bool hurwitz = false;
  CycleSummary cycle;  // PID on soft ground (the soft section's for main)
};
struct ComparedSection {
  std::vector<ComparedPreset> presets;  // the study's presets, the main one first
};

// ---- tuning ----
struct TuningRow {
  TuneOptions options;
  TuneSummary summary;
};
struct TuningSection {
  std::vector<TuningRow> rows;  // decay, then ise
};

// ---- the derivation and the paper checked (symbolic.h) ----
struct ErrataSection {
  std::vector<Derivation> derivations;  // paper, physical; each flat, then incline
  int checks = 0, checks_passed = 0;
  std::vector<PaperVerdict> verdicts;
  int flagged = 0;  // verdicts other than "agrees"
};

// ---- a robot study: the robot's own report (study.h), SI throughout (si.h) ----
// The soft floor of the study's [soft] nu_N_m, at the robot's gains.
struct RobotSoft {
  double nu_N_m = 0.0, nu = 0.0;  // the floor's rolling resistance, N m and in units of M g r
  SoftSummary run;                // from the soft-ground start (the paper's IC1), soft.tau long
  CycleSummary cycle;             // the stick-slip cycle, where the run has one (noise: none)
};
struct RobotSection {
  PhysicalRobot robot;
  Preset preset = Preset::kPhysical;
  double zeta = 0.0, rho = 0.0;
  double time_scale = 0.0, torque_unit = 0.0;  // T s, U N m (SiUnits)
  double k1_threshold = 0.0;                   // flat PD: the upright is stable iff k1 > k1*
  GainSource source = GainSource::kTuned;
  Gains gains;                      // dimensionless, as run
  SiGains si;                       // the same in SI
  std::optional<TuneSummary> tuned;  // kTuned: the decay tuning that gave them
  std::array<double, 2> tune_k1{};   // kTuned: the box of k1 (the study's, or [k1*, 4 k1*])
  Linearization linearization;      // flat, at the gains (PD or PID)
  PidConditions conditions;         // Routh-Hurwitz at the gains
  bool stable = false;              // the linearization's spectral abscissa < 0
  BasinSummary basin;               // flat, at the gains, in the report's window
  MapSummary map;                   // (k2, k3) at the gains' k1
  std::optional<RobotSoft> soft;    // where the study gives soft.nu_N_m
  // [identify]: the fit of the model (preset, the floor where given) at the study's [controller]
  // to the logs (their file names, as the study gives them).
  std::vector<std::string> identify_logs;
  std::optional<IdentifySummary> identified;
};

// ---- the digital loop (issue 27): the longest sample period and the largest delay ----
// One gain set's sampled loop at the equilibrium near upright, flat ground (digital.h).
struct DigitalCase {
  std::string name;                 // "PD", "PID", or "robot"
  Gains gains;                      // dimensionless, as run
  StabilityBound t_max_r0, t_max_r1;  // SamplePeriodMax with R = 0 and R = 1
  DelayMargin margin;               // the continuous loop's
  // At the section's sample period (where it has one): the loop with no delay and D_max.
  std::optional<DigitalLoop> loop;
  std::optional<StabilityBound> d_max;
};
struct DigitalSection {
  Preset preset = Preset::kPaper;
  std::vector<DigitalCase> cases;        // paper: PD (phase_plane) and PID (pid.gains); robot: its own
  std::optional<double> sample_period;   // tau: the study's [digital], or a robot's default
  double time_scale = 0.0;               // a robot's s per tau; 0: the paper's, dimensionless
  MapSummary map;                        // (T, D) of the first case
  double map_t_hi = 0.0, map_d_hi = 0.0;  // its axes' upper ends, tau
  // A robot study's (empty for the paper's): the basin's caught area on a coarse grid of the robot
  // section's window against the sample period (R = 0; T = 0 first, the continuous loop), where its
  // gains stabilise the upright; and one run from a small tilt, continuous and sampled at
  // sample_period, at the same instants.
  std::vector<double> caught_periods, caught_areas;  // tau; the caught area in tau units
  int caught_points = 0;                             // the grid's side
  std::vector<double> run_tau, run_alpha, run_alpha_sampled, run_command;  // the held h
};

struct StudyResults {
  Study study;  // as run
  std::optional<RobotSection> robot;  // a robot study's own section
  ModelSection model;
  FlatSection flat;
  InclineSection incline;
  PidSection pid;
  std::optional<DigitalSection> digital;  // the digital loop's section (both kinds of study)
  std::optional<SoftSection> soft;  // computed by ComputeStudy with the paper's sections
  ComparedSection compared;
  std::optional<TuningSection> tuning;  // when the study's [tuning] is enabled
  ContinuationSection continuation;
  ErrataSection errata;
  std::vector<Claim> claims;
};

// Every section of the report, in order; progress counts the sections done (of total).
StudyResults ComputeStudy(const Study& study, int threads = 0,
                          const ProgressCallback& progress = {});
// The model section alone (what claims read of it).
ModelSection ComputeModelSection(const Study& study);

// The report's key numbers, in the order of key-numbers.csv (each a field of the results).
std::vector<std::pair<std::string, double>> KeyNumbers(const StudyResults& results);

}  // namespace wip

// Private to lib/src/report/: what the report's computation, renderers and file handling share.
#pragma once

#include <complex>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wip/io.h"
#include "wip/report.h"
#include "wip/study_results.h"
#include "wip/text_template.h"

namespace wip::report {

// The report's numerical settings that no study key sets: the library's defaults for the report.
inline constexpr double kRtol = 1e-10;  // every rk78 run of a figure
inline constexpr double kAtol = 1e-12;
// pgfplots keeps every point in TeX's memory: a few thousand per plot.
inline constexpr double kPlotDt = 0.1;
inline constexpr double kPortraitFall = 1.6;  // the portrait's fall angle, just past the axes
inline constexpr int kCurveIntervals = 400;   // of each graphical curve and level set
inline constexpr double kCurveFrom = -1.5;    // the graphical curves span [-1.5, 1.5] in alpha
inline constexpr double kCurveWidth = 3.0;
inline constexpr double kLevelFrom = -1.55;   // the level sets span [-1.55, 1.55]: |alpha| < pi/2
inline constexpr double kLevelWidth = 3.1;
inline constexpr double kInsideLoop = 0.95;   // the caught run starts at 0.95 alpha'_max
inline constexpr double kPidTilt = 0.05;      // each Routh-Hurwitz row's nonlinear run starts here
inline constexpr double kPidCaughtRadius = 1e-6;
inline constexpr double kMapCap = 0.5;       // the map's spectral abscissa is plotted up to this
// Steps of each soft-ground run at most: the paper study's longest (PID, tau 4000) takes 4400;
// where the explicit engine's stability limit makes the flow stiff (zeta 1e-3 with rho 1e3:
// 1.2e5 steps a unit of tau, c_a k2 = 4e5) a run stops here, in about a second, as max_steps, and
// the claims on it say that it ended early (issue 30: the report ran past 240 s there).
inline constexpr long kSoftRunMaxSteps = 2'000'000;
inline constexpr double kSoftPdTau = 200.0;  // the PD run on soft ground
inline constexpr double kSoftPdDt = 0.25;
inline constexpr double kFitFrom = 100.0;    // beta is fitted on [kFitFrom, kSoftPdTau]
inline constexpr double kZoomAfter = 15.0;   // the zoom runs to the first switch plus this ...
inline constexpr double kZoomBefore = 10.0;  // ... and shows from the first stick entry less this
inline constexpr double kZoomDt = 0.05;
inline constexpr double kSoftPidDt = 1.0;       // the plotted PID run on soft ground
inline constexpr double kCycleDt = 0.5;         // the plotted limit cycle
inline constexpr int kDerivationStates = 200;   // random states of each derivation's checks
// Continuation: the fold curve starts on the k1 branch at the slope kFoldEps, the Hopf curve at
// kHopfEps (both continue to the mirror slope); the second cycle branch runs on the incline
// kCycleEps, past the paper preset's generalised Hopf point (eps ~ 0.2355 at k1 = 1.5), where
// its Hopf point is supercritical; the stick-slip cycle is continued in nu up to kNuTo times the
// study's nu_pid (the paper's cycle is lost near nu = 0.919). The k1 range of the curves is [kK1From, kK1To] times the study's k1.
inline constexpr double kFoldEps = 0.8;
inline constexpr double kHopfEps = 0.5;
inline constexpr double kCycleEps = 0.4;
inline constexpr double kNuTo = 9.0;
inline constexpr double kK1From = 2.0;
inline constexpr double kK1To = 1.0 / 3.0;
// The arclength step of the report's continuation runs: a hundred or so points a branch, which
// pgfplots holds in TeX's memory with the rest of the report.
inline constexpr double kContinuationStep = 0.1;
inline constexpr double kStickSlipStep = 0.02;  // the stick-slip period changes slowly with nu
// A robot study's section: the basin grid's points a side (pgfplots holds them in TeX's memory)
// and, when it tunes without a tuning.k1_range, the k1 box [k1*, kRobotTuneK1Span k1*].
inline constexpr int kRobotBasinPoints = 61;
inline constexpr double kRobotTuneK1Span = 4.0;
inline constexpr int kContinuationPoints = 400;  // a branch that crawls (a period growing without
                                                  // bound) stops here

// A PD or PID controller with the given gains, no limits.
inline Controller Pd(double k1, double k2, double k3 = 0.0, double h0 = 0.0) {
  Controller c;
  c.gains = {k1, k2, k3, h0};
  return c;
}
// The initial state of every soft-ground PID run (the paper's IC1 with beta' = 0), and of the PD
// run (beta' = 0.1).
inline State SoftPidStart() { return {-0.1, -0.1, 0.0, 0.0, 0.0}; }
inline State SoftPdStart() { return {-0.1, -0.1, 0.0, 0.1, 0.0}; }

// Shared by the computations and the renderers (shared.cc). The equilibria of a search, its
// certified roots and undecided cells counted (certify.h).
std::vector<Equilibrium> CountedEquilibria(const Model& model, const Controller& controller,
                                           Certification* certification);
// The i-th point of a curve on [lo, lo + width], kCurveIntervals intervals.
double CurvePoint(double lo, double width, int i);
// A reduced-model rk78 run of a figure, to tau_end.
SimulateOptions FigureRun(double tau_end);

// The sections' computations (compute_*.cc), in the report's order.
FlatSection ComputeFlat(const Study& study);
InclineSection ComputeIncline(const Study& study);
PidSection ComputePid(const Study& study, int threads);
SoftSection ComputeSoft(const Study& study, int threads);
ComparedSection ComputeCompared(const Study& study, const PidSection& pid, const SoftSection& soft,
                                int threads);
std::optional<TuningSection> ComputeTuning(const Study& study);
// The study's tuning (its seed, evaluations and k2, k3 boxes) for `objective`, k1 in `k1_box`.
TuneOptions StudyTuneOptions(const Study& study, TuneObjective objective,
                             const std::array<double, 2>& k1_box);
ContinuationSection ComputeContinuation(const Study& study);
ErrataSection ComputeErrata();
RobotSection ComputeRobot(const Study& study, int threads);

// Labels that a CSV and the LaTeX share.
std::string_view StabilityLabel(bool stable);  // stable, unstable
std::string_view FateLabel(Termination fate);  // converges, diverges (falls), undecided
std::string Short(double v);           // "%g" with the exponent's leading zero dropped (1e-5)
std::string Clean(std::string text);   // CSV text: a comma as ';'
void AddPhaseCurve(const SeparatrixSummary& s, CsvTable* t);  // rows (alpha, alpha')
// The LaTeX's numbers (shared.cc); the words are in the templates.
std::string Number(std::string_view block, const TemplateValues& values = {});  // document.tex's
std::string M(double v, int digits = 10);  // math mode, 10 significant digits, 10^e exponents
std::string N(double v, int digits = 10);  // the same in text: inline mathematics
std::string Complex(const std::complex<double>& z);  // real, or a +- bi with 8 digits
std::string PresetTex(Preset p);
std::string Text(std::string_view s);      // TexText
std::string G(double v);                   // "%g"
std::string UnitText(const std::string& unit);  // a quantity's unit in text ("1": none)
// The table of the PID cycle on soft ground (soft-cycle-summary.csv and its LaTeX table).
std::vector<std::pair<std::string, double>> CycleQuantities(const SoftSection& soft);

// A robot study's tables (render_csv.cc), which its CSVs and its LaTeX share: a quantity, its value
// and its unit ("1": dimensionless), converted by SiUnits.
struct RobotQuantity {
  std::string name;
  double value = 0.0;
  std::string unit;
};
std::vector<RobotQuantity> RobotParameters(const RobotSection& robot);  // robot.csv
std::vector<RobotQuantity> RobotStability(const RobotSection& robot);   // robot-stability.csv
std::vector<RobotQuantity> RobotSoftQuantities(const RobotSection& robot);  // robot-soft-summary.csv
// [identify]'s estimates (robot-identify.csv): in the model's units, and in SI where the estimate
// has a unit (nu, the gains, h0); and the fit's residual RMS and whiteness (robot-identify-fit.csv).
struct RobotEstimate {
  std::string name;
  double value = 0.0;
  std::optional<double> std;
  std::optional<double> in_si, in_si_std;  // (si_value is a macro of signal.h)
  std::string si_unit;
};
std::vector<RobotEstimate> RobotEstimates(const RobotSection& robot);
std::vector<RobotQuantity> RobotFitQuantities(const RobotSection& robot);
// The command line that computes a part of the robot's section: `wip SUB` with the robot's model
// and gains (and its limits where `limits`), then `extra`.
std::string RobotCommand(const RobotSection& robot, const std::string& sub, bool limits,
                         const std::string& extra);
// Those of its basin, its (k2, k3) map and its run on the soft floor.
std::string RobotBasinCommand(const RobotSection& robot);
std::string RobotMapCommand(const RobotSection& robot);
std::string RobotSoftCommand(const RobotSection& robot, const Study& study);

// The study file's name, as the report's files print it: one line (a control character, which a
// file name may hold, is '?'), so no name can add a line to a CSV, a comment or the manifest.
std::string StudyFileName(const Study& study);
// "wip VERSION report: study FILE; zeta Z, rho R; WHAT": the first line of every file.
std::string Provenance(const Study& study, const std::string& what);

// The renderers: every CSV of the report in the order written, key-numbers.csv last, and
// report.tex.
std::vector<std::pair<std::string, CsvTable>> ReportTables(const StudyResults& results);
std::string ReportLatex(const StudyResults& results);
// A robot study's section (render_robot.cc): its CSVs, appended to `tables`, and its LaTeX.
void RobotTables(const StudyResults& results,
                 std::vector<std::pair<std::string, CsvTable>>* tables);
std::string RobotLatex(const StudyResults& results);
// The robot's key numbers, SI (their names carry the unit), first in key-numbers.csv.
std::vector<std::pair<std::string, double>> RobotKeyNumbers(const RobotSection& robot);

// The report's directory (files.cc): absolute, a symlink followed; refuses the current
// directory, one holding it, and the root.
std::filesystem::path ReportTarget(const std::string& out_dir);
// The hidden directory beside `target` that a report is built in: .NAME.wip-new.PID.
std::filesystem::path StagingDirectory(const std::filesystem::path& target);
// Throws unless `dir` holds only regular files its manifest lists (and the manifest).
void RequireOnlyReportFiles(const std::filesystem::path& dir, const std::string& out_dir);
// Writes the manifest of `files` (itself appended) into dir.
void WriteManifest(const std::filesystem::path& dir, const Study& study,
                   std::vector<std::string>* files);
// Moves the finished report in `staged` to `target`, replacing a previous report only once the
// new one is whole (and judging it again: a file may have appeared during the run).
void MoveReportIntoPlace(const std::filesystem::path& staged, const std::filesystem::path& target,
                         const std::string& out_dir);

// pdflatex on dir/report.tex (pdflatex.cc) in a private build directory, for `seconds` at most;
// on success report.pdf moves into dir (its name appended to files).
struct PdfBuild {
  PdfStatus status = PdfStatus::kNotRequested;  // kBuilt, kNoTex, kFailed or kTimedOut once run
  std::string message;  // why no PDF: one line, pdflatex's first error where it gave one
  LatexLog log;
};
PdfBuild BuildReportPdf(const std::filesystem::path& dir, std::vector<std::string>* files,
                        double seconds);

}  // namespace wip::report

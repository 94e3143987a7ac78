// Private to lib/src/report/: what the report's sections (sections.h), its file handling and its
// typesetting share: the numerical settings, the study file's name, the directory and pdflatex.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wip/io.h"
#include "wip/report.h"
#include "wip/study_results.h"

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

// The study file's name, as the report's files print it: one line (a control character, which a
// file name may hold, is '?'), so no name can add a line to a CSV, a comment or the manifest.
std::string StudyFileName(const Study& study);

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

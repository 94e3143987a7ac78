// Private to lib/src/report/: the report's sections, one file a section under sections/ with its
// computation, its CSV tables and its LaTeX; the report (report.cc) is a loop over their list.
// Adding a section touches its file, its template (reports/templates/) and the list.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "report_internal.h"
#include "wip/text_template.h"

namespace wip::report {

using Tables = std::vector<std::pair<std::string, CsvTable>>;  // a CSV's file name and table
using KeyNumberList = std::vector<std::pair<std::string, double>>;

// A section of the report. `compute` fills its field of the results (it may read the sections
// before it and the study, results->study); `tables` appends its CSVs in the order written,
// `latex` returns its part of report.tex and `key_numbers` appends its rows of key-numbers.csv.
struct Section {
  std::string_view name;  // its file, sections/NAME.cc
  bool (*included)(const Study& study);  // whether the study has the section
  void (*compute)(StudyResults* results, int threads);
  void (*tables)(const StudyResults& results, Tables* out);
  std::string (*latex)(const StudyResults& results);
  void (*key_numbers)(const StudyResults& results, KeyNumberList* out);
};

// Each file's section (sections/NAME.cc).
extern const Section kRobotSection;
extern const Section kModelSection;
extern const Section kFlatSection;
extern const Section kInclineSection;
extern const Section kPidSection;
extern const Section kDigitalSection;
extern const Section kSoftSection;
extern const Section kComparedSection;
extern const Section kTuningSection;
extern const Section kContinuationSection;
extern const Section kErrataSection;
extern const Section kClaimsSection;

// The sections in the report's order (report.cc): computed, written and typeset in this order.
const std::vector<const Section*>& ReportSections();

// The two kinds of study: a robot study's own section; the paper's sections (the default study,
// or a robot study that asks for them).
inline bool RobotStudy(const Study& study) { return study.robot.has_value(); }
inline bool PaperStudy(const Study& study) { return study.PaperSections(); }
// A section with no key numbers.
inline void NoKeyNumbers(const StudyResults&, KeyNumberList*) {}

// ---- shared by the sections' computations (shared.cc) ----
// The equilibria of a search, its certified roots and undecided cells counted (certify.h).
std::vector<Equilibrium> CountedEquilibria(const Model& model, const Controller& controller,
                                           Certification* certification);
// The i-th point of a curve on [lo, lo + width], kCurveIntervals intervals.
double CurvePoint(double lo, double width, int i);
// A reduced-model rk78 run of a figure, to tau_end.
SimulateOptions FigureRun(double tau_end);

// ---- shared by the sections' CSVs (shared.cc) ----
// Labels that a CSV and the LaTeX share.
std::string_view StabilityLabel(bool stable);  // stable, unstable
std::string_view FateLabel(Termination fate);  // converges, diverges (falls), undecided
// "wip VERSION report: study FILE; zeta Z, rho R; WHAT": the first line of every file.
std::string Provenance(const Study& study, const std::string& what);
std::string Short(double v);           // "%g" with the exponent's leading zero dropped (1e-5)
std::string Clean(std::string text);   // CSV text: a comma as ';'
void AddPhaseCurve(const SeparatrixSummary& s, CsvTable* t);  // rows (alpha, alpha')

// ---- shared by the sections' LaTeX (shared.cc): the numbers; the words are in the templates ----
std::string Number(std::string_view block, const TemplateValues& values = {});  // document.tex's
std::string M(double v, int digits = 10);  // math mode, 10 significant digits, 10^e exponents
std::string N(double v, int digits = 10);  // the same in text: inline mathematics
std::string Complex(const std::complex<double>& z);  // real, or a +- bi with 8 digits
std::string PresetTex(Preset p);
std::string Text(std::string_view s);      // TexText
std::string G(double v);                   // "%g"
std::string UnitText(const std::string& unit);  // a quantity's unit in text ("1": none)

// ---- what one section reads of another's file ----
// The study's tuning (its seed, evaluations and k2, k3 boxes) for `objective`, k1 in `k1_box`
// (tuning.cc; the robot's tuned gains too).
TuneOptions StudyTuneOptions(const Study& study, TuneObjective objective,
                             const std::array<double, 2>& k1_box);

// The robot's section in three files: robot.cc (the robot, its gains on rigid ground),
// robot_identify.cc ([identify]'s fit) and robot_soft.cc (its soft floor). Its tables, which its
// CSVs, LaTeX and key numbers share: a quantity, its value and its unit ("1": dimensionless),
// converted by SiUnits.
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
// The robot's parts: [identify]'s fit (robot_identify.cc) and the run on its soft floor
// (robot_soft.cc), computed into `s`; each part's CSVs appended to `out`; its LaTeX.
void IdentifyRobot(const Study& study, const SiUnits& si, const Model& model, const Gains& gains,
                   RobotSection* s);
void RobotFloor(const Study& study, const Controller& controller, int threads, RobotSection* s);
void RobotIdentifyTables(const StudyResults& results, Tables* out);
void RobotSoftTables(const StudyResults& results, Tables* out);
std::string RobotIdentifyLatex(const RobotSection& robot);
std::string RobotSoftLatex(const Study& study, const RobotSection& robot, const SiUnits& si);
// A `quantity, value, unit` CSV of the robot's, appended to `out`.
void AddRobotQuantities(const Study& study, const std::string& file,
                        const std::vector<RobotQuantity>& rows, const std::string& what,
                        Tables* out);

}  // namespace wip::report

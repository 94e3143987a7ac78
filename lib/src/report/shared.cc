// What the report's sections (sections/*.cc) share: the labels and provenance of their CSVs, the
// numbers of their LaTeX, and the equilibrium searches and figure runs of their computations.
#include <algorithm>
#include <cmath>
#include <complex>

#include <fmt/format.h>

#include "sections.h"
#include "wip/text_template.h"
#include "wip/version.h"

namespace wip::report {

// ---- computation ----
std::vector<Equilibrium> CountedEquilibria(const Model& model, const Controller& controller,
                                           Certification* certification) {
  const EquilibriaSummary s = FindEquilibria(model, controller);
  certification->certified_roots += std::count_if(
      s.equilibria.begin(), s.equilibria.end(), [](const Equilibrium& e) { return e.certified; });
  certification->undecided_cells += static_cast<long>(s.undecided.size());
  return s.equilibria;
}

// The points of a curve on [lo, lo + width], kCurveIntervals intervals.
double CurvePoint(double lo, double width, int i) { return lo + width * i / kCurveIntervals; }

// A reduced-model rk78 run of a figure.
SimulateOptions FigureRun(double tau_end) {
  SimulateOptions so;
  so.method = Method::kRk78;
  so.rtol = kRtol;
  so.atol = kAtol;
  so.equations = Equations::kReduced;
  so.tau_end = tau_end;
  so.dt_out = kPlotDt;
  return so;
}

// ---- CSV ----
std::string_view StabilityLabel(bool stable) { return stable ? "stable" : "unstable"; }

std::string_view FateLabel(Termination fate) {
  return fate == Termination::kCaught ? "converges"
         : fate == Termination::kFell ? "diverges (falls)"
                                      : "undecided";
}

std::string Provenance(const Study& study, const std::string& what) {
  const Params params = study.params();
  return fmt::format("wip {} report: study {}; zeta {:g}, rho {:g}; {}", LibraryVersion(),
                     StudyFileName(study), params.zeta(), params.rho(), what);
}

// A number as provenance prints it: "%g" with the exponent's leading zero dropped (1e-5).
std::string Short(double v) {
  std::string s = fmt::format("{:g}", v);
  const auto e = s.find("e-0");
  if (e != std::string::npos) s.erase(e + 2, 1);
  return s;
}

// CSV text: a comma would start a new cell.
std::string Clean(std::string text) {
  std::replace(text.begin(), text.end(), ',', ';');
  return text;
}

// A separatrix's curve as rows (alpha, alpha').
void AddPhaseCurve(const SeparatrixSummary& s, CsvTable* t) {
  for (const auto& q : s.curve) t->AddRow({q[0], q[1]});
}

// ---- LaTeX ----
// A block of document.tex: the numbers' LaTeX.
std::string Number(std::string_view block, const TemplateValues& values) {
  return ReportTemplate("document", block, values);
}

// A number for math mode with 10 (or `digits`) significant digits, an exponent as a power of ten.
std::string M(double v, int digits) {
  if (std::isnan(v)) return Number("no_number");
  if (std::isinf(v)) return Number(v > 0 ? "infinity" : "minus_infinity");
  const std::string s = fmt::format("{:.{}g}", v, digits);
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  return Number("power_of_ten", {{"mantissa", s.substr(0, e)},
                                 {"exponent", std::to_string(std::stoi(s.substr(e + 1)))}});
}

// The same number in text: inline mathematics (NaN stays text).
std::string N(double v, int digits) {
  return std::isnan(v) ? M(v) : Number("inline_math", {{"math", M(v, digits)}});
}

// A complex root: real, or a +- bi with 8 digits.
std::string Complex(const std::complex<double>& z) {
  if (std::fabs(z.imag()) < 1e-14) return N(z.real(), 8);
  const std::string math = Number("complex", {{"re", fmt::format("{:.8g}", z.real())},
                                              {"sign", z.imag() < 0 ? "-" : "+"},
                                              {"im", fmt::format("{:.8g}", std::fabs(z.imag()))}});
  return Number("inline_math", {{"math", math}});
}

// A preset's name as the document typesets it.
std::string PresetTex(Preset p) {
  return ReportTemplate("document", "preset", {{"name", std::string(ToString(p))}});
}

// Text for LaTeX, escaped (io.h TexText).
std::string Text(std::string_view s) { return TexText(std::string(s)); }

// A number as "%g" (a table's heading, a plot's axis).
std::string G(double v) { return fmt::format("{:g}", v); }

// A quantity's unit in text ("1": none).
std::string UnitText(const std::string& unit) { return unit == "1" ? "" : Text(unit); }

}  // namespace wip::report

// The report's section 5, the incline: the graphical solution of the stationary-point equation,
// each preset's smaller loop against eps with its fold, the main preset's loops at the study's eps
// and a run caught from inside; computed, written to incline-*.csv and typeset into incline.tex.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "report/sections.h"
#include "wip/dynamics.h"

namespace wip::report {

namespace {

// Same value and sign: the eps of the study is one of the eps table's.
bool SameEps(double a, double b) { return a == b && std::signbit(a) == std::signbit(b); }

// Section 5: the graphical solution k1 alpha = N / (2 f) with its crossings, the loops of every
// preset against eps with the fold, the main preset's loops at the study's eps and a caught run.
InclineSection ComputeIncline(const Study& study) {
  const Params params = study.params();
  const Preset p = study.presets.front();
  const double g = GainScale(p, params.rho());
  const Model m(params, p, Incline{study.eps});
  InclineSection s;
  const Flow flow = Flow::Of(m, ControllerWith(Gains{}));
  for (int i = 0; i <= kCurveIntervals; ++i) {
    const double a = CurvePoint(kCurveFrom, kCurveWidth, i);
    s.alpha.push_back(a);
    s.curve.push_back(StationaryCurve(flow, a));
  }
  for (double k1 : study.k1_graphical) {
    GraphicalLine line;
    line.k1 = k1 * g;
    for (double a : s.alpha) line.values.push_back(k1 * g * a);
    line.crossings = CountedEquilibria(m, Pd(line.k1, 0.0), &s.certification);
    s.lines.push_back(line);
  }
  for (Preset q : study.presets) {
    InclinePreset ip;
    ip.preset = q;
    ip.k1 = study.k1 * GainScale(q, params.rho());
    const Gains conservative = Pd(ip.k1, 0.0).gains;
    bool listed = false;
    for (double e : study.eps_table) {
      ip.by_eps.push_back(TraceSeparatrix(Model(params, q, Incline{e}), conservative));
      if (!listed && SameEps(e, study.eps)) {
        ip.at_eps = ip.by_eps.back();
        listed = true;
      }
    }
    if (!listed) ip.at_eps = TraceSeparatrix(Model(params, q, Incline{study.eps}), conservative);
    ip.eps_folds = FindThresholdFolds(Model(params, q), conservative).eps;
    s.presets.push_back(ip);
  }
  // The main preset's loops at the study's eps, and a damped run caught from inside the loop.
  const SeparatrixSummary& loop = s.presets.front().at_eps;
  s.k2 = study.k2 * g;
  const Controller damped = Pd(study.k1 * g, s.k2);
  for (const SeparatrixLoop& l : loop.loops) {
    if (l.bounds_region) continue;
    LevelSetCurve curve;
    for (int i = 0; i <= kCurveIntervals; ++i) {
      const double a = CurvePoint(kLevelFrom, kLevelWidth, i);
      curve.alpha.push_back(a);
      curve.speed.push_back(LevelSetSpeed(m, damped.gains, l.level, a));
    }
    s.other_saddles.push_back(curve);
  }
  if (loop.found()) {
    State s0;
    s0.alpha = loop.center;
    s0.alpha_dot = kInsideLoop * loop.alpha_dot_max;
    s.caught = Simulate(m, damped, s0, FigureRun(study.caught_tau)).trajectory;
  }
  s.k1_folds = FindThresholdFolds(m, Pd(1.0, 0.0).gains).k1;
  // The claims' loop is the paper preset's (scale 1), traced above where the study lists it.
  const auto paper = std::find_if(s.presets.begin(), s.presets.end(), [](const InclinePreset& ip) {
    return ip.preset == Preset::kPaper;
  });
  s.paper_loop = paper != s.presets.end()
                     ? paper->at_eps
                     : TraceSeparatrix(Model(params, Preset::kPaper, Incline{study.eps}),
                                       Pd(study.k1, 0.0).gains);
  return s;
}

void Compute(StudyResults* r, int) { r->incline = ComputeIncline(r->study); }

// incline-graphical.csv, -loop, -other-saddle, -caught and -area.
void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const InclineSection& s = r.incline;
  const InclinePreset& main = s.presets.front();
  const std::string preset(ToString(main.preset));
  std::vector<std::string> cols = {"alpha", "rhs"};
  for (size_t i = 0; i < s.lines.size(); ++i) cols.push_back(fmt::format("line{}", i));
  CsvTable gr(cols, {Provenance(st, fmt::format("incline stationary-point equation, preset {}, eps "
                                                "{:g}: k1 alpha = N/(2f)",
                                                preset, st.eps))});
  for (size_t i = 0; i < s.alpha.size(); ++i) {
    std::vector<double> row = {s.alpha[i], s.curve[i]};
    for (const GraphicalLine& line : s.lines) row.push_back(line.values[i]);
    gr.AddRow(row);
  }
  out->push_back({"incline-graphical.csv", gr});
  CsvTable loop(
      {"alpha", "alpha_dot"},
      {Provenance(st, fmt::format("incline smaller homoclinic loop, preset {}, eps {:g}, k1 {:g}",
                                  preset, st.eps, main.k1))});
  AddPhaseCurve(main.at_eps, &loop);
  out->push_back({"incline-loop.csv", loop});
  CsvTable other({"alpha", "alpha_dot"},
                 {Provenance(st, "level set of the other saddle within |alpha| < pi/2")});
  for (const LevelSetCurve& c : s.other_saddles) {
    for (double sign : {1.0, -1.0}) {  // the upper branch, then the lower
      for (size_t i = 0; i < c.alpha.size(); ++i) {
        other.AddRow({c.alpha[i], c.speed[i] >= 0 ? sign * c.speed[i] : NAN});
      }
      other.AddRow({NAN, NAN});
    }
  }
  out->push_back({"incline-other-saddle.csv", other});
  CsvTable caught(
      {"tau", "alpha", "alpha_dot"},
      {Provenance(st, fmt::format("caught trajectory, k2 {:g}, from inside the loop", s.k2))});
  for (const Sample& q : s.caught) caught.AddRow({q.tau, q.state.alpha, q.state.alpha_dot});
  out->push_back({"incline-caught.csv", caught});
  CsvTable area({"preset", "eps", "kind", "area", "level", "alpha_dot_max"},
                {Provenance(st, fmt::format("smaller-loop area against eps at k1 = {:g} (x 1/rho "
                                            "for physical)",
                                            st.k1))});
  for (const InclinePreset& ip : s.presets) {
    for (size_t i = 0; i < st.eps_table.size(); ++i) {
      const SeparatrixSummary& l = ip.by_eps[i];
      area.AddTextRow({std::string(ToString(ip.preset)), FormatNumber(st.eps_table[i]),
                       std::string(ToString(l.kind)), FormatNumber(l.area), FormatNumber(l.level),
                       FormatNumber(l.alpha_dot_max)});
    }
  }
  out->push_back({"incline-area.csv", area});
}

std::string Latex(const StudyResults& r) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("incline", block, v);
  };
  const InclineSection& s = r.incline;
  std::string lines, counts;
  for (size_t i = 0; i < s.lines.size(); ++i) {
    const GraphicalLine& line = s.lines[i];
    lines += T("graphical_line", {{"index", std::to_string(i)}});
    std::string roots;
    for (const Equilibrium& e : line.crossings) {
      roots += T("crossing_root", {{"alpha", N(e.alpha, 8)}});
    }
    if (i > 0) counts += T("crossings_separator");
    counts +=
        T(line.crossings.size() == 1 ? "crossings_one" : "crossings_many",
          {{"k1", M(line.k1)}, {"count", std::to_string(line.crossings.size())}, {"roots", roots}});
  }
  std::string columns, eps_cells, rows;
  for (double e : r.study.eps_table) {
    columns += T("area_column");
    eps_cells += T("area_eps_cell", {{"eps", G(e)}});
  }
  for (const InclinePreset& ip : s.presets) {
    std::string cells;
    for (const SeparatrixSummary& l : ip.by_eps) {
      cells += T("area_cell", {{"area", l.found() ? N(l.area, 8) : T("no_loop")}});
    }
    const std::string fold =
        ip.eps_folds.empty() ? T("no_fold") : N(ip.eps_folds.front().parameter);
    rows += T("area_row", {{"preset", PresetTex(ip.preset)}, {"cells", cells}, {"fold", fold}});
  }
  const std::string k1_fold = s.k1_folds.empty()
                                  ? ""
                                  : T("k1_fold", {{"k1", M(s.k1_folds.front().parameter)},
                                                  {"alpha", M(s.k1_folds.front().alpha)}});
  const SeparatrixSummary& loop = s.presets.front().at_eps;
  return T("section", {{"lines", lines},
                       {"eps", M(r.study.eps)},
                       {"preset", PresetTex(s.presets.front().preset)},
                       {"counts", counts},
                       {"area", N(loop.area)},
                       {"level", N(loop.level)},
                       {"k2", M(s.k2)},
                       {"columns", columns},
                       {"eps_cells", eps_cells},
                       {"rows", rows},
                       {"k1_fold", k1_fold}});
}

// The main preset's loop at the study's eps, the eps fold of physical-l and the k1 fold.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* out) {
  const SeparatrixSummary& loop = r.incline.presets.front().at_eps;
  out->push_back({"incline_loop_area", loop.area});
  out->push_back({"incline_loop_level", loop.level});
  for (const InclinePreset& ip : r.incline.presets) {
    if (ip.preset == Preset::kPhysicalL && !ip.eps_folds.empty()) {
      out->push_back({"eps_max_physical_l", ip.eps_folds.front().parameter});
    }
  }
  if (!r.incline.k1_folds.empty()) {
    out->push_back({"incline_k1_fold", r.incline.k1_folds.front().parameter});
  }
}

}  // namespace

const Section kInclineSection = {"incline", PaperStudy, Compute, WriteTables, Latex,
                                 AddKeyNumbers};

}  // namespace wip::report

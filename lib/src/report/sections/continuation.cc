// The report's section on continuation (study_results.h ContinuationSection): the Hopf point of
// the PID loop in k3 with its first Lyapunov coefficient, the fold and Hopf curves in (k1, eps),
// the cycles born at the Hopf points, and the stick-slip cycle in nu; computed, written to
// continuation-*.csv and typeset into continuation.tex.
#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "report/sections.h"
#include "wip/error.h"

namespace wip::report {
namespace {

// ---- computation ----
ContinuationOptions Range(Parameter p, double from, double to, ContinuationStart start) {
  ContinuationOptions o;
  o.parameter = p;
  o.from = from;
  o.to = to;
  o.start = start;
  o.max_step = kContinuationStep;
  o.max_points = kContinuationPoints;
  return o;
}

// A run that finds no starting point in its range (a study whose gains have no Hopf point, say)
// is reported as such, not as a failed report.
ContinuationRun Run(const std::function<Branch()>& run) {
  ContinuationRun r;
  try {
    r.branch = run();
    r.message = r.branch->message;
  } catch (const invalid_argument& e) {
    r.message = e.what();
  }
  return r;
}

ContinuationSection ComputeContinuation(const Study& study) {
  const Params params = study.params();
  ContinuationSection s;
  s.preset = study.presets.front();
  s.gains = study.pid_gains;
  const Gains pid{s.gains[0], s.gains[1], s.gains[2], 0.0};
  const Gains pd{study.k1, study.k2, 0.0, 0.0};
  s.k1_from = kK1From * study.k1;
  s.k1_to = kK1To * study.k1;
  s.fold_eps = kFoldEps;
  s.hopf_eps = kHopfEps;
  s.cycle_eps = kCycleEps;
  s.nu_to = kNuTo * study.nu_pid;
  const Model flat(params, s.preset);
  s.k3_bound = PidStabilityConditions(flat, pid).k3_max;
  // k3 from the study's to 2 (or twice the study's): the exact Hopf bound k2 (k1 S - zeta/2 - 1)
  // of the paper's gains is 0.372.
  const double k3_lo = s.gains[2], k3_hi = 2.0 * std::max(1.0, s.gains[2]);
  s.equilibria_k3 = Run([&] {
    return Continue(flat, pid, Range(Parameter::kK3, k3_lo, k3_hi, ContinuationStart::kEquilibrium));
  });
  s.cycles_flat = Run([&] {
    return Continue(flat, pid, Range(Parameter::kK3, k3_lo, k3_hi, ContinuationStart::kCycle));
  });
  s.cycles_incline = Run([&] {
    return Continue(Model(params, s.preset, Incline{s.cycle_eps}), pid,
                    Range(Parameter::kK3, k3_lo, k3_hi, ContinuationStart::kCycle));
  });
  // A curve in (k1, eps) from the first `start` point of the k1 branch at eps, to -eps.
  const auto curve = [&](ContinuationStart start, double eps, const Gains& gains) {
    return Run([&] {
      ContinuationOptions o = Range(Parameter::kK1, s.k1_from, s.k1_to, start);
      o.parameter2 = Parameter::kEps;
      o.from2 = eps;
      o.to2 = -eps;
      return Continue(Model(params, s.preset, Incline{eps}), gains, o);
    });
  };
  s.fold_curve = curve(ContinuationStart::kFold, s.fold_eps, pd);
  s.hopf_curve = curve(ContinuationStart::kHopf, s.hopf_eps, pid);
  const auto& sg = study.soft_pid_gains;
  s.stick_slip = Run([&] {
    ContinuationOptions o =
        Range(Parameter::kNu, study.nu_pid, s.nu_to, ContinuationStart::kStickSlip);
    o.max_step = kStickSlipStep;
    return Continue(Model(params, s.preset, Soft{study.nu_pid}), Gains{sg[0], sg[1], sg[2], 0.0}, o);
  });
  return s;
}

void Compute(StudyResults* r, int) { r->continuation = ComputeContinuation(r->study); }

// ---- CSV ----
// The continuation runs: each branch as `wip continue --out` writes it (an empty table with the
// branch's columns where the run found no starting point), and every special point.
void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const ContinuationSection& s = r.continuation;
  const auto table = [&](const std::string& file, const ContinuationRun& run, CurveKind curve,
                         Parameter p, std::optional<Parameter> p2, const std::string& what) {
    Branch empty;
    empty.curve = curve;
    empty.parameter = p;
    empty.parameter2 = p2;
    empty.pid = true;
    std::vector<std::string> provenance = {Provenance(st, what)};
    if (!run.branch) provenance.push_back("no branch: " + run.message);
    out->push_back({file, BranchTable(run.branch ? *run.branch : empty, provenance)});
  };
  table("continuation-fold-curve.csv", s.fold_curve, CurveKind::kFolds, Parameter::kK1,
        Parameter::kEps, fmt::format("PD fold curve in (k1, eps) from eps = {:g}", s.fold_eps));
  table("continuation-hopf-curve.csv", s.hopf_curve, CurveKind::kHopf, Parameter::kK1,
        Parameter::kEps, fmt::format("PID Hopf curve in (k1, eps) from eps = {:g}", s.hopf_eps));
  table("continuation-cycles-flat.csv", s.cycles_flat, CurveKind::kCycles, Parameter::kK3,
        std::nullopt, "cycles born at the flat Hopf point, continued in k3 by shooting");
  table("continuation-cycles-incline.csv", s.cycles_incline, CurveKind::kCycles, Parameter::kK3,
        std::nullopt, fmt::format("cycles born at the Hopf point on the incline eps = {:g}",
                                  s.cycle_eps));
  table("continuation-stick-slip.csv", s.stick_slip, CurveKind::kStickSlip, Parameter::kNu,
        std::nullopt, fmt::format("the stick-slip cycle continued in nu from {:g}", st.nu_pid));
  CsvTable sp({"run", "kind", "parameter", "value", "parameter2", "value2", "alpha", "A",
               "lyapunov_coefficient", "period", "note"},
              {Provenance(st, "the special points of the continuation runs")});
  const std::pair<const char*, const ContinuationRun*> runs[] = {
      {"equilibria_k3", &s.equilibria_k3}, {"fold_curve", &s.fold_curve},
      {"hopf_curve", &s.hopf_curve},       {"cycles_flat", &s.cycles_flat},
      {"cycles_incline", &s.cycles_incline}, {"stick_slip", &s.stick_slip}};
  for (const auto& [name, run] : runs) {
    if (!run->branch) continue;
    const Branch& b = *run->branch;
    for (const SpecialPoint& p : b.special_points) {
      sp.AddTextRow({name, std::string(ToString(p.kind)), std::string(ToString(b.parameter)),
                     FormatNumber(p.point.parameter),
                     b.parameter2 ? std::string(ToString(*b.parameter2)) : kNone,
                     p.point.parameter2 ? FormatNumber(*p.point.parameter2) : kNone,
                     FormatNumber(p.point.alpha), FormatNumber(p.point.A),
                     p.lyapunov_coefficient ? FormatNumber(*p.lyapunov_coefficient) : kNone,
                     p.point.period ? FormatNumber(*p.point.period) : kNone, Clean(p.note)});
    }
  }
  out->push_back({"continuation-special-points.csv", sp});
}

// ---- LaTeX ----
const SpecialPoint* FirstOf(const ContinuationRun& run, SpecialKind kind) {
  return run.branch ? FirstSpecialPoint(*run.branch, kind) : nullptr;
}

// A special point's kind in words: its name with spaces for underscores.
std::string KindText(SpecialKind kind) {
  std::string s(ToString(kind));
  std::replace(s.begin(), s.end(), '_', ' ');
  return Text(s);
}

// The runs of the section with their labels, in the special-point table's order.
std::vector<std::pair<std::string_view, const ContinuationRun*>> ContinuationRuns(
    const ContinuationSection& s) {
  return {{"PID equilibria in k3 (flat)", &s.equilibria_k3},
          {"fold curve (PD)", &s.fold_curve},
          {"Hopf curve (PID)", &s.hopf_curve},
          {"cycles (flat)", &s.cycles_flat},
          {"cycles (incline)", &s.cycles_incline},
          {"stick-slip cycle", &s.stick_slip}};
}

std::string Latex(const StudyResults& r) {
  const ContinuationSection& s = r.continuation;
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("continuation", block, v);
  };
  // Marks at the special points (ends excluded) of `runs`, x and y read from each point.
  const auto marks = [&](std::initializer_list<const ContinuationRun*> runs,
                         const std::function<std::pair<double, double>(const SpecialPoint&)>& at,
                         std::string* text) {
    std::string out;
    for (const ContinuationRun* run : runs) {
      if (!run->branch) continue;
      for (const SpecialPoint& p : run->branch->special_points) {
        if (p.kind == SpecialKind::kEnd) continue;
        const auto [x, y] = at(p);
        const std::string colour = p.kind == SpecialKind::kHopf ? "red" : "black";
        out += T("mark", {{"colour", colour}, {"x", fmt::format("{:.10g}", x)},
                          {"y", fmt::format("{:.10g}", y)}});
        if (!text->empty()) *text += T("mark_separator");
        *text += T("mark_text", {{"kind", KindText(p.kind)}, {"x", M(x, 6)}, {"y", M(y, 6)}});
      }
    }
    if (text->empty()) *text = T("no_marks");
    return out;
  };
  std::string curve_text, cycle_text;
  const std::string curve_marks = marks(
      {&s.fold_curve, &s.hopf_curve},
      [](const SpecialPoint& p) { return std::pair{p.point.parameter2.value_or(0.0), p.point.parameter}; },
      &curve_text);
  const std::string cycle_marks = marks(
      {&s.cycles_flat, &s.cycles_incline},
      [](const SpecialPoint& p) {
        return std::pair{p.point.parameter, p.point.amplitude ? p.point.amplitude->alpha : 0.0};
      },
      &cycle_text);
  // The sentence on a run's Hopf point (found: its k3, l1 and verdict, plus `extra`), or why none.
  const auto hopf_sentence = [&](const ContinuationRun& run, std::string_view found,
                                 std::string_view missing, const TemplateValues& common,
                                 const TemplateValues& extra) {
    TemplateValues v = common;
    const SpecialPoint* h = FirstOf(run, SpecialKind::kHopf);
    if (!h || !h->lyapunov_coefficient) {
      v.push_back({"message", Text(run.message)});
      return T(missing, v);
    }
    v.insert(v.end(), extra.begin(), extra.end());
    v.push_back({"k3_hopf", M(h->point.parameter)});
    v.push_back({"l1", M(*h->lyapunov_coefficient, 8)});
    v.push_back({"verdict", Text(HopfVerdict(*h->lyapunov_coefficient))});
    return T(found, v);
  };
  std::string fold_of_cycles;
  if (const SpecialPoint* f = FirstOf(s.cycles_incline, SpecialKind::kFoldOfCycles)) {
    fold_of_cycles = T("fold_of_cycles", {{"k3_fold", M(f->point.parameter)}});
  }
  const std::string incline =
      hopf_sentence(s.cycles_incline, "incline_sentence", "no_incline_hopf",
                    {{"eps", G(s.cycle_eps)}}, {{"fold_of_cycles", fold_of_cycles}});
  std::string stick_slip;
  if (s.stick_slip.branch && !s.stick_slip.branch->points.empty()) {
    std::string text;
    const std::string m = marks(
        {&s.stick_slip},
        [](const SpecialPoint& p) { return std::pair{p.point.parameter, p.point.period.value_or(0.0)}; },
        &text);
    stick_slip = T("stick_slip", {{"nu", G(r.study.nu_pid)}, {"marks", m}, {"marks_text", text}});
  } else {
    stick_slip = T("no_stick_slip", {{"nu", G(r.study.nu_pid)}, {"message", Text(s.stick_slip.message)}});
  }
  const auto name = [&](Parameter p) { return T("param_" + std::string(ToString(p))); };
  std::string rows;
  for (const auto& [label, run] : ContinuationRuns(s)) {
    if (!run->branch) continue;
    const Branch& b = *run->branch;
    for (const SpecialPoint& p : b.special_points) {
      const std::string where =
          b.parameter2 ? T("where2", {{"name", name(b.parameter)},
                                      {"value", M(p.point.parameter)},
                                      {"name2", name(*b.parameter2)},
                                      {"value2", M(*p.point.parameter2)}})
                       : T("where", {{"name", name(b.parameter)}, {"value", M(p.point.parameter)}});
      std::string detail;
      if (p.lyapunov_coefficient) {
        detail = T("lyapunov", {{"l1", M(*p.lyapunov_coefficient, 8)}});
      } else if (p.point.period) {
        detail = T("period", {{"period", M(*p.point.period)}});
      }
      rows += T("row", {{"run", Text(label)}, {"kind", KindText(p.kind)}, {"where", where},
                        {"detail", detail}});
    }
  }
  return T("section",
           {{"preset", PresetTex(s.preset)},
            {"k1", M(s.gains[0])},
            {"k2", M(s.gains[1])},
            {"k3", M(s.gains[2])},
            {"hopf_sentence", hopf_sentence(s.equilibria_k3, "hopf_sentence", "no_hopf", {},
                                             {{"k3_bound", M(s.k3_bound)}})},
            {"incline_sentence", incline},
            {"fold_eps", G(s.fold_eps)},
            {"k1_lo", G(std::min(s.k1_from, s.k1_to))},
            {"k1_hi", G(std::max(s.k1_from, s.k1_to))},
            {"curve_marks", curve_marks},
            {"curve_marks_text", curve_text},
            {"cycle_eps", G(s.cycle_eps)},
            {"cycle_marks", cycle_marks},
            {"cycle_marks_text", cycle_text},
            {"stick_slip", stick_slip},
            {"rows", rows}});
}

// The Hopf points in k3 (flat and incline) with their l1, the incline's fold of cycles, the cusp
// and the generalised Hopf point of the curves, and the stick-slip cycle's first period.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* out) {
  const ContinuationSection& cs = r.continuation;
  if (const SpecialPoint* h = FirstOf(cs.equilibria_k3, SpecialKind::kHopf)) {
    out->push_back({"continuation_hopf_k3", h->point.parameter});
    if (h->lyapunov_coefficient) out->push_back({"continuation_hopf_l1", *h->lyapunov_coefficient});
  }
  if (const SpecialPoint* h = FirstOf(cs.cycles_incline, SpecialKind::kHopf)) {
    out->push_back({"continuation_incline_hopf_k3", h->point.parameter});
    if (h->lyapunov_coefficient) {
      out->push_back({"continuation_incline_hopf_l1", *h->lyapunov_coefficient});
    }
  }
  if (const SpecialPoint* f = FirstOf(cs.cycles_incline, SpecialKind::kFoldOfCycles)) {
    out->push_back({"continuation_incline_fold_of_cycles_k3", f->point.parameter});
  }
  if (const SpecialPoint* c = FirstOf(cs.fold_curve, SpecialKind::kCusp)) {
    out->push_back({"continuation_cusp_k1", c->point.parameter});
  }
  if (const SpecialPoint* g = FirstOf(cs.hopf_curve, SpecialKind::kGeneralisedHopf)) {
    out->push_back({"continuation_generalised_hopf_k1", g->point.parameter});
    out->push_back({"continuation_generalised_hopf_eps", g->point.parameter2.value_or(NAN)});
  }
  if (cs.stick_slip.branch && !cs.stick_slip.branch->points.empty()) {
    const ContinuationPoint& p = cs.stick_slip.branch->points.front();
    if (p.period) out->push_back({"continuation_stick_slip_period", *p.period});
  }
}

}  // namespace

const Section kContinuationSection = {"continuation", PaperStudy, Compute, WriteTables, Latex,
                                      AddKeyNumbers};

}  // namespace wip::report

// report.tex, rendered from StudyResults into the templates of reports/templates/: the numbers
// are formatted here, every word and command of LaTeX is in the templates.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <filesystem>
#include <functional>

#include <fmt/format.h>

#include "report_internal.h"
#include "wip/text_template.h"

namespace wip::report {

namespace {

std::string ModelLatex(const StudyResults& r) {
  std::string rows;
  for (const PresetCoefficients& row : r.model.presets) {
    const Coefficients& k = row.coefficients;
    rows += ReportTemplate("model", "row",
                           {{"preset", PresetTex(row.preset)},
                            {"sigma", N(k.sigma)},
                            {"gamma", N(k.gamma)},
                            {"c_a", N(k.c_a)},
                            {"c_b", N(k.c_b)},
                            {"p", N(k.p)},
                            {"q", N(k.q)},
                            {"k1_threshold", N(row.k1_threshold)}});
  }
  return ReportTemplate("model", "section", {{"rows", rows}});
}

std::string FlatLatex(const StudyResults& r) {
  const Params params = r.study.params();
  std::string rows;
  for (const FlatPreset& f : r.flat.presets) {
    for (size_t i = 0; i < f.damped.size(); ++i) {
      const Equilibrium& e = f.damped[i];
      const std::string t0(i < f.conservative.size() ? ToString(f.conservative[i].type) : "");
      rows += ReportTemplate("flat", "equilibrium_row",
                             {{"preset", PresetTex(f.preset)},
                              {"k1", N(f.k1)},
                              {"alpha", N(e.alpha, 12)},
                              {"type_k2_0", Text(t0)},
                              {"type_k2", Text(ToString(e.type))},
                              {"energy", N(e.energy)}});
    }
  }
  const FlatPreset& main = r.flat.presets.front();
  return ReportTemplate("flat", "section",
                        {{"preset", PresetTex(main.preset)},
                         {"zeta", M(params.zeta())},
                         {"rho", M(params.rho())},
                         {"k1", M(main.k1)},
                         {"k2", M(main.k2)},
                         {"level", N(main.separatrix.level)},
                         {"area", N(main.separatrix.area)},
                         {"rows", rows}});
}

std::string InclineLatex(const StudyResults& r) {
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

std::string PidLatex(const StudyResults& r) {
  const PidSection& s = r.pid;
  const auto& pg = r.study.pid_gains;
  std::string rows;
  for (const PidRow& row : s.rows) {
    rows += ReportTemplate("pid", "row",
                           {{"k1", N(pg[0])},
                            {"k2", N(pg[1])},
                            {"k3", N(row.k3)},
                            {"exact", std::string(StabilityLabel(row.conditions.hurwitz))},
                            {"paper", std::string(StabilityLabel(row.conditions.paper_condition))},
                            {"spectral_abscissa", N(row.linearization.spectral_abscissa, 6)},
                            {"nonlinear", std::string(FateLabel(row.nonlinear))}});
  }
  const Linearization& l = s.linearization;
  const PidConditions& pc = s.conditions;
  return ReportTemplate("pid", "section",
                        {{"k1", M(pg[0])},
                         {"k2", M(pg[1])},
                         {"k3", M(pg[2])},
                         {"a2", M(l.coefficients[1])},
                         {"a1", M(l.coefficients[2])},
                         {"a0", M(l.coefficients[3])},
                         {"root1", Complex(l.roots[0])},
                         {"root2", Complex(l.roots[1])},
                         {"root3", Complex(l.roots[2])},
                         {"printed1", Complex(s.printed_roots[0])},
                         {"printed2", Complex(s.printed_roots[1])},
                         {"printed3", Complex(s.printed_roots[2])},
                         {"k3_max", M(pc.k3_max)},
                         {"paper_k3_max", M(pc.paper_k3_max)},
                         {"rows", rows},
                         {"k2_max", fmt::format("{}", r.study.map_k2_max)},
                         {"k3_max_map", fmt::format("{}", r.study.map_k3_max)},
                         {"points", fmt::format("{}", r.study.map_points)},
                         {"paper_slope", fmt::format("{}", pc.s)},
                         {"cap", G(kMapCap)},
                         {"exact_slope", M(s.exact_slope)},
                         {"paper_slope_tex", M(pc.s)},
                         {"stable_fraction", N(s.map.stable_fraction, 4)}});
}

std::string SoftLatex(const StudyResults& r) {
  const Study& st = r.study;
  const SoftSection& s = r.soft.value();
  std::string branch_rows;
  for (const SoftBranchRoot& b : s.roots) {
    const Equilibrium& e = b.root.equilibrium;
    branch_rows +=
        ReportTemplate("soft", "branch_row",
                       {{"branch", fmt::format("{:+d}", b.branch)},
                        {"alpha", N(e.alpha)},
                        {"type", Text(ToString(e.type))},
                        {"beta_ddot", N(e.beta_ddot, 6)},
                        {"virtual", b.root.is_virtual ? ReportTemplate("soft", "virtual") : ""}});
  }
  std::string quantity_rows;
  for (const auto& [name, value] : CycleQuantities(s)) {
    quantity_rows +=
        ReportTemplate("soft", "quantity_row", {{"quantity", Text(name)}, {"value", N(value)}});
  }
  const CycleSummary& c = s.cycle;
  return ReportTemplate("soft", "section",
                        {{"nu_branches", M(st.nu_branches)},
                         {"branch_rows", branch_rows},
                         {"nu_pd", M(st.nu_pd)},
                         {"pd_beta_ddot", M(s.pd_beta_ddot)},
                         {"fit_from", G(kFitFrom)},
                         {"fit_to", G(kSoftPdTau)},
                         {"line_misfit", N(s.pd_line_misfit, 4)},
                         {"nu_pid", M(st.nu_pid)},
                         {"first_stick_entry", M(c.first_stick_entry)},
                         {"first_switch", M(c.first_switch)},
                         {"period", N(c.period)},
                         {"stick_dwell", N(c.stick_dwell)},
                         {"contraction", N(c.contraction, 3)},
                         {"quantity_rows", quantity_rows}});
}

std::string ComparedLatex(const StudyResults& r) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("physical", block, v);
  };
  std::string rows;
  for (size_t i = 0; i < r.compared.presets.size(); ++i) {
    const ComparedPreset& c = r.compared.presets[i];
    const SeparatrixSummary& flat = r.flat.presets[i].separatrix;
    const SeparatrixSummary& incline = r.incline.presets[i].at_eps;
    rows += T("row", {{"preset", PresetTex(c.preset)},
                      {"k1", N(c.k1, 6)},
                      {"k1_threshold", N(CoefficientsOf(r.model, c.preset).k1_threshold, 8)},
                      {"flat_area", flat.found() ? N(flat.area, 8) : T("no_loop")},
                      {"incline_area", incline.found() ? N(incline.area, 8) : T("no_loop")},
                      {"pid", std::string(StabilityLabel(c.hurwitz))},
                      {"soft_period", c.cycle.periodic ? N(c.cycle.period, 8) : T("no_period")}});
  }
  return T("section", {{"rows", rows}});
}

std::string TuningLatex(const StudyResults& r) {
  if (!r.tuning) return "";
  std::string rows;
  for (const TuningRow& row : r.tuning->rows) {
    const TuneSummary& s = row.summary;
    rows += ReportTemplate("tuning", "row",
                           {{"objective", std::string(ToString(row.options.objective))},
                            {"k1", N(s.gains.k1, 6)},
                            {"k2", N(s.gains.k2, 6)},
                            {"k3", N(s.gains.k3, 6)},
                            {"optimum", N(s.objective, 8)},
                            {"paper", N(s.paper_objective, 8)},
                            {"evaluations", std::to_string(s.evaluations)}});
  }
  const TuneOptions& o = r.tuning->rows.front().options;
  std::string tilts;
  for (double t : o.initial_tilts) {
    tilts += (tilts.empty() ? "" : ReportTemplate("tuning", "tilt_separator")) + G(t);
  }
  return ReportTemplate("tuning", "section",
                        {{"rows", rows}, {"damping_floor", G(o.damping_floor)}, {"tilts", tilts}});
}

// ---- continuation ----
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

std::string ContinuationLatex(const StudyResults& r) {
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

std::string ErrataLatex(const StudyResults& r) {
  std::string derivations;
  for (const Derivation& d : r.errata.derivations) {
    if (d.surface == SymbolicSurface::kIncline) derivations += DerivationLatex(d);
  }
  return ReportTemplate("errata", "section",
                        {{"derivations", derivations},
                         {"checked", std::to_string(r.errata.verdicts.size())},
                         {"flagged", std::to_string(r.errata.flagged)},
                         {"paper_checks", PaperChecksLatex(r.errata.verdicts)}});
}

std::string ClaimsLatex(const StudyResults& r) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("claims", block, v);
  };
  std::string rows;
  for (const Claim& c : r.claims) {
    std::string numbers;
    for (const ClaimNumber& n : c.evidence) {
      if (!numbers.empty()) numbers += T("number_separator");
      numbers += T("number", {{"name", n.name_tex}, {"value", M(n.value)}});
    }
    const std::string verdict = Text(ToString(c.verdict));
    rows +=
        T("row", {{"statement", c.statement},
                  {"verdict",
                   c.qualifier.empty()
                       ? T("verdict", {{"verdict", verdict}})
                       : T("qualified", {{"verdict", verdict}, {"qualifier", Text(c.qualifier)}})},
                  {"reason", c.reason},
                  {"numbers", numbers}});
  }
  return T("section", {{"rows", rows}});
}

std::string RobotBasinLatex(const RobotSection& s, const SiUnits& si) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("robot", block, v);
  };
  const BasinSummary& b = s.basin;
  if (b.fates.empty()) return T("no_basin");
  const BasinOptions window;  // the window ComputeRobot's grid covers
  return T("basin",
           {{"alpha_lo", G(window.alpha_lo)},
            {"alpha_hi", G(window.alpha_hi)},
            {"rate_lo", G(si.RatePerSecond(window.alpha_dot_lo))},
            {"rate_hi", G(si.RatePerSecond(window.alpha_dot_hi))},
            {"points", std::to_string(b.alphas.size())},
            {"command", T("command", {{"text", Text(RobotBasinCommand(s))}})},
            {"caught", std::to_string(b.caught)},
            {"cells", std::to_string(b.fates.size())},
            {"area", N(si.RatePerSecond(b.caught_area), 6)},
            {"exact", b.exact ? T("exact_area", {{"area", N(si.RatePerSecond(b.exact_area), 6)}})
                              : ""}});
}

std::string RobotSoftLatex(const Study& st, const RobotSection& s, const SiUnits& si) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("robot", block, v);
  };
  if (!s.soft) return T("no_soft");
  const RobotSoft& f = *s.soft;
  const CycleSummary& c = f.cycle;
  std::string outcome;
  if (f.run.termination == Termination::kFell) {
    outcome = T("soft_fell", {{"t", M(si.Seconds(f.run.tau_final), 6)}});
  } else if (c.periodic) {
    outcome = T("soft_cycle", {{"period", N(si.Seconds(c.period), 8)},
                               {"dwell", N(si.Seconds(c.stick_dwell), 6)},
                               {"first_switch", M(si.Seconds(c.first_switch), 8)},
                               {"alpha_lo", M(c.alpha.lo, 6)},
                               {"alpha_hi", M(c.alpha.hi, 6)}});
  } else {
    outcome = T("soft_no_cycle", {{"termination", Text(ToString(f.run.termination))},
                                  {"t", M(si.Seconds(f.run.tau_final), 6)},
                                  {"alpha", M(f.run.final.alpha, 6)},
                                  {"rate", M(si.RatePerSecond(f.run.final.beta_dot), 6)}});
  }
  return T("soft", {{"nu_N_m", M(f.nu_N_m)},
                    {"nu", M(f.nu, 6)},
                    {"alpha0", M(SoftPidStart().alpha)},
                    {"rate0", M(si.RatePerSecond(SoftPidStart().alpha_dot), 6)},
                    {"outcome", outcome},
                    {"command", T("command", {{"text", Text(RobotSoftCommand(s, st))}})}});
}

std::string RobotIdentifyLatex(const RobotSection& s) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("robot", block, v);
  };
  if (!s.identified) return "";
  const IdentifyResult& f = *s.identified;
  const auto value = [&](double v, const std::optional<double>& sd) {
    return N(v, 8) + (sd ? Number("inline_math", {{"math", "\\pm " + M(*sd, 3)}}) : "");
  };
  std::string rows;
  for (const RobotEstimate& e : RobotEstimates(s)) {
    rows += T("identify_row", {{"name", Text(e.name)},
                               {"value", N(e.value, 8)},
                               {"std", e.std ? N(*e.std, 3) : T("no_std")},
                               {"si_value", e.in_si ? value(*e.in_si, e.in_si_std) : ""},
                               {"unit", Text(e.si_unit)}});
  }
  std::string rms;
  for (const RobotQuantity& q : RobotFitQuantities(s)) {
    if (q.name.rfind("rms_", 0) != 0) continue;
    if (!rms.empty()) rms += T("identify_separator");
    rms += T("identify_rms", {{"signal", Text(q.name.substr(4))}, {"rms", N(q.value, 4)},
                              {"unit", Text(q.unit)}});
  }
  std::string logs;
  for (const std::string& name : s.identify_logs) {
    if (!logs.empty()) logs += T("identify_separator");
    logs += T("identify_log", {{"name", Text(name)}});
  }
  return T("identify", {{"preset", Text(ToString(s.preset))},
                        {"logs", logs},
                        {"segments", std::to_string(f.segments)},
                        {"iterations", std::to_string(f.iterations)},
                        {"termination", Text(std::string(ToString(f.termination)))},
                        {"rows", rows},
                        {"rms", rms},
                        {"lags", std::to_string(f.whiteness.lags)},
                        {"verdict", T(f.whiteness.passed ? "white" : "not_white")},
                        {"significance", G(IdentifyOptions{}.significance)},
                        {"worst", Text(f.whiteness.worst)},
                        {"q", M(f.whiteness.statistic.value_or(std::nan("")), 6)},
                        {"p", M(f.whiteness.p_value.value_or(std::nan("")), 4)}});
}

}  // namespace

std::string RobotLatex(const StudyResults& r) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("robot", block, v);
  };
  const RobotSection& s = *r.robot;
  const SiUnits si(s.robot, s.preset);
  std::string parameter_rows;
  for (const RobotQuantity& q : RobotParameters(s)) {
    parameter_rows += T("parameter_row", {{"quantity", Text(q.name)},
                                          {"value", N(q.value, 8)},
                                          {"unit", UnitText(q.unit)}});
  }
  std::string gain_rows;
  const std::array<std::array<std::string, 3>, 3> names = {
      {{"k_1", "K_p", "N m/rad"}, {"k_2", "K_d", "N m s/rad"}, {"k_3", "K_i", "N m/(rad s)"}}};
  const std::array<double, 3> k = {s.gains.k1, s.gains.k2, s.gains.k3};
  const std::array<double, 3> si_k = {s.si.kp, s.si.kd, s.si.ki};
  for (size_t i = 0; i < 3; ++i) {
    gain_rows += T("gain_row", {{"gain", names[i][0]},
                                {"value", N(k[i], 8)},
                                {"si_gain", names[i][1]},
                                {"si_value", N(si_k[i], 8)},
                                {"unit", Text(names[i][2])}});
  }
  std::string gains_sentence = T("gains_given");
  if (s.tuned) {
    const TuneOptions defaults;
    const Study& st = r.study;
    gains_sentence = T("gains_tuned", {{"damping_floor", G(defaults.damping_floor)},
                                       {"seed", std::to_string(st.tuning_seed)},
                                       {"k1_lo", M(s.tune_k1[0], 6)},
                                       {"k1_hi", M(s.tune_k1[1], 6)},
                                       {"k2_lo", M(st.tuning_k2[0])},
                                       {"k2_hi", M(st.tuning_k2[1])},
                                       {"k3_lo", M(st.tuning_k3[0])},
                                       {"k3_hi", M(st.tuning_k3[1])},
                                       {"status", Text(ToString(s.tuned->status))},
                                       {"evaluations", std::to_string(s.tuned->evaluations)}});
  }
  const Linearization& l = s.linearization;
  const MapSummary& ms = s.map;
  // The colour scale: from the map's least spectral abscissa to the cap (1/s), never empty (a map
  // unstable throughout is the cap everywhere).
  const double meta_max = si.RatePerSecond(kMapCap);
  double meta_min = meta_max;
  for (double a : ms.spectral_abscissa) {
    if (std::isfinite(a)) meta_min = std::min(meta_min, si.RatePerSecond(std::min(a, kMapCap)));
  }
  if (!(meta_min < meta_max)) meta_min = meta_max - 1.0;
  return T("section",
           {{"preset", Text(ToString(s.preset))},
            {"zeta", M(s.zeta)},
            {"rho", M(s.rho)},
            {"time_scale", M(si.time_scale(), 8)},
            {"torque_unit", M(si.torque_unit(), 8)},
            {"parameter_rows", parameter_rows},
            {"rh_command", T("command", {{"text", Text(RobotCommand(s, "rh", false, ""))}})},
            {"kp_threshold", M(si.Kp(s.k1_threshold), 8)},
            {"gains_sentence", gains_sentence},
            {"gain_rows", gain_rows},
            {"source", Text(ToString(s.source))},
            {"verdict", T(s.stable ? "stable" : "unstable")},
            {"abscissa_per_s", N(si.RatePerSecond(l.spectral_abscissa), 6)},
            {"abscissa", N(l.spectral_abscissa, 6)},
            {"damping_ratio", N(l.damping_ratio, 4)},
            {"hurwitz", Text(StabilityLabel(s.conditions.hurwitz))},
            {"ki_max", M(si.Ki(s.conditions.k3_max), 6)},
            {"k3_max", M(s.conditions.k3_max, 6)},
            {"basin", RobotBasinLatex(s, si)},
            {"kd_max", G(si.Kd(ms.xs.back()))},
            {"ki_max_map", G(si.Ki(ms.ys.back()))},
            {"points", std::to_string(ms.xs.size())},
            {"kd", fmt::format("{:.10g}", s.si.kd)},
            {"ki", fmt::format("{:.10g}", s.si.ki)},
            {"kp", M(s.si.kp, 6)},
            {"cap", G(meta_max)},
            {"meta_min", fmt::format("{:.10g}", meta_min)},
            {"meta_max", fmt::format("{:.10g}", meta_max)},
            {"map_command", T("command", {{"text", Text(RobotMapCommand(s))}})},
            {"stable_fraction", N(ms.stable_fraction, 4)},
            {"soft", RobotSoftLatex(r.study, s, si)},
            {"identify", RobotIdentifyLatex(s)}});
}

std::string ReportLatex(const StudyResults& r) {
  // A robot study's section first; the paper's sections where the study has them.
  const bool paper = r.study.PaperSections();
  const std::string sections =
      (r.robot ? RobotLatex(r) : "") +
      (paper ? ModelLatex(r) + FlatLatex(r) + InclineLatex(r) + PidLatex(r) + SoftLatex(r) +
                   ComparedLatex(r) + TuningLatex(r) + ContinuationLatex(r) + ErrataLatex(r) +
                   ClaimsLatex(r)
             : "");
  const std::string abstract =
      r.robot ? ReportTemplate("document", "robot_abstract",
                               {{"paper", paper ? ReportTemplate("document", "robot_with_paper") : ""}})
              : ReportTemplate("document", "paper_abstract");
  return ReportTemplate(
      "document", "document",
      {{"provenance", Text(Provenance(r.study, "report.tex"))},  // a comment: one line
       {"common_preamble", ReportTemplate("document", "common_preamble")},
       {"title", Text(r.study.title)},
       {"version", LibraryVersion()},
       {"study_file", Text(StudyFileName(r.study))},
       {"abstract", abstract},
       {"sections", sections}});
}

}  // namespace wip::report

// The report's section on the PID on flat ground (the paper's Routh-Hurwitz condition checked):
// computed, written to pid-routh-hurwitz.csv and pid-map*.csv, and typeset into pid.tex.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "report/sections.h"

namespace wip::report {

namespace {

// The exact polynomial and the paper's printed one at the study's gains, each Routh-Hurwitz row
// with a nonlinear run, and the stability map over (k2, k3).
PidSection ComputePid(const Study& study, int threads) {
  const Params params = study.params();
  const Model m(params, study.presets.front());
  const auto& pg = study.pid_gains;
  PidSection s;
  s.preset = study.presets.front();
  s.gains = pg;
  s.linearization = Linearize(m, Pd(pg[0], pg[1], pg[2]));
  s.conditions = PidStabilityConditions(m, {pg[0], pg[1], pg[2], 0.0});
  s.printed_roots =
      PolynomialRoots(PaperPidPolynomial(s.conditions, {pg[0], pg[1], pg[2], 0.0}, params.zeta()));
  s.exact_slope = pg[0] * s.conditions.s - params.zeta() / 2 - 1;
  std::vector<double> k3s = {pg[2]};
  k3s.insert(k3s.end(), study.pid_k3_rows.begin(), study.pid_k3_rows.end());
  for (double k3 : k3s) {
    PidRow row;
    row.k3 = k3;
    const Controller c = Pd(pg[0], pg[1], k3);
    row.conditions = PidStabilityConditions(m, c.gains);
    row.linearization = Linearize(m, c);
    SimulateOptions so;
    so.equations = Equations::kReduced;
    so.tau_end = study.pid_run_tau;
    so.stop_when_caught = true;
    so.caught_radius = kPidCaughtRadius;
    State s0;
    s0.alpha = kPidTilt;
    row.nonlinear = Simulate(m, c, s0, so).termination;
    s.rows.push_back(row);
  }
  MapOptions mo;
  mo.x = {Parameter::kK2, 0.0, study.map_k2_max, study.map_points};
  mo.y = {Parameter::kK3, 0.0, study.map_k3_max, study.map_points};
  mo.threads = threads;
  s.map = StabilityMap(m, Pd(pg[0], pg[1], pg[2]), mo);
  s.boundary = s.map.boundary;
  std::sort(s.boundary.begin(), s.boundary.end());
  return s;
}

void Compute(StudyResults* r, int threads) { r->pid = ComputePid(r->study, threads); }

// pid-routh-hurwitz.csv, pid-map.csv and pid-map-boundary.csv.
void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const PidSection& s = r.pid;
  const auto& pg = st.pid_gains;
  CsvTable rh(
      {"k1", "k2", "k3", "exact_hurwitz", "paper_condition", "agrees", "spectral_abscissa",
       "nonlinear"},
      {Provenance(st, fmt::format("PID Routh-Hurwitz, preset {}; nonlinear: reduced PID "
                                  "from alpha = {:g}, tau {:g}",
                                  ToString(st.presets.front()), kPidTilt, st.pid_run_tau))});
  for (const PidRow& row : s.rows) {
    const PidConditions& q = row.conditions;
    rh.AddTextRow({FormatNumber(pg[0]), FormatNumber(pg[1]), FormatNumber(row.k3),
                   std::string(StabilityLabel(q.hurwitz)),
                   std::string(StabilityLabel(q.paper_condition)), q.paper_agrees ? "yes" : "no",
                   FormatNumber(row.linearization.spectral_abscissa),
                   std::string(FateLabel(row.nonlinear))});
  }
  out->push_back({"pid-routh-hurwitz.csv", rh});
  const MapSummary& ms = s.map;
  CsvTable map({"k2", "k3", "spectral_abscissa", "hurwitz"},
               {Provenance(st, fmt::format("(k2, k3) stability map, k1 {:g}", pg[0]))});
  for (size_t iy = 0; iy < ms.ys.size(); ++iy) {
    for (size_t ix = 0; ix < ms.xs.size(); ++ix) {
      const size_t i = iy * ms.xs.size() + ix;
      const double a = ms.spectral_abscissa[i];
      map.AddRow({ms.xs[ix], ms.ys[iy], std::isfinite(a) ? std::min(a, kMapCap) : kMapCap,
                  static_cast<double>(ms.hurwitz[i])});
    }
  }
  out->push_back({"pid-map.csv", map});
  CsvTable b({"k2", "k3"}, {Provenance(st, "traced stability boundary (spectral abscissa = 0)")});
  for (const auto& q : s.boundary) b.AddRow({q[0], q[1]});
  out->push_back({"pid-map-boundary.csv", b});
}

std::string Latex(const StudyResults& r) {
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

// The paper's slope S, the exact bound on k3 and the map's stable fraction.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* out) {
  out->push_back({"pid_s", r.pid.conditions.s});
  out->push_back({"pid_k3_max", r.pid.conditions.k3_max});
  out->push_back({"pid_map_stable_fraction", r.pid.map.stable_fraction});
}

}  // namespace

const Section kPidSection = {"pid", PaperStudy, Compute, WriteTables, Latex, AddKeyNumbers};

}  // namespace wip::report

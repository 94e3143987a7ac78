// The report's section 4, flat ground: PD at the study's gains times each preset's GainScale, each
// preset's separatrix of the k2 = 0 flow and its equilibria, and the main preset's portrait;
// computed, written to flat-*.csv and typeset into flat.tex.
#include <cmath>

#include <fmt/format.h>

#include "report/sections.h"

namespace wip::report {

namespace {

// Section 4: each preset's separatrix and equilibria (PD, k2 = 0 and k2), the main preset's
// portrait from each tilt and its mirror image.
FlatSection ComputeFlat(const Study& study) {
  const Params params = study.params();
  FlatSection s;
  for (Preset q : study.presets) {
    FlatPreset f;
    f.preset = q;
    f.k1 = study.k1 * GainScale(q, params.rho());
    f.k2 = study.k2 * GainScale(q, params.rho());
    const Model m(params, q);
    f.separatrix = TraceSeparatrix(m, Pd(f.k1, f.k2).gains);  // of the k2 = 0 flow
    f.conservative = CountedEquilibria(m, Pd(f.k1, 0.0), &s.certification);
    f.damped = CountedEquilibria(m, Pd(f.k1, f.k2), &s.certification);
    s.presets.push_back(f);
  }
  const FlatPreset& main = s.presets.front();
  const Model m(params, main.preset);
  SimulateOptions so = FigureRun(study.portrait_tau);
  so.fall_angle = kPortraitFall;
  for (double a0 : study.portrait_tilts) {
    for (double sign : {1.0, -1.0}) {
      State s0;
      s0.alpha = sign * a0;
      s.portrait.push_back(Simulate(m, Pd(main.k1, main.k2), s0, so).trajectory);
    }
  }
  return s;
}

void Compute(StudyResults* r, int) { r->flat = ComputeFlat(r->study); }

// flat-separatrix.csv, flat-trajectories.csv and flat-equilibria.csv.
void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const FlatPreset& main = r.flat.presets.front();
  const std::string preset(ToString(main.preset));
  CsvTable curve({"alpha", "alpha_dot"},
                 {Provenance(st, fmt::format("flat separatrix, preset {}, k1 {:g} (k2 = 0 flow)",
                                             preset, main.k1))});
  AddPhaseCurve(main.separatrix, &curve);
  out->push_back({"flat-separatrix.csv", curve});
  CsvTable traj(
      {"tau", "alpha", "alpha_dot"},
      {Provenance(
          st, fmt::format(
                  "flat trajectories, preset {}, k1 {:g}, k2 {:g}, alpha'(0) = 0, rk78 rtol {:g}",
                  preset, main.k1, main.k2, kRtol))});
  for (const std::vector<Sample>& run : r.flat.portrait) {
    for (const Sample& q : run) traj.AddRow({q.tau, q.state.alpha, q.state.alpha_dot});
    traj.AddRow({NAN, NAN, NAN});
  }
  out->push_back({"flat-trajectories.csv", traj});
  CsvTable eq({"preset", "k1", "alpha", "type_k2_0", "type_k2", "energy", "beta_ddot"},
              {Provenance(st, fmt::format("flat-ground equilibria at k1 = {:g} (x 1/rho for "
                                          "physical), k2 = {:g}",
                                          st.k1, st.k2))});
  for (const FlatPreset& f : r.flat.presets) {
    for (size_t i = 0; i < f.damped.size(); ++i) {
      const Equilibrium& e = f.damped[i];
      const std::string t0(i < f.conservative.size() ? ToString(f.conservative[i].type) : "");
      eq.AddTextRow({std::string(ToString(f.preset)), FormatNumber(f.k1), FormatNumber(e.alpha), t0,
                     std::string(ToString(e.type)), FormatNumber(e.energy),
                     FormatNumber(e.beta_ddot)});
    }
  }
  out->push_back({"flat-equilibria.csv", eq});
}

std::string Latex(const StudyResults& r) {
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

// The main preset's separatrix, and the paper preset's saddles.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* out) {
  const SeparatrixSummary& flat = r.flat.presets.front().separatrix;
  out->push_back({"flat_separatrix_area", flat.area});
  out->push_back({"flat_separatrix_level", flat.level});
  for (const FlatPreset& f : r.flat.presets) {
    if (f.preset != Preset::kPaper) continue;
    for (const Equilibrium& e : f.damped) {
      if (e.alpha > 0.1) out->push_back({"flat_saddle_alpha", e.alpha});
    }
  }
}

}  // namespace

const Section kFlatSection = {"flat", PaperStudy, Compute, WriteTables, Latex, AddKeyNumbers};

}  // namespace wip::report

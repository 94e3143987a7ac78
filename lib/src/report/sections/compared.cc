// The report's section on the presets side by side: each preset at the study's gains times its
// scale, with its thresholds, loops, PID verdict and soft-ground cycle, read from the sections
// before it where they computed the same; written to presets-compared.csv and typeset into
// physical.tex.
#include <fmt/format.h>

#include "report/sections.h"
#include "wip/soft_cycle.h"

namespace wip::report {

namespace {

// Each preset at the study's gains times its scale: the flat PID linearization (the PID section's
// where it ran the same preset and gains) and the soft-ground PID cycle (the soft section's for
// its own preset, whose deterministic cycle this is).
ComparedSection ComputeCompared(const Study& study, const PidSection& pid, const SoftSection& soft,
                                int threads) {
  const Params params = study.params();
  ComparedSection s;
  for (Preset p : study.presets) {
    const double g = GainScale(p, params.rho());
    ComparedPreset c;
    c.preset = p;
    c.k1 = study.k1 * g;
    const auto& pg = study.pid_gains;
    c.pid_gains = {pg[0] * g, pg[1] * g, pg[2] * g};
    c.linearization =
        p == pid.preset && c.pid_gains == pid.gains
            ? pid.linearization
            : Linearize(Model(params, p), Pd(c.pid_gains[0], c.pid_gains[1], c.pid_gains[2]));
    c.hurwitz = RouthHurwitz(c.linearization.coefficients).hurwitz;
    if (p == soft.preset) {
      c.cycle = soft.cycle;
    } else {
      CycleOptions co;
      co.threads = threads;
      co.soft.max_steps = kSoftRunMaxSteps;
      const auto& sg = study.soft_pid_gains;
      c.cycle = AnalyseCycle(Model(params, p, Soft{study.nu_pid}),
                             Pd(sg[0] * g, sg[1] * g, sg[2] * g), SoftPidStart(), co);
    }
    s.presets.push_back(c);
  }
  return s;
}

void Compute(StudyResults* r, int threads) {
  r->compared = ComputeCompared(r->study, r->pid, *r->soft, threads);
}

void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  CsvTable t({"preset", "k1", "k2", "k3", "k1_threshold", "flat_area", "incline_area",
              "pid_hurwitz", "pid_abscissa", "soft_period"},
             {Provenance(st, "the presets side by side; physical at the paper's gains / rho")});
  for (size_t i = 0; i < r.compared.presets.size(); ++i) {
    const ComparedPreset& c = r.compared.presets[i];
    t.AddTextRow({std::string(ToString(c.preset)), FormatNumber(c.k1), FormatNumber(c.pid_gains[1]),
                  FormatNumber(c.pid_gains[2]),
                  FormatNumber(CoefficientsOf(r.model, c.preset).k1_threshold),
                  FormatNumber(r.flat.presets[i].separatrix.area),
                  FormatNumber(r.incline.presets[i].at_eps.area), c.hurwitz ? "1" : "0",
                  FormatNumber(c.linearization.spectral_abscissa),
                  c.cycle.periodic ? FormatNumber(c.cycle.period) : kNone});
  }
  out->push_back({"presets-compared.csv", t});
}

std::string Latex(const StudyResults& r) {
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

}  // namespace

const Section kComparedSection = {"compared", PaperStudy, Compute, WriteTables, Latex,
                                  NoKeyNumbers};

}  // namespace wip::report

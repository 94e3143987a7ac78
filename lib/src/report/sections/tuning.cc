// The report's section on tuning, where the study's [tuning] is enabled: gains tuned for each
// objective within the study's bounds and limits (NLopt, tuning.h); computed, written to
// tuning.csv and typeset into tuning.tex.
#include <fmt/format.h>

#include "report/sections.h"

namespace wip::report {

// Gains tuned for each objective within the study's bounds and limits (NLopt, tuning.h).
TuneOptions StudyTuneOptions(const Study& study, TuneObjective objective,
                             const std::array<double, 2>& k1_box) {
  TuneOptions o;
  o.objective = objective;
  o.bounds = {{Parameter::kK1, k1_box[0], k1_box[1]},
              {Parameter::kK2, study.tuning_k2[0], study.tuning_k2[1]},
              {Parameter::kK3, study.tuning_k3[0], study.tuning_k3[1]}};
  o.seed = study.tuning_seed;
  o.global_evaluations = study.tuning_evaluations * 2 / 3;
  o.local_evaluations = study.tuning_evaluations / 3;
  return o;
}

namespace {

std::optional<TuningSection> ComputeTuning(const Study& study) {
  if (!study.tuning) return std::nullopt;
  const Model m(study.params(), study.presets.front());
  const auto& pg = study.pid_gains;
  Controller c = Pd(pg[0], pg[1], pg[2]);
  c.torque_limit = study.tuning_torque_limit;
  c.wheel_speed_limit = study.tuning_wheel_speed_limit;
  TuningSection s;
  for (TuneObjective objective : {TuneObjective::kDecay, TuneObjective::kIse}) {
    const TuneOptions o = StudyTuneOptions(study, objective, study.tuning_k1);
    s.rows.push_back({o, Tune(m, c, o)});
  }
  return s;
}

void Compute(StudyResults* r, int) { r->tuning = ComputeTuning(r->study); }

void WriteTables(const StudyResults& r, Tables* out) {
  if (!r.tuning) return;
  const Study& st = r.study;
  CsvTable tu({"objective", "k1", "k2", "k3", "optimum", "paper", "evaluations"},
              {Provenance(st, fmt::format("NLopt ISRES + COBYLA, seed {}, {} evaluations each; ise "
                                          "with |h| <= {:g}, |beta'| <= {:g}",
                                          st.tuning_seed, st.tuning_evaluations,
                                          st.tuning_torque_limit, st.tuning_wheel_speed_limit))});
  for (const TuningRow& row : r.tuning->rows) {
    const TuneSummary& s = row.summary;
    tu.AddTextRow({std::string(ToString(row.options.objective)), FormatNumber(s.gains.k1),
                   FormatNumber(s.gains.k2), FormatNumber(s.gains.k3), FormatNumber(s.objective),
                   FormatNumber(s.paper_objective), std::to_string(s.evaluations)});
  }
  out->push_back({"tuning.csv", tu});
}

std::string Latex(const StudyResults& r) {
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

// Each objective's optimum.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* out) {
  if (r.tuning) {
    for (const TuningRow& row : r.tuning->rows) {
      out->push_back(
          {fmt::format("tune_{}_optimum", ToString(row.options.objective)), row.summary.objective});
    }
  }
}

}  // namespace

const Section kTuningSection = {"tuning", PaperStudy, Compute, WriteTables, Latex, AddKeyNumbers};

}  // namespace wip::report

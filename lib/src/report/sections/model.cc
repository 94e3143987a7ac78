// The report's section 2, the model: each preset's coefficients and its flat threshold k1*
// (ERRATA.md 2.3), computed, written to presets.csv and typeset into model.tex.
#include <stdexcept>

#include <fmt/format.h>

#include "report/sections.h"

namespace wip {

const PresetCoefficients& CoefficientsOf(const ModelSection& model, Preset preset) {
  for (const PresetCoefficients& row : model.presets) {
    if (row.preset == preset) return row;
  }
  throw std::logic_error(fmt::format("the model section holds no preset {}", ToString(preset)));
}

// Each preset's coefficients and flat threshold k1* (ERRATA.md 2.3).
ModelSection ComputeModelSection(const Study& study) {
  ModelSection s;
  for (Preset p : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    const Model m(study.params(), p);
    s.presets.push_back({p, m.coefficients(), K1Threshold(m)});
  }
  return s;
}

namespace report {
namespace {

void Compute(StudyResults* r, int) { r->model = ComputeModelSection(r->study); }

void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  CsvTable t({"preset", "sigma", "gamma", "c_a", "c_b", "p", "q", "k1_threshold"},
             {Provenance(st, "preset coefficients (ERRATA.md 2.3)")});
  for (const PresetCoefficients& row : r.model.presets) {
    const Coefficients& k = row.coefficients;
    t.AddTextRow({std::string(ToString(row.preset)), FormatNumber(k.sigma), FormatNumber(k.gamma),
                  FormatNumber(k.c_a), FormatNumber(k.c_b), FormatNumber(k.p), FormatNumber(k.q),
                  FormatNumber(row.k1_threshold)});
  }
  out->push_back({"presets.csv", t});
}

std::string Latex(const StudyResults& r) {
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

// Each preset's threshold k1*.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* k) {
  for (const PresetCoefficients& row : r.model.presets) {
    k->push_back({fmt::format("k1_threshold_{}", ToString(row.preset)), row.k1_threshold});
  }
}

}  // namespace

const Section kModelSection = {"model", PaperStudy, Compute, WriteTables, Latex, AddKeyNumbers};

}  // namespace report
}  // namespace wip

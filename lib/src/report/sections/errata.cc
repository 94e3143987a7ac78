// The report's section on the errata (ERRATA.md): computed, written to derivation-checks.csv and
// errata.csv, and typeset into errata.tex (with derivation.tex's blocks, derivation_latex.cc).
#include <fmt/format.h>

#include "report/sections.h"
#include "wip/report.h"

namespace wip::report {

namespace {

// The library proved against the derivation from the Lagrangian (paper and physical, flat and
// incline), and the paper's printed equations checked (symbolic.h).
ErrataSection ComputeErrata() {
  ErrataSection s;
  for (Preset preset : {Preset::kPaper, Preset::kPhysical}) {
    for (SurfaceKind surface : {SurfaceKind::kFlat, SurfaceKind::kIncline}) {
      DeriveOptions o;
      o.preset = preset;
      o.surface = surface;
      o.random_states = kDerivationStates;
      s.derivations.push_back(Derive(o));
      for (const SymbolicCheck& c : s.derivations.back().checks) {
        ++s.checks;
        s.checks_passed += c.passed ? 1 : 0;
      }
    }
  }
  s.verdicts = CheckPaper();
  for (const PaperVerdict& v : s.verdicts) s.flagged += v.verdict == Verdict::kAgrees ? 0 : 1;
  return s;
}

void Compute(StudyResults* r, int) { r->errata = ComputeErrata(); }

void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  CsvTable proofs({"preset", "surface", "check", "passed", "difference"},
                  {Provenance(st, "the library proved against the derivation (wip derive)")});
  for (const Derivation& d : r.errata.derivations) {
    for (const SymbolicCheck& c : d.checks) {
      proofs.AddTextRow({std::string(ToString(d.preset)), std::string(ToString(d.surface)),
                         Clean(c.name), c.passed ? "1" : "0", c.difference});
    }
  }
  out->push_back({"derivation-checks.csv", proofs});
  CsvTable t({"equation", "errata", "reference", "verdict", "agrees_with_paper_model",
              "agrees_with_physics"},
             {Provenance(st,
                         "the paper's printed equations checked against the derivation (wip "
                         "derive --check-paper)")});
  for (const PaperVerdict& v : r.errata.verdicts) {
    t.AddTextRow({Clean(v.name()), Clean(v.errata), std::string(ToString(v.reference)), std::string(ToString(v.verdict)),
                  v.agrees_with_paper_model ? "1" : "0", v.agrees_with_physics ? "1" : "0"});
  }
  out->push_back({"errata.csv", t});
}

std::string Latex(const StudyResults& r) {
  std::string derivations;
  for (const Derivation& d : r.errata.derivations) {
    if (d.surface == SurfaceKind::kIncline) derivations += DerivationLatex(d);
  }
  return ReportTemplate("errata", "section",
                        {{"derivations", derivations},
                         {"checked", std::to_string(r.errata.verdicts.size())},
                         {"flagged", std::to_string(r.errata.flagged)},
                         {"paper_checks", PaperChecksLatex(r.errata.verdicts)}});
}

// The symbolic checks run and passed, the paper's equations checked and flagged.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* out) {
  out->push_back({"symbolic_checks", r.errata.checks});
  out->push_back({"symbolic_checks_passed", r.errata.checks_passed});
  out->push_back({"paper_equations_checked", static_cast<double>(r.errata.verdicts.size())});
  out->push_back({"paper_equations_flagged", r.errata.flagged});
}

}  // namespace

const Section kErrataSection = {"errata", PaperStudy, Compute, WriteTables, Latex, AddKeyNumbers};

}  // namespace wip::report

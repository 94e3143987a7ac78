// The report's section on the paper's claims: each verdict computed from the sections before it
// (claims.h, EvaluateClaims in lib/src/claims.cc); written to claims.csv and typeset into
// claims.tex.
#include "report/sections.h"
#include "wip/claims.h"

namespace wip::report {

namespace {

void Compute(StudyResults* r, int) { r->claims = EvaluateClaims(*r); }

void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  CsvTable c({"id", "claim", "verdict", "qualifier", "evidence"},
             {Provenance(st, "the paper's claims, each verdict computed (claims.h)")});
  for (const Claim& claim : r.claims) {
    std::string numbers;
    for (const ClaimNumber& n : claim.evidence) {
      numbers += (numbers.empty() ? "" : " ") + n.name + "=" + FormatNumber(n.value);
    }
    c.AddTextRow({claim.id, Clean(claim.statement), std::string(ToString(claim.verdict)),
                  Clean(claim.qualifier), numbers});
  }
  out->push_back({"claims.csv", c});
}

std::string Latex(const StudyResults& r) {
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

}  // namespace

const Section kClaimsSection = {"claims", PaperStudy, Compute, WriteTables, Latex, NoKeyNumbers};

}  // namespace wip::report

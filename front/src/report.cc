// The JSON of the symbolic derivation (wip derive) and of the report (wip report).
#include "wip/front/json.h"

#include <string>

namespace wip::front {

// A verdict on one of the paper's printed equations (ERRATA.md).
json ToJson(const PaperVerdict& v) {
  return {{"label", v.label},
          {"part", v.part}, {"section", v.section}, {"errata", v.errata},
          {"reference", ToString(v.reference)}, {"verdict", std::string(ToString(v.verdict))},
          {"difference", v.difference}, {"difference_latex", v.difference_latex},
          {"numeric_difference", v.numeric_difference}, {"fix", v.fix}, {"fix_latex", v.fix_latex},
          {"agrees_with_paper_model", v.agrees_with_paper_model},
          {"agrees_with_physics", v.agrees_with_physics}, {"printed", v.printed},
          {"printed_latex", v.printed_latex},
          {"derived_latex", v.derived_latex}};
}

namespace {

// A derived equation: its name, expression and LaTeX.
json EquationJson(const DerivedEquation& e) {
  return {{"name", e.name}, {"expression", e.expression}, {"latex", e.latex}};
}

// A check of the library against the derivation: proved ("passed") or its difference.
json CheckJson(const SymbolicCheck& c) {
  return {{"name", c.name}, {"passed", c.passed}, {"difference", c.difference},
          {"numeric_difference", c.numeric_difference}, {"states", c.states}};
}

// A property of the preset's model: it "holds" or not (no defect either way).
json PropertyJson(const SymbolicCheck& c) {
  return {{"name", c.name}, {"holds", c.passed}, {"difference", c.difference}};
}

}  // namespace

// One derivation: model and surface, its equations, the checks and the model's properties.
json ToJson(const Derivation& d) {
  json equations = json::array(), checks = json::array(), properties = json::array();
  for (const DerivedEquation& e : d.equations) equations.push_back(EquationJson(e));
  for (const SymbolicCheck& c : d.checks) checks.push_back(CheckJson(c));
  for (const SymbolicCheck& c : d.properties) properties.push_back(PropertyJson(c));
  return {{"model", std::string(ToString(d.preset))},
          {"properties", properties}, {"surface", std::string(ToString(d.surface))},
          {"equations", equations}, {"checks", checks},
          {"all_passed", d.all_passed()}};
}

// `wip report --json`: the files written, what became of the PDF, the key numbers.
json ToJson(const ReportSummary& s) {
  json j = {{"files", s.files}, {"pdf", s.pdf == PdfStatus::kBuilt}, {"pdf_message", s.pdf_message}};
  if (s.pdf == PdfStatus::kBuilt) {
    j["overfull_boxes"] = s.overfull_boxes;
    j["undefined_references"] = s.undefined_references;
  }
  json keys = json::object();
  for (const auto& [k, v] : s.key_numbers) keys[k] = v;
  j["key_numbers"] = keys;
  return j;
}

}  // namespace wip::front

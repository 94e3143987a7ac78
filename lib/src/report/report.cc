// The report as a loop over its sections (sections.h): ComputeStudy (study_results.h) computes
// them in order, their CSVs and key numbers, and report.tex; WriteReport (report.h) judges the
// inputs, computes the study, renders its files into a guarded directory beside the target,
// typesets, and moves the whole report into place.
#include <unistd.h>

#include <stdexcept>

#include <fmt/format.h>

#include "sections.h"
#include "wip/cleanup.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/text_template.h"
#include "wip/version.h"

namespace wip {

namespace fs = std::filesystem;

namespace report {

// A robot study's section first; the paper's sections where the study has them. The presets
// side by side read the PID and soft sections, the claims every section before them.
const std::vector<const Section*>& ReportSections() {
  static const std::vector<const Section*> sections = {
      &kRobotSection,  &kModelSection,    &kFlatSection,         &kInclineSection,
      &kPidSection,    &kDigitalSection, &kSoftSection,     &kComparedSection,     &kTuningSection,
      &kContinuationSection, &kErrataSection, &kClaimsSection};
  return sections;
}

namespace {

// Every CSV of the report in the order written, key-numbers.csv last.
Tables ReportTables(const StudyResults& results) {
  Tables out;
  for (const Section* section : ReportSections()) {
    if (section->included(results.study)) section->tables(results, &out);
  }
  CsvTable keys({"name", "value"}, {Provenance(results.study, "key numbers of the report")});
  for (const auto& [k, v] : KeyNumbers(results)) keys.AddTextRow({k, FormatNumber(v)});
  out.push_back({"key-numbers.csv", keys});
  return out;
}

// report.tex: the document around its sections.
std::string ReportLatex(const StudyResults& r) {
  std::string sections;
  for (const Section* section : ReportSections()) {
    if (section->included(r.study)) sections += section->latex(r);
  }
  const bool paper = PaperStudy(r.study);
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

}  // namespace
}  // namespace report

StudyResults ComputeStudy(const Study& study, int threads, const ProgressCallback& progress) {
  ValidateThreads(threads);
  ValidateStudy(study);
  StudyResults r;
  r.study = study;
  std::vector<const report::Section*> sections;
  for (const report::Section* section : report::ReportSections()) {
    if (section->included(study)) sections.push_back(section);
  }
  for (size_t i = 0; i < sections.size(); ++i) {
    sections[i]->compute(&r, threads);
    if (progress) progress(i + 1, sections.size());
  }
  return r;
}

std::vector<std::pair<std::string, double>> KeyNumbers(const StudyResults& r) {
  report::KeyNumberList k;
  for (const report::Section* section : report::ReportSections()) {
    if (section->included(r.study)) section->key_numbers(r, &k);
  }
  if (!report::PaperStudy(r.study)) return k;
  // The equilibrium searches of the flat, incline and soft sections, certified or undecided.
  Certification all;
  for (const Certification* c :
       {&r.flat.certification, &r.incline.certification, &r.soft.value().certification}) {
    all.certified_roots += c->certified_roots;
    all.undecided_cells += c->undecided_cells;
  }
  k.push_back({"equilibria_certified_roots", static_cast<double>(all.certified_roots)});
  k.push_back({"equilibria_undecided_cells", static_cast<double>(all.undecided_cells)});
  return k;
}

ReportSummary WriteReport(const Study& study, const ReportOptions& options,
                          const ProgressCallback& progress) {
  if (options.out_dir.empty()) {
    throw invalid_choice("out", "out is missing: allowed " + FieldMention("out", {"DIR"}));
  }
  ValidateThreads(options.threads);
  RequireInRange("pdflatex_seconds", options.pdflatex_seconds, 0.0, 1e6, false, true);  // (0, 11 days]
  ValidateStudy(study);  // the study as a whole, before anything is written
  RequireReplaceableReport(options.out_dir);
  // Built in a guarded directory beside the target, then moved into place: an error or a signal
  // leaves no part of a report, and a previous report is replaced only once the new one is whole.
  const fs::path target = report::ReportTarget(options.out_dir);
  TemporaryGuard staging(report::StagingDirectory(target).string());
  fs::create_directory(staging.path());
  const fs::path dir = staging.path();
  // The computation's sections, then one step for the files.
  size_t steps = 0;
  const StudyResults results = ComputeStudy(study, options.threads, [&](size_t done, size_t total) {
    steps = total + 1;
    if (progress) progress(done, steps);
  });
  ReportSummary summary;
  for (const auto& [name, table] : report::ReportTables(results)) {
    table.Write((dir / name).string());
    summary.files.push_back(name);
  }
  WriteFileAtomically((dir / "report.tex").string(), report::ReportLatex(results));
  summary.files.push_back("report.tex");
  summary.key_numbers = KeyNumbers(results);
  if (options.pdf) {
    const report::PdfBuild pdf =
        report::BuildReportPdf(dir, &summary.files, options.pdflatex_seconds);
    if (pdf.status == PdfStatus::kFailed || pdf.status == PdfStatus::kTimedOut) {
      // All or nothing, as every output: the staging directory goes, a previous report stays.
      throw std::runtime_error(pdf.message + "; nothing written (a previous report is as it was)");
    }
    summary.pdf = pdf.status;
    summary.pdf_message = pdf.message;
    summary.overfull_boxes = pdf.log.overfull_boxes;
    summary.undefined_references = pdf.log.undefined_references;
  }
  if (progress) progress(steps, steps);
  report::WriteManifest(dir, study, &summary.files);
  report::MoveReportIntoPlace(dir, target, options.out_dir);
  staging.Release();
  return summary;
}

}  // namespace wip

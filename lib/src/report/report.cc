// WriteReport (report.h): judge the inputs, compute the study, render its files into a guarded
// directory beside the target, typeset, and move the whole report into place.
#include <unistd.h>

#include <stdexcept>

#include <fmt/format.h>

#include "report_internal.h"
#include "wip/cleanup.h"
#include "wip/error.h"

#ifndef WIP_VERSION
#define WIP_VERSION "0.0.0"
#endif

namespace wip {

namespace fs = std::filesystem;

const char* LibraryVersion() { return WIP_VERSION; }

ReportSummary WriteReport(const Study& study, const ReportOptions& options,
                          const ProgressCallback& progress) {
  if (options.out_dir.empty()) throw invalid_argument("out", "out is missing: allowed --out DIR");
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

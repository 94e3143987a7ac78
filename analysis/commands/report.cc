// `wip report --out DIR [--pdf] [--study FILE.toml]`: the whole paper, recomputed (CLI.md).
#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "common.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/report.h"
#include "wip/study.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct ReportArgs {
  std::string out, study;
  bool pdf = false, json = false;
  ReportOptions options;  // --threads binds into its field; --pdf is off unless given
};

// The report: its files listed (stderr: the PDF's status and the time) or the JSON document (the
// summary, the output folder, the study and the time).
int RunReport(const ReportArgs& a) {
  // The study is read and validated before anything is written.
  const Study study = a.study.empty() ? PaperStudy() : LoadStudy(a.study);
  RequireReplaceableReport(a.out);
  ReportOptions o = a.options;
  o.out_dir = a.out;
  o.pdf = a.pdf;
  const auto start = std::chrono::steady_clock::now();
  ReportSummary s;
  {
    ProgressBar bar("report");
    s = WriteReport(study, o, bar.callback());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (a.json) {
    json j = ToJson(s);
    j["wip_version"] = LibraryVersion();
    j["out"] = a.out;
    j["study"] = study.source;
    j["seconds"] = seconds;
    PrintJson(j);
  } else {
    for (const std::string& f : s.files) std::printf("%s/%s\n", a.out.c_str(), f.c_str());
    if (s.pdf == PdfStatus::kNoTex) {
      std::fprintf(stderr, "wip report: %s\n", s.pdf_message.c_str());
    }
    if (s.pdf == PdfStatus::kBuilt) {
      std::fprintf(stderr, "wip report: report.pdf: %d overfull boxes, %d undefined references\n",
                   s.overfull_boxes, s.undefined_references);
    }
    std::fprintf(stderr, "wip report: %zu files in %.1f s\n", s.files.size(), seconds);
  }
  // A missing TeX is no error (the .tex and CSVs are the report); a failed typesetting is, and
  // WriteReport throws it (exit 1, nothing written).
  return 0;
}

}  // namespace

void RegisterReport(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand("report", "regenerate the report: LaTeX, CSV and PDF");
  sub->add_option("--out", args->out, "output directory")->required();
  sub->add_option("--study", args->study, "study file (TOML); default: the paper's study");
  sub->add_flag("--pdf", args->pdf, "build report.pdf with pdflatex where TeX Live is installed");
  sub->add_flag("--json", args->json, "print a JSON summary");
  sub->add_option("--threads", args->options.threads, "0 = all cores")->capture_default_str();
  sub->callback([runner, args] {
    *runner = {[args] { return RunReport(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli

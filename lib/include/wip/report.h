// The report: runs a study and writes report.tex, one CSV per figure and table (pgfplots reads
// them, so a user can restyle every figure), and report.pdf where TeX Live is installed. Every
// file starts with its provenance; the same study gives byte-identical CSVs whatever the thread
// count; every file is written to a temporary and renamed.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "wip/parallel.h"
#include "wip/study.h"
#include "wip/symbolic.h"

namespace wip {

struct ReportOptions {
  std::string out_dir;
  bool pdf = true;   // build report.pdf when pdflatex is available
  int threads = 0;   // 0 = all cores; results do not depend on it
};

struct ReportSummary {
  std::vector<std::string> files;  // written, relative to out_dir
  bool pdf_built = false;
  std::string pdf_message;         // why no PDF, or the LaTeX error
  int overfull_boxes = 0;          // "Overfull \hbox" in the last pdflatex pass (0: clean)
  int undefined_references = 0;    // LaTeX warnings about undefined references
  std::vector<std::pair<std::string, double>> key_numbers;  // name, value (also in key-numbers.csv)
};

// The report's own list of its files, written last. An existing out_dir is replaced only when it
// holds nothing but the files its manifest lists (a previous report) or nothing at all.
inline constexpr const char* kReportManifest = "wip-manifest.txt";

// Builds the report in a temporary directory beside out_dir and moves it into place; throws
// wip::invalid_argument("out") before any work when out_dir holds files of the user's.
ReportSummary WriteReport(const Study& study, const ReportOptions& options,
                          const ProgressCallback& progress = {});
// The check WriteReport makes first: out_dir is new, empty, or a previous report.
void RequireReplaceableReport(const std::string& out_dir);

// LaTeX of a derivation (its equations and the proofs of the library) and of the paper's checked
// equations: what `wip derive --latex` writes and the report includes.
std::string DerivationLatex(const Derivation& derivation);
std::string PaperChecksLatex(const std::vector<PaperVerdict>& verdicts);
// A complete LaTeX document of derivations and, if given, the paper's checks (`wip derive --latex`).
std::string DerivationDocument(const std::vector<Derivation>& derivations,
                               const std::vector<PaperVerdict>* paper);

// pdflatex (and latexmk) on PATH.
bool TexAvailable();

// Runs pdflatex on dir/job.tex until it asks for no rerun (at most four passes), with
// FORCE_SOURCE_DATE=1 so that under SOURCE_DATE_EPOCH the PDF is byte-identical across runs;
// the output goes to dir/latex.log. Returns the shell's status: 0 when every pass succeeded.
int RunPdflatex(const std::filesystem::path& dir, const std::string& job);

// What a pdflatex log (job.log, the last pass) says about the typesetting.
struct LatexLog {
  int overfull_boxes = 0;
  int undefined_references = 0;
};
LatexLog ReadLatexLog(const std::filesystem::path& log);

// The library's version, as written into every file's provenance.
const char* LibraryVersion();

}  // namespace wip

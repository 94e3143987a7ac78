// The report: runs a study and writes report.tex, one CSV per figure and table (pgfplots reads
// them, so a user can restyle every figure), and report.pdf where TeX Live is installed. Every
// file starts with its provenance; the same study gives byte-identical CSVs whatever the thread
// count; every file is written to a temporary and renamed.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "wip/enum_names.h"
#include "wip/parallel.h"
#include "wip/study.h"
#include "wip/symbolic.h"

namespace wip {

// The longest pdflatex may run, all its passes together, before it is stopped (with the processes
// it started) and the report fails: a guard against a hang, far above a typesetting's time (the
// paper's report takes about 30 s of TeX on 2 cores).
inline constexpr double kPdflatexSeconds = 900.0;

struct ReportOptions {
  std::string out_dir;
  bool pdf = true;   // build report.pdf when pdflatex is available
  int threads = 0;   // 0 = all cores; results do not depend on it
  double pdflatex_seconds = kPdflatexSeconds;  // pdflatex's time limit; change it only in tests
};

// What became of report.pdf.
enum class PdfStatus {
  kBuilt,         // typeset and moved into out_dir
  kNotRequested,  // ReportOptions::pdf was false
  kNoTex,         // pdflatex is not on PATH: the .tex and CSVs are written, no PDF
  kFailed,        // pdflatex failed (RunPdflatex; WriteReport throws, writing nothing)
  kTimedOut,      // pdflatex ran past its time limit and was killed (likewise)
};
inline constexpr EnumName<PdfStatus> kPdfStatusNames[] = {
    {PdfStatus::kBuilt, "built"},
    {PdfStatus::kNotRequested, "not requested"},
    {PdfStatus::kNoTex, "no TeX"},
    {PdfStatus::kFailed, "failed"},
    {PdfStatus::kTimedOut, "timed out"},
};
std::string_view ToString(PdfStatus status);

struct ReportSummary {
  std::vector<std::string> files;  // written, relative to out_dir
  PdfStatus pdf = PdfStatus::kNotRequested;
  std::string pdf_message;         // why no PDF (empty when built or not requested)
  int overfull_boxes = 0;          // "Overfull \hbox" in the last pdflatex pass (0: clean)
  int undefined_references = 0;    // LaTeX warnings about undefined references
  std::vector<std::pair<std::string, double>> key_numbers;  // name, value (also in key-numbers.csv)
};

// The report's own list of its files, written last. An existing out_dir is replaced only when it
// holds nothing but the files its manifest lists (a previous report) or nothing at all.
inline constexpr const char* kReportManifest = "wip-manifest.txt";

// Builds the report in a temporary directory beside out_dir and moves it into place; throws
// wip::invalid_argument("out") before any work when out_dir holds files of the user's, and
// std::runtime_error (one line: pdflatex's error) when the PDF was asked for and pdflatex failed
// or timed out; then nothing is written and a previous report is left as it was.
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

// pdflatex is on PATH (searched as execvp does).
bool TexAvailable();

// Runs pdflatex -no-shell-escape -interaction=nonstopmode -halt-on-error job.tex in dir, from an
// argument vector (no shell), twice and then while it asks for a rerun (at most four passes). Its
// environment is the caller's with paranoid file access (openin_any=p, openout_any=p: no file is
// read or written by an absolute path or through ".."), FORCE_SOURCE_DATE=1, and
// SOURCE_DATE_EPOCH=kTexSourceDateEpoch unless the caller set one, so the PDF is byte-identical
// across runs. It runs in its own process group, killed with it after `seconds` (all passes) or
// when a signal ends the caller (cleanup.h). The output goes to dir/latex.log. kBuilt when every
// pass succeeded, kNoTex when pdflatex is not on PATH, kTimedOut, else kFailed.
inline constexpr const char* kTexSourceDateEpoch = "946684800";  // 2000-01-01 00:00:00 UTC
PdfStatus RunPdflatex(const std::filesystem::path& dir, const std::string& job,
                      double seconds = kPdflatexSeconds);
// pdflatex's first error in a job's log ("! Undefined control sequence. (l.12)"), "" when none.
std::string LatexError(const std::filesystem::path& log);

// What a pdflatex log (job.log, the last pass) says about the typesetting.
struct LatexLog {
  int overfull_boxes = 0;
  int undefined_references = 0;
};
LatexLog ReadLatexLog(const std::filesystem::path& log);

}  // namespace wip

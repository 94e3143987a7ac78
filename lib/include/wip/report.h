// The report: runs a study and writes report.tex, one CSV per figure and table (pgfplots reads
// them, so a user can restyle every figure), and report.pdf where TeX Live is installed. Every
// file starts with its provenance; the same study gives byte-identical CSVs whatever the thread
// count; every file is written to a temporary and renamed.
#pragma once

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
  std::vector<std::pair<std::string, double>> key_numbers;  // name, value (also in key-numbers.csv)
};

ReportSummary WriteReport(const Study& study, const ReportOptions& options,
                          const ProgressCallback& progress = {});

// LaTeX of a derivation (its equations and the proofs of the library) and of the paper's checked
// equations: what `wip derive --latex` writes and the report includes.
std::string DerivationLatex(const Derivation& derivation);
std::string PaperChecksLatex(const std::vector<PaperVerdict>& verdicts);
// A complete LaTeX document of derivations and, if given, the paper's checks (`wip derive --latex`).
std::string DerivationDocument(const std::vector<Derivation>& derivations,
                               const std::vector<PaperVerdict>* paper);

// pdflatex (and latexmk) on PATH.
bool TexAvailable();

// The library's version, as written into every file's provenance.
const char* LibraryVersion();

}  // namespace wip

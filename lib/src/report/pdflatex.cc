// pdflatex (report.h): the runs, the log's verdict, and the report's PDF built in a private
// directory and moved in whole.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "report_internal.h"

namespace wip {

namespace fs = std::filesystem;

bool TexAvailable() { return std::system("command -v pdflatex >/dev/null 2>&1") == 0; }

namespace {
// Runs `/bin/sh -c command` and returns its exit status (-1: not started or killed).
int RunShell(const std::string& command) {
  const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
  pid_t pid = -1;
  if (::posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) {
    return -1;
  }
  int raw = 0;
  while (::waitpid(pid, &raw, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}
}  // namespace

int RunPdflatex(const fs::path& dir, const std::string& job) {
  // FORCE_SOURCE_DATE=1: under SOURCE_DATE_EPOCH the PDF's dates are that time (reproducible).
  const std::string pass = fmt::format("FORCE_SOURCE_DATE=1 pdflatex -interaction=nonstopmode "
                                       "-halt-on-error {}.tex >>latex.log 2>&1", job);
  // Two passes, then more while LaTeX asks for a rerun (references, longtable widths), four at most.
  const std::string rerun = fmt::format("{{ ! grep -Eq 'Rerun to get|Rerun LaTeX' {}.log || {}; }}",
                                        job, pass);
  const std::string cmd = fmt::format("cd '{}' && : >latex.log && {} && {} && {} && {}", dir.string(),
                                      pass, pass, rerun, rerun);
  // Not std::system: it ignores SIGINT in the caller, so Ctrl-C would not reach the cleanup.
  return RunShell(cmd);
}

LatexLog ReadLatexLog(const fs::path& log) {
  LatexLog result;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Overfull \\hbox", 0) == 0) ++result.overfull_boxes;
    if (line.find("LaTeX Warning: Reference") != std::string::npos ||
        line.find("LaTeX Warning: Citation") != std::string::npos ||
        line.find("There were undefined references") != std::string::npos) {
      ++result.undefined_references;
    }
  }
  return result;
}

namespace report {

PdfBuild BuildReportPdf(const fs::path& dir, std::vector<std::string>* files) {
  PdfBuild b;
  if (!TexAvailable()) {
    b.message = "pdflatex not found: report.tex and the CSVs are written, no PDF";
    return b;
  }
  // Build in a private directory, then move the PDF in: an interrupted TeX run leaves no file.
  const fs::path build = dir / fmt::format(".latex.{}", static_cast<long>(::getpid()));
  fs::create_directories(build);
  for (const std::string& f : *files) fs::copy_file(dir / f, build / f, fs::copy_options::overwrite_existing);
  const int rc = RunPdflatex(build, "report");
  if (rc == 0 && fs::exists(build / "report.pdf")) {
    b.log = ReadLatexLog(build / "report.log");
    fs::rename(build / "report.pdf", dir / "report.pdf");
    files->push_back("report.pdf");
    b.built = true;
  } else {
    // Keep the log for the user; report its first error line.
    if (fs::exists(build / "latex.log")) {
      fs::copy_file(build / "latex.log", dir / "report.latex.log", fs::copy_options::overwrite_existing);
      files->push_back("report.latex.log");  // in the manifest, so a rerun may replace it
    }
    b.message = "pdflatex failed: see report.latex.log";
  }
  fs::remove_all(build);
  return b;
}

}  // namespace report
}  // namespace wip

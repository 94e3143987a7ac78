// The report's directory (report.h): judged before any work, built beside its target, moved in
// whole; a previous report is replaced only while it holds nothing but its manifest's files.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "report_internal.h"
#include "wip/cleanup.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/version.h"

namespace wip {

namespace fs = std::filesystem;

namespace report {

fs::path ReportTarget(const std::string& out_dir) {
  std::string given = out_dir;
  while (given.size() > 1 && given.back() == '/') given.pop_back();
  std::error_code ec;
  fs::path target = fs::weakly_canonical(fs::absolute(FinalTarget(given)), ec);
  if (ec) {
    throw invalid_argument("out", fmt::format("out = '{}' cannot be resolved ({}): allowed a "
                                              "directory path that can be created",
                                              out_dir, ec.message()));
  }
  if (target.filename().empty()) target = target.parent_path();
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec));
  const auto [end, unused] = std::mismatch(target.begin(), target.end(), cwd.begin(), cwd.end());
  if (target.filename().empty() || target == target.root_path() || end == target.end()) {
    throw invalid_argument("out", fmt::format("out = '{}' is the current directory, holds it or is "
                                              "the root: allowed a directory of its own, such as "
                                              "report/",
                                              out_dir));
  }
  return target;
}

fs::path StagingDirectory(const fs::path& target) {
  return target.parent_path() / fmt::format(".{}.wip-new.{}", target.filename().string(),
                                            static_cast<long>(::getpid()));
}

namespace {

// The files a previous report's manifest lists (empty when there is no manifest).
std::set<std::string> ManifestFiles(const fs::path& dir) {
  std::set<std::string> files;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(dir / kReportManifest, ec))) return files;
  std::ifstream in(dir / kReportManifest);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') files.insert(line);
  }
  return files;
}

}  // namespace

void RequireOnlyReportFiles(const fs::path& dir, const std::string& out_dir) {
  const std::set<std::string> listed = ManifestFiles(dir);
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool regular = fs::is_regular_file(e.symlink_status());
    if (!regular || !(name == kReportManifest || listed.count(name))) {
      throw invalid_choice("out",
                           fmt::format("out = '{}' holds '{}', which no previous report's "
                                       "{} lists as a file: allowed a new or empty "
                                       "directory, or a previous {} (your files are "
                                       "never deleted)",
                                       out_dir, name, kReportManifest, AnalysisMention("report")));
    }
  }
}

std::string StudyFileName(const Study& study) {
  std::string name = fs::path(study.source).filename().string();
  for (char& ch : name) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
  }
  return name;
}

void WriteManifest(const fs::path& dir, const Study& study, std::vector<std::string>* files) {
  std::string manifest = fmt::format(
      "# wip {} report of {}: the files of this report. wip report --out "
      "replaces this directory only while it holds nothing else.\n",
      LibraryVersion(), StudyFileName(study));
  files->push_back(kReportManifest);
  for (const std::string& f : *files) manifest += f + "\n";
  WriteFileAtomically((dir / kReportManifest).string(), manifest);
}

void MoveReportIntoPlace(const fs::path& staged, const fs::path& target,
                         const std::string& out_dir) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target, ec))) {
    fs::rename(staged, target);
    return;
  }
  // Move the previous report aside (renamed back on any failure or signal), judge it again (a
  // file may have appeared during the run), put the new one in, then delete the old.
  const std::string pid = std::to_string(static_cast<long>(::getpid()));
  const fs::path old =
      target.parent_path() / ("." + target.filename().string() + ".wip-old." + pid);
  fs::rename(target, old);
  RestoreGuard restore(old.string(), target.string());
  RequireOnlyReportFiles(old, out_dir);
  if (std::rename(staged.c_str(), target.c_str()) != 0) {
    throw std::runtime_error(fmt::format("cannot move the new report into {}", target.string()));
  }
  restore.Release();
  TemporaryGuard previous(old.string());  // removed now, or by a signal
}

}  // namespace report

void RequireReplaceableReport(const std::string& out_dir) {
  if (out_dir.empty()) throw invalid_argument("out", "out = '' is empty: allowed a directory path");
  RequirePathLength("out", out_dir);
  const fs::path target = report::ReportTarget(out_dir);
  RequirePathLength("out", target.string());
  // The staging directory WriteReport builds the report in, beside the target (a /proc or
  // read-only path passes every other check).
  const fs::path staging = report::StagingDirectory(target);
  std::error_code ec;
  if (fs::exists(target, ec)) {
    RequireWritableDirectory("out", target.string());
    RequireWritableDirectory("out",
                             target.parent_path().string());  // the new one is built beside it
    report::RequireOnlyReportFiles(target, out_dir);
    RequireCreatable("out", out_dir, staging.string(), true);
    return;
  }
  // A new report directory: its parent must exist and be writable, as for every output file.
  if (!fs::is_directory(target.parent_path(), ec)) {
    throw invalid_argument("out",
                           fmt::format("out = '{}': directory '{}' does not exist: allowed a path "
                                       "in an existing, writable directory",
                                       out_dir, target.parent_path().string()));
  }
  RequireWritableDirectory("out", target.parent_path().string());
  RequireCreatable("out", out_dir, staging.string(), true);
}

}  // namespace wip

// What the reliability tests of the command line share: a fresh directory, its entries and bytes,
// the tiny study, a watchdog's limit, and stand-ins on the PATH for pdflatex.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "test_utilities/run_cli.h"

namespace wip::testing {

namespace fs = std::filesystem;

inline fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt::format("wip_rel_{}_{}", static_cast<long>(::getpid()), name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A tiny study: a robot whose gains do not stabilise it (no basin, no floor, an 11-point map), the
// least computation a report has, so that a test of how a report is written measures no speed.
inline constexpr const char* kTinyStudy =
    "title = \"tiny\"\n[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\n"
    "pendulum_length = 0.4\ngravity = 10\n[pid]\nmap_points = 11\n[soft]\ntau = 400\n"
    "[controller]\nk1 = 2\nk2 = 0.5\n";
// A watchdog's limit: generous, a guard against a hang on a busy machine, never a timing.
inline constexpr double kNoHang = 600.0;

// The tiny study, written beside `dir` (so that `dir` holds only what the command writes).
inline std::string TinyStudy(const fs::path& dir) {
  const fs::path study = dir.string() + ".study.toml";
  std::ofstream(study) << kTinyStudy;
  return study.string();
}

// Every file under `dir` with its bytes: a report as it stands.
inline std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    files[e.path().lexically_relative(dir).string()] = ReadFile(e.path());
  }
  return files;
}

// PATH for the scope: a directory of stand-ins first.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) : old_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", old_.c_str(), 1); }
  ScopedPath(const ScopedPath&) = delete;
  ScopedPath& operator=(const ScopedPath&) = delete;

 private:
  std::string old_;
};

// A stand-in pdflatex in `bin` running `script` (sh).
inline void StandInTex(const fs::path& bin, const std::string& script) {
  fs::create_directories(bin);
  std::ofstream(bin / "pdflatex") << "#!/bin/sh\n" << script;
  fs::permissions(bin / "pdflatex", fs::perms::owner_all);
}

}  // namespace wip::testing

// The directory a report test writes into (fresh, in this process's own temporary directory), and
// the text and key numbers of what it wrote.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "wip/report.h"

namespace wip::testing {

// NAME under this process's report directory, removed, its parent created (a report needs an
// existing parent, as on the CLI).
inline std::filesystem::path ReportDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("wip_report_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

// The whole of a file's text.
inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A report's key numbers by name.
inline std::map<std::string, double> KeyNumbers(const ReportSummary& s) {
  std::map<std::string, double> m;
  for (const auto& [k, v] : s.key_numbers) m[k] = v;
  return m;
}

}  // namespace wip::testing

// Private to lib/: the one TOML field reader of the study and robot files (toml++ stays in the
// files that include this). Every failure is wip::invalid_argument(field) with the message
// "FILE:LINE: KEY = VALUE ...: allowed RANGE".
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "wip/params.h"

namespace wip::detail {

struct TomlReader {
  std::string source;  // file name
  std::string field;   // the command-line option the file came from: "study" or "params"
  std::map<std::string, int>* lines = nullptr;  // where each key was read, when recorded

  [[noreturn]] void Fail(const std::string& key, const toml::node& node, const std::string& what) const;
  // A number in [lo, hi] (closed ends unless open_lo / open_hi).
  double Number(const std::string& key, const toml::node& node, double lo, double hi,
                bool open_lo = false, bool open_hi = false) const;
  std::vector<double> Numbers(const std::string& key, const toml::node& node, size_t min_size,
                              size_t max_size, double lo, double hi, bool open_ends = false) const;
  std::array<double, 3> Gains(const std::string& key, const toml::node& node) const;
  long Integer(const std::string& key, const toml::node& node, long lo, long hi) const;
  bool Bool(const std::string& key, const toml::node& node) const;
  std::string String(const std::string& key, const toml::node& node) const;
  void Record(const std::string& key, const toml::node& node) const;
};

// Parses a whole document, turning toml++'s parse errors into the reader's form.
toml::table ParseToml(const TomlReader& reader, const std::string& text);

// Reads the keys of a [robot] table (names `prefix` + key in messages) and validates the robot as a
// whole, naming the key and line of the value that is out of range.
PhysicalRobot ReadRobotTable(const TomlReader& reader, const toml::table& table,
                             const std::string& prefix);

}  // namespace wip::detail

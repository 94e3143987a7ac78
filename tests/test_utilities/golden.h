// The independent reference files, copied verbatim into tests/data/reference/ from the project's
// shared reference set (README there says how each was made: sympy, mpmath at 30 digits, scipy
// DOP853/LSODA/Radau). Tests read the values by field path, so every expected number can be traced
// to a named field of a named file.
#pragma once

#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "wip/model.h"

namespace wip::testing {

inline const nlohmann::json& LoadReference(const std::string& file) {
  static std::map<std::string, nlohmann::json> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    std::ifstream in(std::string(WIP_TEST_DATA_DIR) + "/reference/" + file);
    it = cache.emplace(file, nlohmann::json::parse(in)).first;
  }
  return it->second;
}
inline const nlohmann::json& GoldenSmooth() { return LoadReference("golden_smooth.json"); }
inline const nlohmann::json& GoldenSoft() { return LoadReference("golden_soft.json"); }

// Model names of the reference files -> the toolkit's presets.
inline Preset PresetOfReference(const std::string& name) {
  if (name == "P") return Preset::kPaper;
  if (name == "A") return Preset::kPhysical;
  return Preset::kPhysicalL;
}

}  // namespace wip::testing

#include "wip/io.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "wip/error.h"

namespace wip {

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string tmp = fmt::format("{}.tmp.{}", path, static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", path));
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(fmt::format("cannot write {}", path));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot rename {} to {}", tmp, path));
  }
}

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{:.17g}", value);
}

CsvTable::CsvTable(std::vector<std::string> columns, std::vector<std::string> provenance)
    : columns_(std::move(columns)), provenance_(std::move(provenance)) {}

void CsvTable::AddRow(const std::vector<double>& values) {
  std::vector<std::string> cells;
  cells.reserve(values.size());
  for (double v : values) cells.push_back(FormatNumber(v));
  AddTextRow(cells);
}

void CsvTable::AddTextRow(const std::vector<std::string>& cells) {
  if (cells.size() != columns_.size()) {
    throw std::logic_error(fmt::format("CSV row has {} cells, table has {} columns", cells.size(),
                                       columns_.size()));
  }
  rows_.push_back(fmt::format("{}", fmt::join(cells, ",")));
}

std::string CsvTable::ToString() const {
  std::string out;
  for (const auto& line : provenance_) out += "# " + line + "\n";
  out += fmt::format("{}\n", fmt::join(columns_, ","));
  for (const auto& row : rows_) out += row + "\n";
  return out;
}

}  // namespace wip

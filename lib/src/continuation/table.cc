// A branch read and written (continuation.h): its special points by kind, and the CSV table, one
// row a point with the special points marked, that `wip continue --out` writes and the report's
// continuation figures read.
#include <algorithm>

#include <fmt/format.h>

#include "wip/continuation.h"

namespace wip {

const SpecialPoint* FirstSpecialPoint(const Branch& b, SpecialKind kind) {
  const auto it = std::find_if(b.special_points.begin(), b.special_points.end(),
                               [&](const SpecialPoint& p) { return p.kind == kind; });
  return it == b.special_points.end() ? nullptr : &*it;
}

std::string_view PointType(const Branch& b, const ContinuationPoint& p) {
  const bool cycles = b.curve == CurveKind::kCycles || b.curve == CurveKind::kStickSlip;
  if (cycles && p.period) return p.stable ? "stable_cycle" : "unstable_cycle";
  return ToString(p.type);
}

CsvTable BranchTable(const Branch& b, std::vector<std::string> provenance) {
  std::vector<std::string> cols = {std::string(ToString(b.parameter))};
  if (b.parameter2) cols.emplace_back(ToString(*b.parameter2));
  const int n = b.pid ? 3 : 2;
  for (const char* c : {"alpha", "A", "type"}) cols.emplace_back(c);
  for (int i = 0; i < n; ++i) {
    cols.push_back(fmt::format("eig{}_re", i + 1));
    cols.push_back(fmt::format("eig{}_im", i + 1));
  }
  cols.emplace_back("special");
  cols.emplace_back("lyapunov_coefficient");
  const bool cycles = b.curve == CurveKind::kCycles || b.curve == CurveKind::kStickSlip;
  std::size_t multipliers = 0;
  for (const ContinuationPoint& p : b.points) multipliers = std::max(multipliers, p.multipliers.size());
  if (cycles) {
    for (const char* c : {"period", "dwell", "amplitude_alpha", "amplitude_beta_dot", "stable"}) {
      cols.emplace_back(c);
    }
    for (std::size_t i = 0; i < multipliers; ++i) {
      cols.push_back(fmt::format("mult{}_re", i + 1));
      cols.push_back(fmt::format("mult{}_im", i + 1));
    }
  }
  const auto cell = [](const std::optional<double>& x) {
    return x ? FormatNumber(*x) : std::string(kNone);
  };
  CsvTable t(cols, std::move(provenance));
  for (const ContinuationPoint& p : b.points) {
    std::vector<std::string> row = {FormatNumber(p.parameter)};
    if (b.parameter2) row.push_back(cell(p.parameter2));
    row.push_back(FormatNumber(p.alpha));
    row.push_back(FormatNumber(p.A));
    row.emplace_back(PointType(b, p));
    for (int i = 0; i < n; ++i) {
      const bool has = i < static_cast<int>(p.eigenvalues.size());
      row.push_back(has ? FormatNumber(p.eigenvalues[i].real()) : kNone);
      row.push_back(has ? FormatNumber(p.eigenvalues[i].imag()) : kNone);
    }
    row.emplace_back(p.special ? std::string(ToString(*p.special)) : std::string(kNone));
    row.push_back(cell(p.lyapunov_coefficient));
    if (cycles) {
      row.push_back(cell(p.period));
      row.push_back(cell(p.dwell));
      row.push_back(p.amplitude ? FormatNumber(p.amplitude->alpha) : kNone);
      row.push_back(p.amplitude ? FormatNumber(p.amplitude->beta_dot) : kNone);
      row.emplace_back(p.stable ? "true" : "false");
      for (std::size_t i = 0; i < multipliers; ++i) {
        const bool has = i < p.multipliers.size();
        row.push_back(has ? FormatNumber(p.multipliers[i].real()) : kNone);
        row.push_back(has ? FormatNumber(p.multipliers[i].imag()) : kNone);
      }
    }
    t.AddTextRow(row);
  }
  return t;
}

}  // namespace wip

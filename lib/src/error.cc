#include "wip/error.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace wip {
namespace {
std::string Bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", v);
}
}  // namespace

namespace {
std::string OneLine(const std::string& message) {
  std::string out;
  for (unsigned char ch : message) {
    if (ch < 0x20 || ch == 0x7f) {
      out += fmt::format("\\x{:02x}", ch);
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out;
}
}  // namespace

invalid_argument::invalid_argument(std::string field, const std::string& message)
    : std::invalid_argument(OneLine(message)), field_(std::move(field)) {}

void RequireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) {
    throw invalid_argument(field, fmt::format("{} = {} is not a finite number: allowed any finite "
                                              "value", field, value));
  }
}

void RequireInRange(const std::string& field, double value, double lo, double hi, bool lo_closed,
                    bool hi_closed) {
  const std::string range = fmt::format("{}{}, {}{}", lo_closed ? "[" : "(", Bound(lo), Bound(hi),
                                        hi_closed ? "]" : ")");
  if (!std::isfinite(value)) {
    throw invalid_argument(field, fmt::format("{} = {} is not a finite number: allowed {}", field,
                                              value, range));
  }
  const bool ok_lo = lo_closed ? value >= lo : value > lo;
  const bool ok_hi = hi_closed ? value <= hi : value < hi;
  if (!ok_lo || !ok_hi) {
    throw invalid_argument(field, fmt::format("{} = {:g} is out of range: allowed {}", field, value,
                                              range));
  }
}

void RequirePositive(const std::string& field, double value) {
  RequireInRange(field, value, 0.0, std::numeric_limits<double>::infinity(), false, false);
}

void RequireNonNegative(const std::string& field, double value) {
  RequireInRange(field, value, 0.0, std::numeric_limits<double>::infinity(), true, false);
}

void RequireMagnitude(const std::string& field, double value, double max) {
  RequireInRange(field, value, -max, max, true, true);
}

}  // namespace wip

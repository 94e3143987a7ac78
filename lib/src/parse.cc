#include "wip/parse.h"

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "wip/error.h"

namespace wip {

double ParseReal(const std::string& field, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  // ERANGE on underflow still gives the subnormal (or 0) value, which the domain check judges.
  const bool overflow = errno == ERANGE && std::isinf(v);
  if (text.empty() || end != begin + text.size() || overflow || std::isspace(text[0])) {
    throw invalid_argument(field, fmt::format("{} = '{}' is not a number: allowed a finite real "
                                              "number such as 0.5 or 1e-3", field, text));
  }
  return v;
}

long ParseInteger(const std::string& field, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(begin, &end, 10);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || std::isspace(text[0])) {
    throw invalid_argument(field, fmt::format("{} = '{}' is not an integer: allowed a whole number "
                                              "such as 100", field, text));
  }
  return v;
}

std::vector<std::string> SplitAt(const std::string& text, char separator) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t at = text.find(separator, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

std::pair<double, double> ParseRange(const std::string& field, const std::string& text) {
  const auto colon = text.empty() ? std::string::npos : text.find(':', text[0] == '-' ? 1 : 0);
  if (colon == std::string::npos) {
    throw invalid_argument(field, fmt::format("{} = '{}' is malformed: allowed LO:HI", field, text));
  }
  const double lo = ParseReal(field, text.substr(0, colon));
  const double hi = ParseReal(field, text.substr(colon + 1));
  RequireFinite(field, lo);
  RequireFinite(field, hi);
  if (!(lo < hi)) {
    throw invalid_argument(field, fmt::format("{} = '{}' is empty: allowed LO:HI with LO < HI", field,
                                              text));
  }
  return {lo, hi};
}

std::pair<int, int> ParseGrid(const std::string& field, const std::string& text, int max_side) {
  const std::vector<std::string> parts = SplitAt(text, 'x');
  auto fail = [&] {
    return invalid_argument(field, fmt::format("{} = '{}' is malformed: allowed NxM with whole "
                                               "numbers 1 <= N, M <= {}", field, text, max_side));
  };
  if (parts.size() != 2) throw fail();
  long n = 0, m = 0;
  try {
    n = ParseInteger(field, parts[0]);
    m = ParseInteger(field, parts[1]);
  } catch (const invalid_argument&) {
    throw fail();
  }
  if (n < 1 || m < 1 || n > max_side || m > max_side) throw fail();
  return {static_cast<int>(n), static_cast<int>(m)};
}

std::string FormatWithError(double value, double error) {
  if (!std::isfinite(value) || !std::isfinite(error) || !(error > 0.0)) return fmt::format("{}", value);
  const int integer_digits =
      value == 0.0 ? 1 : std::max(1, 1 + static_cast<int>(std::floor(std::log10(std::fabs(value)))));
  const int decimals = std::clamp(static_cast<int>(std::floor(-std::log10(2.0 * error))), 0,
                                  std::max(0, 15 - integer_digits));
  return fmt::format("{:.{}f}", value, decimals);
}

}  // namespace wip

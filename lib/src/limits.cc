#include "wip/limits.h"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "wip/error.h"

namespace wip::limits {

void RequireCount(const std::string& field, long value, long lo, long hi) {
  if (value < lo || value > hi) {
    throw invalid_argument(field, fmt::format("{} = {} is out of range: allowed [{}, {}]", field,
                                              value, lo, hi));
  }
}

void RequireRunLength(const std::string& field, double tau_end) {
  RequireInRange(field, tau_end, kMinTau, kMaxTau, true, true);
}

void RequireOutputSpacing(const std::string& field, double dt_out, double tau_end) {
  if (dt_out == 0.0) return;
  const double floor = tau_end / static_cast<double>(kMaxRows);
  if (!std::isfinite(dt_out)) {
    throw invalid_argument(field, fmt::format("{} = {} is not a finite number: allowed 0 (no "
                                              "trajectory) or [{:g}, inf) for tau = {:g}", field,
                                              dt_out, floor, tau_end));
  }
  if (dt_out < floor) {
    throw invalid_argument(field, fmt::format("{} = {:g} is out of range: allowed 0 (no trajectory) "
                                              "or [{:g}, inf), at most {} samples over tau = {:g}",
                                              field, dt_out, floor, kMaxRows, tau_end));
  }
}

double AvailableMemory() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream fields(line.substr(13));
      double kib = 0.0;
      if (fields >> kib && kib > 0.0) return kib * 1024.0;
    }
  }
  return static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
}

void RequireMemory(const std::string& field, double bytes) {
  const double available = AvailableMemory();
  if (bytes > 0.5 * available) {
    throw invalid_argument(field, fmt::format("{}: the run would hold about {:.3g} GB, more than half "
                                              "of the {:.3g} GB available: allowed at most {:.3g} GB",
                                              field, bytes / 1e9, available / 1e9,
                                              0.5 * available / 1e9));
  }
}

}  // namespace wip::limits

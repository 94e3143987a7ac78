#include "wip/limits.h"

#include <unistd.h>

#include <algorithm>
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

void RequireAxis(const std::string& field, const std::string& name, double lo, double hi,
                 long points) {
  if (!(lo < hi)) {
    throw invalid_argument(field, fmt::format("{} range = {}:{} is empty: allowed LO:HI with LO "
                                              "< HI", name, lo, hi));
  }
  const double floor = kMinAxisStep * std::max({1.0, std::fabs(lo), std::fabs(hi)});
  if (!((hi - lo) / static_cast<double>(points) >= floor)) {
    throw invalid_argument(field, fmt::format("{} range = {}:{} is too narrow for {} cells: "
                                              "allowed HI - LO >= {:g}", name, lo, hi, points,
                                              floor * static_cast<double>(points)));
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

namespace {
// A number read from a one-value file such as /sys/fs/cgroup/memory.max ("max" or absent: none).
double ReadBytes(const char* path) {
  std::ifstream in(path);
  double v = 0.0;
  return in >> v ? v : -1.0;
}
}  // namespace

double AvailableMemory() {
  double available = -1.0;
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream fields(line.substr(13));
      double kib = 0.0;
      if (fields >> kib && kib > 0.0) available = kib * 1024.0;
    }
  }
  if (available < 0.0) {
    available = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
                static_cast<double>(::sysconf(_SC_PAGESIZE));
  }
  // A container's memory limit (cgroup v2) counts, less what the group already uses.
  const double limit = ReadBytes("/sys/fs/cgroup/memory.max");
  if (limit > 0.0) {
    const double used = std::max(0.0, ReadBytes("/sys/fs/cgroup/memory.current"));
    available = std::min(available, std::max(0.0, limit - used));
  }
  return available;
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

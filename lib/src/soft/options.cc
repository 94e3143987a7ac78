// The soft-ground integrators' options (soft_simulate.h): the methods by name, SoftOptions' domains.
#include <string_view>

#include <fmt/format.h>

#include "wip/enum_names.h"
#include "wip/error.h"
#include "wip/limits.h"
#include "wip/soft_simulate.h"

namespace wip {

std::string_view ToString(SoftMethod m) { return NameIn(kSoftMethodNames, m); }

SoftMethod ParseSoftMethod(std::string_view name) {
  return ValueIn(kSoftMethodNames, "method", name, " on soft ground");
}

void SoftOptions::Validate() const {
  limits::RequireRunLength("tau", tau_end);
  RequireInRange("rtol", rtol, 1e-15, 1.0, true, false);
  RequireInRange("atol", atol, 1e-300, 1.0, true, true);
  RequireInRange("step", step, tau_end * 1e-12, tau_end, true, true);
  RequireInRange("delta", delta, 1e-12, 1.0, true, true);
  if (max_steps < 1) throw invalid_argument("max_steps", "max_steps is not positive: allowed >= 1");
  if (method == SoftMethod::kNaiveSign || method == SoftMethod::kMoreauJean) {
    const double floor = tau_end / static_cast<double>(max_steps);  // the fixed steps are bounded
    if (step < floor) {
      throw invalid_argument("step", fmt::format("step = {:g} gives {:.3g} fixed steps over tau = {:g}: "
                                                 "allowed step >= tau / {} = {:g}", step,
                                                 tau_end / step, tau_end, max_steps, floor));
    }
  }
  limits::RequireOutputSpacing("dt_out", dt_out, tau_end);
  if (dt_out > 0.0) limits::RequireMemory("dt_out", (tau_end / dt_out + 1.0) * limits::kBytesPerRow);
  RequirePositive("fall_angle", fall_angle);
  RequirePositive("hysteresis", hysteresis);
  limits::RequireCount("zeno_switches", zeno_switches, 2, limits::kMaxZenoSwitches);
  RequirePositive("zeno_window", zeno_window);
  if (kicks) {
    RequireInRange("noise", kicks->amplitude, 0.0, 10.0, true, true);
    RequireInRange("kick_interval", kicks->interval, tau_end / limits::kMaxRows, tau_end, true, true);
    RequireInRange("kick_start", kicks->start, 0.0, limits::kMaxTau, true, true);
  }
}

}  // namespace wip

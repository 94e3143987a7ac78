// Controllers the tests build again and again.
#pragma once

#include "wip/control.h"

namespace wip::testing {

// PD (with an optional constant torque h0): h = h0 + k1 alpha + k2 alpha'.
inline Controller Pd(double k1, double k2, double h0 = 0.0) {
  Controller c;
  c.gains = {k1, k2, 0.0, h0};
  return c;
}

// PID: h = k1 alpha + k2 alpha' + k3 A.
inline Controller Pid(double k1, double k2, double k3) {
  Controller c;
  c.gains = {k1, k2, k3, 0.0};
  return c;
}

}  // namespace wip::testing

// Private to lib/src/digital: the scans' evaluations, without the controller's validation (a scan
// may pass a delay of more sample periods than a caller may give).
#pragma once

#include <complex>
#include <vector>

#include "wip/digital.h"

namespace wip::detail {

// A deciding multiplier and |mu| - 1, computed from M = I + T Delta without cancellation.
struct Multiplier {
  std::complex<double> mu;
  double excess = 0.0;
};
// The deciding multipliers, largest modulus first.
std::vector<Multiplier> MultipliersUnchecked(const LinearPlant& plant, const Gains& gains,
                                             const DigitalController& digital);
// max |mu| - 1 (the scans' function; -1 where there is no deciding state).
double RadiusExcessUnchecked(const LinearPlant& plant, const Gains& gains,
                             const DigitalController& digital);

}  // namespace wip::detail

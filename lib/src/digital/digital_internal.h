// Private to lib/src/digital: the scans' evaluations, without the controller's validation (a scan
// may pass a delay of more sample periods than a caller may give).
#pragma once

#include <complex>
#include <vector>

#include "wip/digital.h"

namespace wip::detail {

double SpectralRadiusUnchecked(const LinearPlant& plant, const Gains& gains,
                               const DigitalController& digital);
// The deciding multipliers, largest modulus first.
std::vector<std::complex<double>> MultipliersUnchecked(const LinearPlant& plant, const Gains& gains,
                                                       const DigitalController& digital);

}  // namespace wip::detail

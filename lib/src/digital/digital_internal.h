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

// The sampled plant over one period with the delay D = m T + delta (loop.cc, the matrices of the
// one-period map): x_{k+1} = phi x_k + late u_{k-m} + early u_{k-m-1}, x = (alpha, alpha'), and
// rate = (phi - I) / T computed without the cancellation of subtracting I (as the map's Delta).
struct SampledPlant {
  double phi[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
  double rate[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
  double late[2] = {0.0, 0.0}, early[2] = {0.0, 0.0};
  int m = 0;
  double delta = 0.0;
};
SampledPlant SamplePlant(const LinearPlant& plant, const DigitalController& digital);

}  // namespace wip::detail

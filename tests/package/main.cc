// Prints the paper preset's flat-ground threshold; the test compares it with the reference. It
// includes core headers only (equilibria.h), as it links wip::core alone.
#include <cstdio>

#include "wip/equilibria.h"

int main() {
  const wip::Model m(wip::Params(10.0, 0.2), wip::Preset::kPaper);
  std::printf("%.10f\n", wip::K1Threshold(m));
  return 0;
}

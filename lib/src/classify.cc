#include "wip/classify.h"

#include <algorithm>
#include <cmath>

namespace wip {

std::string_view ToString(EquilibriumType type) { return NameIn(kEquilibriumTypeNames, type); }

EquilibriumType ClassifyByEigenvalues(const std::vector<std::complex<double>>& eigenvalues,
                                      double scale) {
  const double zero = 1e-12 * std::max(1.0, scale);
  int positive = 0, negative = 0;
  bool complex_pair = false;
  for (const auto& l : eigenvalues) {
    if (!std::isfinite(l.real()) || !std::isfinite(l.imag())) return EquilibriumType::kUndetermined;
  }
  for (const auto& l : eigenvalues) {
    if (std::fabs(l.real()) <= zero) return EquilibriumType::kNonHyperbolic;
    (l.real() > 0 ? positive : negative)++;
    if (std::fabs(l.imag()) > zero) complex_pair = true;
  }
  if (positive > 0 && negative > 0) return EquilibriumType::kSaddle;
  if (positive == 0) return complex_pair ? EquilibriumType::kStableFocus : EquilibriumType::kStableNode;
  return complex_pair ? EquilibriumType::kUnstableFocus : EquilibriumType::kUnstableNode;
}

}  // namespace wip

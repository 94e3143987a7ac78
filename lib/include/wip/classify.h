// Types of equilibria of the phase flow and their names (STYLE.md practice 15: enums print
// themselves, so CSV and LaTeX writers never hand-code labels).
#pragma once

#include <complex>
#include <string_view>
#include <vector>

#include "wip/enum_names.h"
namespace wip {

enum class EquilibriumType {
  kSaddle,
  kStableFocus,
  kStableNode,
  kUnstableFocus,
  kUnstableNode,
  kCenter,
  kNonHyperbolic,
  kUndetermined,  // an eigenvalue is not finite: no verdict (never a stable label)
};
inline constexpr EnumName<EquilibriumType> kEquilibriumTypeNames[] = {
    {EquilibriumType::kSaddle, "saddle"},
    {EquilibriumType::kStableFocus, "stable_focus"},
    {EquilibriumType::kStableNode, "stable_node"},
    {EquilibriumType::kUnstableFocus, "unstable_focus"},
    {EquilibriumType::kUnstableNode, "unstable_node"},
    {EquilibriumType::kCenter, "center"},
    {EquilibriumType::kNonHyperbolic, "non_hyperbolic"},
    {EquilibriumType::kUndetermined, "undetermined"},
};
std::string_view ToString(EquilibriumType type);

// Classification from eigenvalues; `scale` sets what counts as a zero real part
// (|re| <= 1e-12 scale).
EquilibriumType ClassifyByEigenvalues(const std::vector<std::complex<double>>& eigenvalues,
                                      double scale = 1.0);

}  // namespace wip

// One-parameter continuation: equilibria and their types, the stability-region area, and the
// thresholds as functions of k1, k2, h0, eps, zeta or rho (the paper's "change of the area of the
// stability on the horizontal and on the inclined line"), with folds located exactly (G = G' = 0).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "wip/digital_parameter.h"
#include "wip/enum_names.h"
#include "wip/equilibria.h"
#include "wip/folds.h"
#include "wip/parallel.h"
#include "wip/parameter.h"
#include "wip/separatrix.h"

namespace wip {

// kSpectralRadius: the digital loop's spectral radius and verdict (digital_parameter.h
// DigitalVerdictAt), the one quantity of a sweep in sample_period, delay or delay_fraction.
enum class SweepQuantity { kEquilibria, kArea, kThreshold, kSpectralRadius };
inline constexpr EnumName<SweepQuantity> kSweepQuantityNames[] = {
    {SweepQuantity::kEquilibria, "equilibria"},
    {SweepQuantity::kArea, "area"},
    {SweepQuantity::kThreshold, "threshold"},
    {SweepQuantity::kSpectralRadius, "spectral_radius"},
};
std::string_view ToString(SweepQuantity q);
SweepQuantity ParseSweepQuantity(std::string_view name);  // throws invalid_argument("quantity")

struct SweepOptions {
  Parameter parameter = Parameter::kK1;
  double from = 0.5, to = 3.0;
  int steps = 50;  // number of values, >= 2
  SweepQuantity quantity = SweepQuantity::kEquilibria;
  int threads = 0;
  // The digital loop's settings (quantity spectral_radius): the parameter swept overrides its own.
  DigitalController digital;
  // Throws invalid_argument naming the field: a digital parameter with another quantity (which
  // the continuous law's equilibria decide, T, D and R change nothing), or spectral_radius where
  // the loop is not sampled (no sample period given, and the sweep is not in it).
  void Validate() const;
};

struct SweepRow {
  double value = 0.0;
  std::vector<Equilibrium> equilibria;  // quantity equilibria (and area, for the count)
  // quantity area: the bounding separatrix of the k2 = 0 flow
  SeparatrixKind kind = SeparatrixKind::kNone;
  double area = 0.0, level = 0.0, alpha_dot_max = 0.0;
  // quantity threshold
  double k1_threshold = 0.0;  // flat-ground pitchfork (ERRATA row 25) of the model at this value
  bool has_k1_fold = false;   // incline saddle-node in k1 (eps != 0)
  double k1_fold = 0.0;
  bool has_eps_max = false;   // largest eps with three equilibria at the gains' k1
  double eps_max = 0.0;
  // quantity spectral_radius: the digital loop at this value
  DigitalVerdict loop;
};

struct SweepSummary {
  std::vector<SweepRow> rows;
  std::vector<Fold> folds;  // exact saddle-node points along the sweep (k1, eps, h0, zeta, rho)
  std::string message;
};

SweepSummary Sweep(const Model& model, const Controller& controller, const SweepOptions& options,
                   const ProgressCallback& progress = {});

}  // namespace wip

// Gain-plane (or parameter-plane) stability maps: over any two of k1, k2, k3, h0, eps, zeta, rho,
// the spectral abscissa of the linearized closed loop, its Routh-Hurwitz verdict, or the caught
// area of a basin grid, in parallel; and the exact stability boundary, traced as points where the
// spectral abscissa crosses zero (root-found along every grid row and column). Under the digital
// loop (digital.h: an axis is sample_period, delay or delay_fraction, or the controller samples,
// delays or filters), the exact stability of the sampled loop instead: every deciding multiplier
// |mu| < 1 (at T = 0 the continuous loop's verdict under the delay), its boundary traced where
// max|mu| - 1 crosses zero.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "wip/enum_names.h"
#include "wip/basin.h"
#include "wip/digital.h"
#include "wip/parallel.h"
#include "wip/sweep.h"

namespace wip {

// kSpectralRadius is the digital loop's map (and the only metric it has).
enum class MapMetric { kSpectralAbscissa, kHurwitz, kBasinArea, kSpectralRadius };
inline constexpr EnumName<MapMetric> kMapMetricNames[] = {
    {MapMetric::kSpectralAbscissa, "spectral_abscissa"},
    {MapMetric::kHurwitz, "hurwitz"},
    {MapMetric::kBasinArea, "basin_area"},
    {MapMetric::kSpectralRadius, "spectral_radius"},
};
std::string_view ToString(MapMetric m);
MapMetric ParseMapMetric(std::string_view name);  // throws invalid_argument("metric")

struct MapAxis {
  Parameter parameter = Parameter::kK2;
  double lo = 0.0, hi = 1.0;
  int points = 50;  // >= 2
};
// Parses NAME:LO:HI:N (NAME in kMapParameterNames); throws invalid_argument(field).
MapAxis ParseMapAxis(const std::string& field, const std::string& spec);

// The basin run at every point of a kBasinArea map: the exact basin where it applies (PD, k2 > 0,
// straight rigid path), else a 50 x 50 grid on the ensemble engine; both over W1's tau = 200 (the
// saddles' unstable branches of the exact basin are decided within it).
inline BasinOptions MapPointBasin() {
  BasinOptions b;
  b.alpha_points = b.alpha_dot_points = 50;
  b.fate.tau_end = 200.0;
  return b;
}

struct MapOptions {
  // The PID gain plane k2 x k3 over [0, 1]^2, 100 x 100 points.
  MapAxis x{Parameter::kK2, 0.0, 1.0, 100}, y{Parameter::kK3, 0.0, 1.0, 100};
  MapMetric metric = MapMetric::kSpectralAbscissa;
  int threads = 0;
  BasinOptions basin = MapPointBasin();  // for kBasinArea: the grid run at every map point
  bool trace_boundary = true;
  // The digital loop's settings that no axis varies (an axis overrides its own: a delay axis
  // drops a delay fraction and the reverse).
  DigitalController digital;
  // The map is the digital loop's: an axis is digital, or `digital` samples (T > 0), delays or
  // filters the derivative. Its metric must then be kSpectralRadius, and only then.
  bool Digital() const;
  void Validate() const;
};

struct MapSummary {
  std::vector<double> xs, ys;
  std::vector<double> spectral_abscissa;  // row-major: [iy * xs.size() + ix]
  std::vector<int> hurwitz;               // Routh-Hurwitz verdict of the characteristic polynomial
  std::vector<double> basin_area;         // kBasinArea only
  long basin_exact_points = 0;            // of them, the points whose area is ExactBasin's (the
                                          // rest are the grid's caught area)
  double stable_fraction = 0.0;
  long rhs_evaluations = 0;
  std::vector<std::array<double, 2>> boundary;  // (x, y) points with spectral abscissa = 0
  // The digital loop's map (MapOptions::Digital(); the vectors above but xs, ys and boundary are
  // then empty), row-major as above:
  bool digital = false;
  std::vector<double> spectral_radius;  // max |mu| over the deciding multipliers (1 at T = 0)
  std::vector<double> radius_excess;    // max |mu| - 1 without cancellation (0 at T = 0)
  // The function whose sign is the verdict and whose zeros are the boundary: (max|mu| - 1) / T,
  // which tends to the continuous loop's spectral abscissa as T -> 0; at T = 0 the continuous
  // loop's max(spectral abscissa, D - delay margin) (digital.h ContinuousDelayMargin).
  std::vector<double> growth_rate;
  std::vector<int> schur;               // 1: every deciding |mu| < 1 (T = 0: continuous verdict)
  // Points where the delay exceeds kMaxDelaySamples sample periods (digital.h's domain): not
  // classified (NaN, schur 0), and counted out of the stable fraction's denominator.
  long outside_domain_points = 0;
  std::string message;
};

MapSummary StabilityMap(const Model& model, const Controller& controller, const MapOptions& options,
                        const ProgressCallback& progress = {});

}  // namespace wip

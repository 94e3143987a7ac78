// Separatrices of the conservative PD flow (k2 = 0): the curves that bound the region the
// controller catches (paper sections 4-5, Theorem 2). Each is traced two independent ways: (a) as
// the level set E(alpha, alpha') = E(saddle), alpha'(alpha) in closed form, and (b) by integrating
// the saddle's unstable manifold from its eigenvector with the Fehlberg 7(8) stepper.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "wip/enum_names.h"
#include "wip/control.h"
#include "wip/model.h"

namespace wip {

enum class SeparatrixKind { kHeteroclinic, kHomoclinic, kNone };
inline constexpr EnumName<SeparatrixKind> kSeparatrixKindNames[] = {
    {SeparatrixKind::kHeteroclinic, "heteroclinic"},
    {SeparatrixKind::kHomoclinic, "homoclinic"},
    {SeparatrixKind::kNone, "none"},
};
std::string_view ToString(SeparatrixKind kind);

// The loop through one saddle: from the saddle round the center to the turning point where
// alpha' = 0 again (the other saddle for a heteroclinic pair).
struct SeparatrixLoop {
  double saddle = 0.0;
  double level = 0.0;          // E at the saddle
  bool closes = false;         // a turning point exists within the search limit
  double turning_point = 0.0;  // alpha where the curve meets alpha' = 0 again
  bool closes_in_range = false;  // the turning point lies inside the analysis interval
  double area = 0.0;           // 2 int sqrt((E_s - V)/(1 + zeta/2 sin^2 th)) dalpha (tanh-sinh)
  double alpha_dot_max = 0.0;  // largest |alpha'| on the curve
  bool bounds_region = false;  // the smaller loop: the boundary of the stability region
};

struct SeparatrixOptions {
  double lo = -M_PI;            // analysis interval for the equilibria
  double hi = M_PI;
  double search_limit = 4 * M_PI;  // how far a turning point is sought beyond the other saddle
  int curve_points = 400;       // level-set points per branch of the bounding curve
  double manifold_offset = 1e-7;  // start of the unstable manifold: saddle + offset * eigenvector
  double rtol = 1e-12;
  double atol = 1e-14;
  double sample_spacing = 2e-3;  // spacing in tau of the traced manifold samples
  // Lines alpha = value and alpha' = value on which a traced stable branch gets a sample of its
  // own where it crosses them (a window's edges: the area inside is then cut at a sample).
  std::vector<double> sample_alpha, sample_alpha_dot;
  void Validate() const;
};

struct SeparatrixSummary {
  SeparatrixKind kind = SeparatrixKind::kNone;
  std::vector<double> saddles;   // the saddle(s) of the bounding curve
  double center = 0.0;           // the equilibrium inside
  double level = 0.0;            // E on the bounding curve
  double area = 0.0;             // by quadrature of the level set
  double area_trajectory = 0.0;  // by Green's theorem on the traced manifold
  double alpha_dot_max = 0.0;
  std::array<double, 2> alpha_range{0.0, 0.0};
  // Largest distance between the level-set curve and the traced manifold, measured to first order
  // as |E(point) - level| / |grad E| over the manifold samples.
  double agreement = 0.0;
  double level_drift = 0.0;      // largest |E - level| over the manifold samples
  std::vector<SeparatrixLoop> loops;
  std::vector<std::array<double, 2>> curve;       // the bounding curve, closed, (alpha, alpha')
  std::vector<std::array<double, 2>> trajectory;  // the traced manifold samples
  std::string message;
  bool found() const { return kind != SeparatrixKind::kNone; }
};

// The separatrices of the flow with gains (k1, h0) and k2 = 0, k3 = 0 (the gains' k2 is ignored:
// the conservation law exists only for k2 = 0). Straight paths only.
SeparatrixSummary TraceSeparatrix(const Model& model, const Gains& gains,
                                  const SeparatrixOptions& options = {});

// A branch of the stable manifold of a saddle (alpha_s, 0) of the damped PD flow (k3 = 0), traced
// backward in time (Dormand-Prince 5(4) at options.rtol, atol) from alpha_s + offset * direction
// (direction: a unit stable eigenvector, either sign) until alpha leaves the interval
// (escape[0], escape[1]) or tau_max has passed. Sampled every sample_spacing in tau (coarser
// where that would pass 2e5 samples) and on every crossing of the sample lines.
struct StableBranch {
  std::vector<std::array<double, 2>> points;  // (alpha, alpha') from the saddle outward
  // At each point, G = 1/2 int (alpha dalpha' - alpha' dalpha) along the branch from the saddle:
  // the chord to the start, then integrated with the state (the area's Green integral, as
  // accurate as the curve; the chords between the samples are not used).
  std::vector<double> green;
  bool escaped = false;                       // alpha left the escape interval
  double tau = 0.0;                           // the backward time traced
};
StableBranch TraceStableBranch(const Model& model, const Controller& controller, double saddle,
                               const std::array<double, 2>& direction,
                               const std::array<double, 2>& escape, double tau_max,
                               const SeparatrixOptions& options = {});

// alpha'(alpha) >= 0 on the level E = level, or -1 where the level is not reached.
double LevelSetSpeed(const Model& model, const Gains& gains, double level, double alpha);

}  // namespace wip

// Basins of the controlled flow for k2 > 0: a grid of initial states (alpha, alpha'), each
// integrated and classified caught / fell / undecided, in parallel on all cores.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "wip/control.h"
#include "wip/digital.h"
#include "wip/ensemble.h"
#include "wip/model.h"
#include "wip/parallel.h"
#include "wip/simulate.h"

namespace wip {

struct BasinOptions {
  int alpha_points = 100;      // grid columns, >= 1
  int alpha_dot_points = 100;  // grid rows, >= 1
  double alpha_lo = -1.5, alpha_hi = 1.5;
  double alpha_dot_lo = -1.5, alpha_dot_hi = 1.5;
  FateOptions fate;            // tau, tolerances, fall angle, catch ball (target set by Basin)
  int threads = 0;             // 0 = all cores; the result does not depend on it
  bool exact = true;           // also trace the exact boundary (ExactBasin) where it applies
  bool exact_error = true;     // and estimate its area's error (the manifolds traced twice)
  Engine engine = Engine::kSimd;  // the ensemble engine's SIMD lanes, or the scalar reference
  // T > 0: the grid classified under the digital controller (ensemble.h); no exact boundary then,
  // which is the continuous flow's.
  DigitalController digital;
  void Validate() const;
};

struct BasinSummary {
  std::vector<double> alphas;      // grid columns
  std::vector<double> alpha_dots;  // grid rows
  std::vector<Fate> fates;         // row-major: fates[row * alphas.size() + column]
  long caught = 0, fell = 0, undecided = 0;
  double caught_fraction = 0.0;
  double caught_area = 0.0;        // caught cells times the cell area
  double separatrix_area = 0.0;    // area inside the k2 = 0 separatrix (0 when there is none)
  // The exact basin in the window (ExactBasin) where it applies: its area, the length L of its
  // boundary inside the window and the grid's resolution L h (h the cell diagonal), which bounds
  // |caught_area - exact_area|; exact_message says why not where it does not apply (the fields it
  // names kept as mentions, field_mention.h: SpelledText for a face, PlainText for the plain text).
  bool exact = false;
  double exact_area = 0.0;
  double exact_area_error = 0.0;  // ExactBasinSummary::area_error
  std::string exact_area_text;    // the area to the digits its error leaves correct (ExactAreaText)
  double boundary_length = 0.0;
  double grid_error_bound = 0.0;
  std::string exact_message;
  double target_alpha = 0.0;
  long rhs_evaluations = 0;
  Engine engine = Engine::kSimd;  // which engine classified the grid
  std::string simd_target;        // the SIMD lanes' instruction set (EnsembleTarget), "" for scalar
  int lanes = 1;                  // trajectories advanced at once
  std::string message;
  Fate at(int row, int column) const { return fates[row * alphas.size() + column]; }
};

// The upright's basin of the reduced PD flow (k3 = 0, k2 > 0, straight rigid path) inside the
// window of `options`, exactly: its boundary is the stable manifolds of the saddles beside the
// target, traced backward in time (TraceStableBranch) and closed with the window's edges; the area
// is 1/2 of the integral of (alpha dalpha' - alpha' dalpha) round it (Green's theorem), carried
// as a state of the manifolds' integration (StableBranch::green) and cut at the samples on the
// window's edges, so that the arcs' and the edges' terms add up to the closed curve's integral.
// The manifolds' rtol is a hundredth of the grid's (options.fate.rtol), at most 1e-10; the area is
// then good to about 1e-10 (tests/data/reference/exact_basin_area.py) and tightens with it.
struct ExactBasinSummary {
  bool closed = false;      // the region was closed: area and length hold; else message says why
  double area = 0.0;
  // Estimate of |area - exact|: |area - the area at 10 x the manifolds' rtol| (at least 1e-14 of
  // the window); 0 where not estimated (options.exact_error false).
  double area_error = 0.0;
  double length = 0.0;      // of the manifold arcs inside the window
  std::vector<double> saddles;
  std::vector<std::vector<std::array<double, 2>>> arcs;  // inside the window, basin on the left
  std::string message;  // may name fields (field_mention.h: SpelledText, PlainText)
};
// Never throws: a failure of the tracing is an unclosed region whose message says what failed.
ExactBasinSummary ExactBasin(const Model& model, const Controller& controller,
                             const BasinOptions& options);
// The area to the digits its error estimate leaves correct, with the estimate ("2.10567112 +-
// 3e-10"; FormatWithError), or to 6 decimals where there is no estimate.
std::string ExactAreaText(const ExactBasinSummary& e);

BasinSummary Basin(const Model& model, const Controller& controller, const BasinOptions& options,
                   const ProgressCallback& progress = {});

}  // namespace wip

// Basins of the controlled flow for k2 > 0: a grid of initial states (alpha, alpha'), each
// integrated and classified caught / fell / undecided, in parallel on all cores.
#pragma once

#include <string>
#include <vector>

#include "wip/control.h"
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
  double target_alpha = 0.0;
  long rhs_evaluations = 0;
  std::string message;
  Fate at(int row, int column) const { return fates[row * alphas.size() + column]; }
};

BasinSummary Basin(const Model& model, const Controller& controller, const BasinOptions& options,
                   const ProgressCallback& progress = {});

}  // namespace wip

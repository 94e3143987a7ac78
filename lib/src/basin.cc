#include "wip/basin.h"

#include <atomic>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/limits.h"
#include "wip/parallel.h"
#include "wip/separatrix.h"

namespace wip {

void BasinOptions::Validate() const {
  limits::RequireCount("grid", alpha_points, 1, limits::kMaxAxisPoints);
  limits::RequireCount("grid", alpha_dot_points, 1, limits::kMaxAxisPoints);
  limits::RequireCount("grid", static_cast<long>(alpha_points) * alpha_dot_points, 1,
                       limits::kMaxCells);
  limits::RequireMemory("grid", static_cast<double>(alpha_points) * alpha_dot_points * limits::kBytesPerRow);
  RequireMagnitude("alpha", alpha_lo, limits::kMaxAngle);
  RequireMagnitude("alpha", alpha_hi, limits::kMaxAngle);
  RequireMagnitude("alpha_dot", alpha_dot_lo, limits::kMaxAngle);
  RequireMagnitude("alpha_dot", alpha_dot_hi, limits::kMaxAngle);
  if (!(alpha_lo < alpha_hi)) throw invalid_argument("alpha", "alpha range is empty: allowed LO:HI with LO < HI");
  if (!(alpha_dot_lo < alpha_dot_hi)) {
    throw invalid_argument("alpha_dot", "alpha-dot range is empty: allowed LO:HI with LO < HI");
  }
  ValidateThreads(threads);
  fate.Validate();
}

namespace {
// Cell centres of n equal cells on [lo, hi].
std::vector<double> Centres(double lo, double hi, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * (i + 0.5) / n;
  return v;
}
}  // namespace

BasinSummary Basin(const Model& model, const Controller& controller, const BasinOptions& options,
                   const ProgressCallback& progress) {
  options.Validate();
  controller.Validate();
  BasinSummary s;
  s.alphas = Centres(options.alpha_lo, options.alpha_hi, options.alpha_points);
  s.alpha_dots = Centres(options.alpha_dot_lo, options.alpha_dot_hi, options.alpha_dot_points);
  s.target_alpha = NearestEquilibrium(model, controller.gains);
  FateOptions fo = options.fate;
  fo.target_alpha = s.target_alpha;
  const size_t nx = s.alphas.size(), ny = s.alpha_dots.size();
  s.fates.assign(nx * ny, Fate::kUndecided);
  std::vector<long> evaluations(ny, 0);
  ParallelFor(
      ny, options.threads,
      [&](size_t row) {
        for (size_t col = 0; col < nx; ++col) {
          const FateResult r =
              ClassifyInitialState(model, controller, s.alphas[col], s.alpha_dots[row], fo);
          s.fates[row * nx + col] = r.fate;
          evaluations[row] += r.rhs_evaluations;
        }
      },
      progress ? ProgressCallback([&](size_t done, size_t total) { progress(done * nx, total * nx); })
               : ProgressCallback());
  for (Fate f : s.fates) {
    if (f == Fate::kCaught) ++s.caught;
    if (f == Fate::kFell) ++s.fell;
    if (f == Fate::kUndecided) ++s.undecided;
  }
  for (long e : evaluations) s.rhs_evaluations += e;
  s.caught_fraction = static_cast<double>(s.caught) / static_cast<double>(s.fates.size());
  const double cell = (options.alpha_hi - options.alpha_lo) / nx *
                      (options.alpha_dot_hi - options.alpha_dot_lo) / ny;
  s.caught_area = cell * static_cast<double>(s.caught);
  if (model.is_straight() && !controller.is_pid()) {
    const SeparatrixSummary sep = TraceSeparatrix(model, controller.gains);
    if (sep.found()) s.separatrix_area = sep.area;
  }
  s.message = fmt::format("{} trajectories: {} caught, {} fell, {} undecided", s.fates.size(),
                          s.caught, s.fell, s.undecided);
  return s;
}

}  // namespace wip

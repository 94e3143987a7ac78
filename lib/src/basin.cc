#include "wip/basin.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>
#include <utility>

#include <fmt/format.h>

#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/invariants.h"
#include "wip/limits.h"
#include "wip/parallel.h"
#include "wip/parse.h"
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
  limits::RequireAxis("alpha", "alpha", alpha_lo, alpha_hi, alpha_points);
  limits::RequireAxis("alpha_dot", "alpha-dot", alpha_dot_lo, alpha_dot_hi, alpha_dot_points);
  ValidateThreads(threads);
  fate.Validate();
  digital.Validate();
}

namespace {
// Cell centres of n equal cells on [lo, hi].
std::vector<double> Centres(double lo, double hi, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * (i + 0.5) / n;
  return v;
}

using Point = std::array<double, 2>;
using Polyline = std::vector<Point>;

// The (alpha, alpha') window of the grid.
struct Window {
  Point lo, hi;
  double width(int k) const { return hi[k] - lo[k]; }
  double area() const { return width(0) * width(1); }
};

// 1/2 sum (x_i y_{i+1} - x_{i+1} y_i): Green's theorem, area = 1/2 oint (x dy - y dx), on a polyline.
double GreenIntegral(const Polyline& p) {
  double sum = 0.0;
  for (size_t i = 0; i + 1 < p.size(); ++i) sum += p[i][0] * p[i + 1][1] - p[i + 1][0] * p[i][1];
  return 0.5 * sum;
}

double Length(const Polyline& p) {
  double sum = 0.0;
  for (size_t i = 0; i + 1 < p.size(); ++i) sum += std::hypot(p[i + 1][0] - p[i][0], p[i + 1][1] - p[i][1]);
  return sum;
}

// Liang-Barsky: the part [t0, t1] of the segment p + t (q - p), 0 <= t <= 1, inside the window.
bool ClipSegment(const Point& p, const Point& q, const Window& w, double* t0, double* t1) {
  *t0 = 0.0;
  *t1 = 1.0;
  for (int k = 0; k < 2; ++k) {
    const double d = q[k] - p[k];
    const std::array<std::array<double, 2>, 2> sides{{{-d, p[k] - w.lo[k]}, {d, w.hi[k] - p[k]}}};
    for (const auto& [pk, qk] : sides) {
      if (pk == 0.0) {
        if (qk < 0.0) return false;
        continue;
      }
      if (pk < 0.0) *t0 = std::max(*t0, qk / pk);
      else *t1 = std::min(*t1, qk / pk);
    }
  }
  return *t0 <= *t1;
}

// A curve with the Green integral along it: green[j] - green[i] is 1/2 int (x dy - y dx) from
// point i to point j along the curve.
struct GreenCurve {
  Polyline points;
  std::vector<double> green;
};

// A piece of a curve inside the window and its Green integral.
struct Arc {
  Polyline points;
  double green = 0.0;
};

// The pieces of a curve inside the window, each from where it enters to where it leaves; a piece
// of zero length (the curve touching an edge) is dropped. A segment wholly inside adds its
// integrated Green term; one the window cuts (a crossing that has no sample of its own on the
// edge) the chord's, good to the chord's sagitta times its length.
std::vector<Arc> ClipToWindow(const GreenCurve& curve, const Window& w) {
  std::vector<Arc> arcs;
  Arc arc;
  auto close = [&] {
    if (arc.points.size() >= 2 && Length(arc.points) > 0.0) arcs.push_back(arc);
    arc = Arc{};
  };
  const Polyline& c = curve.points;
  for (size_t i = 0; i + 1 < c.size(); ++i) {
    const Point& p = c[i];
    const Point& q = c[i + 1];
    double t0, t1;
    if (!ClipSegment(p, q, w, &t0, &t1)) continue;
    auto at = [&](double t) { return Point{p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])}; };
    const Point a = at(t0), b = at(t1);
    if (arc.points.empty()) arc.points.push_back(a);
    if (b != arc.points.back()) arc.points.push_back(b);
    arc.green += t0 == 0.0 && t1 == 1.0 ? curve.green[i + 1] - curve.green[i]
                                        : 0.5 * (a[0] * b[1] - b[0] * a[1]);
    if (t1 < 1.0) close();
  }
  close();
  return arcs;
}

// Distance of a point to the window's edge (0 on it).
double EdgeDistance(const Point& p, const Window& w) {
  return std::min({std::fabs(p[0] - w.lo[0]), std::fabs(p[0] - w.hi[0]), std::fabs(p[1] - w.lo[1]),
                   std::fabs(p[1] - w.hi[1])});
}

// Position of a point of the edge counter-clockwise from the corner (lo, lo): [0, 1) the bottom
// edge, [1, 2) the right, [2, 3) the top, [3, 4) the left.
double EdgePosition(const Point& p, const Window& w) {
  const double u = std::clamp((p[0] - w.lo[0]) / w.width(0), 0.0, 1.0);
  const double v = std::clamp((p[1] - w.lo[1]) / w.width(1), 0.0, 1.0);
  const std::array<double, 4> gap{std::fabs(p[1] - w.lo[1]), std::fabs(p[0] - w.hi[0]),
                                  std::fabs(p[1] - w.hi[1]), std::fabs(p[0] - w.lo[0])};
  const int edge = static_cast<int>(std::min_element(gap.begin(), gap.end()) - gap.begin());
  const std::array<double, 4> position{u, 1.0 + v, 3.0 - u, 4.0 - v};
  return std::fmod(position[edge], 4.0);
}

Point Corner(int k, const Window& w) {
  const std::array<Point, 4> corners{{{w.lo[0], w.lo[1]}, {w.hi[0], w.lo[1]}, {w.hi[0], w.hi[1]},
                                      {w.lo[0], w.hi[1]}}};
  return corners[k % 4];
}

// The window's edge counter-clockwise from a (at position sa) to b (at sb), corners included.
Polyline EdgePath(const Point& a, double sa, const Point& b, double sb, const Window& w) {
  if (sb < sa) sb += 4.0;
  Polyline path{a};
  for (int k = static_cast<int>(std::floor(sa)) + 1; k < sb; ++k) path.push_back(Corner(k, w));
  path.push_back(b);
  return path;
}

// Why the planar exact basin does not apply to the flow, or empty where it does.
std::string WhyNotPlanar(const Model& m, const Controller& c) {
  if (c.is_pid()) return "PID (k3 != 0): the flow is 3-D in (alpha, alpha', A), its basin is the grid's";
  if (!(c.gains.k2 > 0.0)) {
    return "k2 <= 0: without damping the boundary is the k2 = 0 separatrix (separatrix_area), not "
           "stable manifolds";
  }
  if (c.torque_limit) return "a torque limit saturates h: the saddles of the saturated flow are not located";
  if (!m.is_straight() || m.is_soft()) {
    return "the planar reduced flow needs a straight rigid path: allowed " +
           FieldMention("surface", {"flat", "incline"});
  }
  return {};
}

// The largest E(alpha, alpha') over the window: E = K alpha'^2 + V is largest at the window's
// largest |alpha'| for each alpha (sampled finely in alpha).
double WindowEnergyMax(const Model& m, const Gains& g, const Window& w) {
  const double v = std::max(std::fabs(w.lo[1]), std::fabs(w.hi[1]));
  const int n = 4000;
  double e = -INFINITY;
  for (int i = 0; i <= n; ++i) e = std::max(e, ConservationLaw(m, g, w.lo[0] + w.width(0) * i / n, v));
  return e;
}

// The eigenvalues lambda_s < 0 < lambda_u of J = [[0, 1], [a, b]] at a saddle: lambda^2 - b lambda - a = 0.
std::array<double, 2> SaddleEigenvalues(const Model& m, const Controller& c, double saddle) {
  const auto jac = ReducedJacobian(m, c, saddle, 0.0, 0.0);
  const double a = jac[1][0], b = jac[1][1], root = std::sqrt(b * b + 4.0 * a);
  return {0.5 * (b - root), 0.5 * (b + root)};
}

// The fate of the saddle's unstable branch towards the target, u = sign (1, lambda_u) / |.|: its
// stable manifold bounds the basin only where that branch is caught (past the saddle the other
// branch falls). On an incline the branch of the higher saddle may cross the lower one and fall.
Fate InwardBranchFate(const Model& m, const Controller& c, double saddle, double target,
                      const FateOptions& o) {
  const double lambda_u = SaddleEigenvalues(m, c, saddle)[1];
  const double sign = target > saddle ? 1.0 : -1.0, offset = 1e-6 / std::hypot(1.0, lambda_u);
  return ClassifyInitialState(m, c, saddle + sign * offset, sign * offset * lambda_u, o).fate;
}

// The manifolds' tolerance: a hundredth of the grid's (--rtol), at most 1e-10 (the area is then
// good to about 1e-10, measured against tests/data/reference/exact_basin_area.py).
double ManifoldRtol(const FateOptions& fate) { return std::clamp(1e-2 * fate.rtol, 1e-14, 1e-10); }

// The stable manifold of a saddle as one curve through it, oriented so that the basin is on its
// left: the unstable branch into the basin, u, points to the left of the curve's tangent t at the
// saddle (t x u > 0): t = sign (1, lambda_s) / |.|. Sampled every 1e-3 in tau (the boundary's
// arcs and length) and where it crosses the window's edge lines (the area's cuts).
bool StableCurve(const Model& m, const Controller& c, double saddle, double target,
                 const std::array<double, 2>& escape, double tau_max, const Window& w, double rtol,
                 GreenCurve* curve) {
  const double lambda_s = SaddleEigenvalues(m, c, saddle)[0];
  const double sign = target > saddle ? 1.0 : -1.0;
  const double norm = std::hypot(1.0, lambda_s);
  const Point t{sign / norm, sign * lambda_s / norm};
  SeparatrixOptions so;
  so.rtol = rtol;
  so.atol = 1e-2 * rtol;
  so.sample_spacing = 1e-3;
  so.sample_alpha = {w.lo[0], w.hi[0]};
  so.sample_alpha_dot = {w.lo[1], w.hi[1]};
  const StableBranch ahead = TraceStableBranch(m, c, saddle, t, escape, tau_max, so);
  const StableBranch behind = TraceStableBranch(m, c, saddle, {-t[0], -t[1]}, escape, tau_max, so);
  if (!ahead.escaped || !behind.escaped) return false;
  // Along the curve (behind's far end, the saddle, ahead's far end) the integral from u to v is
  // C(v) - C(u), C the outward Green integral of the point's own branch from the saddle.
  curve->points.assign(behind.points.rbegin(), behind.points.rend());
  curve->green.assign(behind.green.rbegin(), behind.green.rend());
  curve->points.insert(curve->points.end(), ahead.points.begin() + 1, ahead.points.end());
  curve->green.insert(curve->green.end(), ahead.green.begin() + 1, ahead.green.end());
  return true;
}

// The basin inside the window from its boundary arcs (basin on their left): round each arc, then
// from where it leaves counter-clockwise along the edge to where the next arc enters.
bool CloseRegion(const std::vector<Arc>& arcs, const Window& w, double* area, std::string* why) {
  struct End {
    double position;
    bool leaves;
    Point point;
  };
  std::vector<End> ends;
  *area = 0.0;
  for (const Arc& arc : arcs) {
    const double tol = 1e-9 * std::max(w.width(0), w.width(1));
    const Point &front = arc.points.front(), &back = arc.points.back();
    if (EdgeDistance(front, w) > tol || EdgeDistance(back, w) > tol) {
      *why = "a boundary arc ends inside the window";
      return false;
    }
    ends.push_back({EdgePosition(front, w), false, front});
    ends.push_back({EdgePosition(back, w), true, back});
    *area += arc.green;
  }
  std::sort(ends.begin(), ends.end(), [](const End& x, const End& y) { return x.position < y.position; });
  for (size_t i = 0; i < ends.size(); ++i) {
    if (!ends[i].leaves) continue;
    const End& next = ends[(i + 1) % ends.size()];
    if (next.leaves) {
      *why = "the boundary arcs do not alternate along the window's edge";
      return false;
    }
    *area += GreenIntegral(EdgePath(ends[i].point, ends[i].position, next.point, next.position, w));
  }
  const double tol = 1e-9 * w.area();
  if (*area < -tol || *area > w.area() + tol) {
    *why = fmt::format("the closed region's area {:.6g} lies outside [0, {:.6g}]", *area, w.area());
    return false;
  }
  return true;
}

// The region bounded by the stable manifolds of s->saddles traced at rtol and the window: its
// area, arcs and length in *s; false where it does not close (s->message says why).
bool BoundedArea(const Model& model, const Controller& controller, const Window& w, double target,
                 const std::array<double, 2>& escape, const FateOptions& fo, double rtol,
                 ExactBasinSummary* s) {
  const double tau_max = 2000.0;
  std::vector<Arc> arcs;
  for (double saddle : s->saddles) {
    GreenCurve curve;
    if (!StableCurve(model, controller, saddle, target, escape, tau_max, w, rtol, &curve)) {
      s->message = fmt::format("a stable manifold of the saddle at alpha = {:.6g} did not leave the "
                               "window in tau = {:g}", saddle, tau_max);
      return false;
    }
    for (Arc& arc : ClipToWindow(curve, w)) arcs.push_back(std::move(arc));
  }
  s->arcs.clear();
  s->length = 0.0;
  for (const Arc& arc : arcs) {
    s->arcs.push_back(arc.points);
    s->length += Length(arc.points);
  }
  if (!arcs.empty()) return CloseRegion(arcs, w, &s->area, &s->message);
  // The window lies inside the basin or outside it: its centre says which.
  const Fate f = ClassifyInitialState(model, controller, 0.5 * (w.lo[0] + w.hi[0]),
                                      0.5 * (w.lo[1] + w.hi[1]), fo).fate;
  if (f == Fate::kUndecided) {
    s->message = "no boundary crosses the window and its centre is undecided";
    return false;
  }
  s->area = f == Fate::kCaught ? w.area() : 0.0;
  return true;
}

// The exact basin's construction; throws where the tracing fails.
ExactBasinSummary TracedExactBasin(const Model& model, const Controller& controller,
                                   const BasinOptions& options) {
  ExactBasinSummary s;
  s.message = WhyNotPlanar(model, controller);
  if (!s.message.empty()) return s;
  const Window w{{options.alpha_lo, options.alpha_dot_lo}, {options.alpha_hi, options.alpha_dot_hi}};
  const double fall = std::min(options.fate.fall_angle, limits::kMaxAngle);
  if (!(std::max(std::fabs(w.lo[0]), std::fabs(w.hi[0])) < fall)) {
    s.message = "the window reaches the fall angle: the grid's caught region is cut there, not by manifolds";
    return s;
  }
  const double target = NearestEquilibrium(model, controller.gains);
  EquilibriaOptions eo;
  eo.lo = -fall;
  eo.hi = fall;
  const auto eqs = FindEquilibria(model, controller, eo).equilibria;
  const int n = static_cast<int>(eqs.size());
  int ti = -1;
  for (int i = 0; i < n; ++i) {
    if (std::fabs(eqs[i].alpha - target) < 1e-6) ti = i;
  }
  if (ti < 0) {
    s.message = fmt::format("the target alpha = {:.6g} is not among the equilibria within the fall angle", target);
    return s;
  }
  if (eqs[ti].type != EquilibriumType::kStableFocus && eqs[ti].type != EquilibriumType::kStableNode) {
    s.message = fmt::format("the target (the equilibrium nearest alpha = 0, at {:.6g}) is a {}, not a "
                            "stable focus or node: there is no basin to trace", target, ToString(eqs[ti].type));
    return s;
  }
  if (ti >= 2 || ti + 2 < n) {
    s.message = "more equilibria within the fall angle than the target and a saddle each side: "
                "the boundary is not only their stable manifolds";
    return s;
  }
  // Each side: the saddle there, or (none) the fall line, which no state of the window may reach.
  const double e_max = WindowEnergyMax(model, controller.gains, w);
  std::array<double, 2> escape{-fall, fall};
  std::vector<double> saddles;
  for (int side : {0, 1}) {
    const int i = side == 0 ? ti - 1 : ti + 1;
    const double edge = side == 0 ? -fall : fall;
    if (i < 0 || i >= n) {
      if (!(Potential(model, controller.gains, edge) > e_max)) {
        s.message = fmt::format("no saddle at alpha {} the target within the fall angle, and states of "
                                "the window can reach the fall angle there: the grid's region may be cut by it",
                                side == 0 ? "below" : "above");
        return s;
      }
      continue;
    }
    if (eqs[i].type != EquilibriumType::kSaddle) {
      s.message = fmt::format("the equilibrium beside the target at alpha = {:.6g} is a {}, not a saddle",
                              eqs[i].alpha, ToString(eqs[i].type));
      return s;
    }
    saddles.push_back(eqs[i].alpha);
    // Past the saddle and the window a traced branch does not come back (the force points out).
    escape[side] = side == 0 ? std::max(-fall, std::min(w.lo[0], eqs[i].alpha) - 0.05)
                             : std::min(fall, std::max(w.hi[0], eqs[i].alpha) + 0.05);
  }
  // The energy decreases, dE/dtau = -2 k2 f alpha'^2, only where f = p cos th + q > 0; it must
  // in the well between the saddles, where a bounded orbit other than an equilibrium would lie (past
  // a saddle the force points out: an orbit there that moves out never turns back). Where a side
  // has no saddle, the window's energy bound needs it wherever a state of the window goes.
  const bool both = saddles.size() == 2;
  const double check_lo = ti > 0 ? eqs[ti - 1].alpha : -fall;
  const double check_hi = ti + 1 < n ? eqs[ti + 1].alpha : fall;
  const std::array<double, 2> well{both ? check_lo : std::min(check_lo, w.lo[0]),
                                   both ? check_hi : std::max(check_hi, w.hi[0])};
  const Flow flow = Flow::Of(model, controller);
  for (int i = 0; i <= 1000; ++i) {
    const double alpha = well[0] + (well[1] - well[0]) * i / 1000;
    if (!(TorqueWeight(flow, std::cos(alpha - flow.sigma * flow.eps)) > 0.0)) {
      s.message = fmt::format("f = p cos th + q <= 0 at alpha = {:.6g}: the flow is not damped there", alpha);
      return s;
    }
  }
  FateOptions fo = options.fate;
  fo.target_alpha = target;
  for (double saddle : saddles) {
    const Fate f = InwardBranchFate(model, controller, saddle, target, fo);
    if (f == Fate::kUndecided) {
      s.message = fmt::format("the unstable branch of the saddle at alpha = {:.6g} towards the target "
                              "is undecided at tau = {:g}", saddle, fo.tau_end);
      return s;
    }
    if (f == Fate::kCaught) s.saddles.push_back(saddle);
  }
  // The area at the manifolds' tolerance, and at ten times it for the error estimate: the
  // error falls with the tolerance, so the difference estimates the finer area's error (measured
  // 10x above it on four reference cases). A failed loose trace leaves the area unestimated.
  const double rtol = ManifoldRtol(options.fate);
  if (!BoundedArea(model, controller, w, target, escape, fo, rtol, &s)) return s;
  if (options.exact_error) {
    ExactBasinSummary loose = s;
    if (BoundedArea(model, controller, w, target, escape, fo, 10.0 * rtol, &loose)) {
      s.area_error = std::max(std::fabs(s.area - loose.area), 1e-14 * w.area());
    }
  }
  s.closed = true;
  s.message = fmt::format("exact basin: area {} inside the window, bounded by the stable manifolds of "
                          "{} saddle(s), boundary length {:.6g} in the window", ExactAreaText(s),
                          s.saddles.size(), s.length);
  return s;
}

}  // namespace

// Never throws: the callers (a grid, a map point, a tuning objective) stand whatever befalls the
// boundary's tracing, and the message says what did.
ExactBasinSummary ExactBasin(const Model& model, const Controller& controller,
                             const BasinOptions& options) {
  options.Validate();  // bad input is refused, not folded into the message
  controller.Validate();
  RequireIdealTorque(controller, "basin (exact)");  // the reduced flow: no motor
  try {
    return TracedExactBasin(model, controller, options);
  } catch (const std::exception& x) {
    ExactBasinSummary e;
    e.message = fmt::format("the exact basin failed: {}", x.what());
    return e;
  }
}

std::string ExactAreaText(const ExactBasinSummary& e) {
  return e.area_error > 0.0 ? fmt::format("{} +- {:.1g}", FormatWithError(e.area, e.area_error), e.area_error)
                            : fmt::format("{:.6f}", e.area);
}

BasinSummary Basin(const Model& model, const Controller& controller, const BasinOptions& options,
                   const ProgressCallback& progress) {
  options.Validate();
  controller.Validate();
  RequireIdealTorque(controller, "basin");  // the reduced flow: no motor
  options.digital.ValidateWith(controller.gains);
  const bool sampled = !options.digital.continuous();
  const bool exact = options.exact && !sampled;  // the stable manifolds are the flow's
  BasinSummary s;
  s.alphas = Centres(options.alpha_lo, options.alpha_hi, options.alpha_points);
  s.alpha_dots = Centres(options.alpha_dot_lo, options.alpha_dot_hi, options.alpha_dot_points);
  s.target_alpha = NearestEquilibrium(model, controller.gains);
  FateOptions fo = options.fate;
  fo.target_alpha = s.target_alpha;
  const size_t nx = s.alphas.size(), ny = s.alpha_dots.size();
  s.fates.assign(nx * ny, Fate::kUndecided);
  // Blocks of whole rows through the ensemble engine's lanes: a lane idles only at a block's end,
  // waiting for the block's slowest trajectory (rows of 200 cells left a quarter of 32 lanes idle).
  // The blocks shrink towards the end (guided scheduling: a block is at most an eighth of a
  // thread's share, and at most half a thread's share of the rows left), so that the threads
  // finish together. A cell's fate does not depend on its block.
  // Every rank of a distribution (DistributedFor) takes its share of the blocks.
  const int ranks = CurrentDistribution() != nullptr ? CurrentDistribution()->size() : 1;
  const int threads = (options.threads > 0 ? options.threads : HardwareThreads()) * ranks;
  const size_t block_cells = std::clamp<size_t>(nx * ny / (8 * threads), 256, 4096);
  const size_t rows_per_block = std::max<size_t>(1, block_cells / nx);
  std::vector<size_t> block_start{0};
  while (block_start.back() < ny) {
    const size_t left = ny - block_start.back();
    block_start.push_back(block_start.back() +
                          std::clamp<size_t>(left / (2 * threads), 1, rows_per_block));
  }
  const size_t blocks = block_start.size() - 1;
  // The separatrix and the exact boundary are single curves: with more than one thread, traced
  // beside the grid on a thread of their own rather than after it (they were an eighth of W1's
  // time on two threads); on one thread, after it.
  std::future<std::pair<double, ExactBasinSummary>> curves = std::async(
      threads > 1 ? std::launch::async : std::launch::deferred, [&model, &controller, &options, exact] {
        double separatrix_area = 0.0;
        if (model.is_straight() && !controller.is_pid()) {
          const SeparatrixSummary sep = TraceSeparatrix(model, controller.gains);
          if (sep.found()) separatrix_area = sep.area;
        }
        ExactBasinSummary e;
        if (exact) e = ExactBasin(model, controller, options);
        return std::pair{separatrix_area, e};
      });
  std::vector<long> evaluations(blocks, 0);
  DistributedFor(
      blocks, options.threads,
      [&](size_t block) {
        const size_t row0 = block_start[block], row1 = block_start[block + 1];
        std::vector<std::array<double, 2>> cells;
        for (size_t row = row0; row < row1; ++row)
          for (size_t col = 0; col < nx; ++col) cells.push_back({s.alphas[col], s.alpha_dots[row]});
        const std::vector<FateResult> r =
            ClassifyEnsemble(model, controller, options.digital, cells, fo, options.engine);
        for (size_t i = 0; i < r.size(); ++i) {
          s.fates[row0 * nx + i] = r[i].fate;
          evaluations[block] += r[i].rhs_evaluations;
        }
      },
      [&](size_t block, Archive& ar) {  // a block: its rows' fates and its evaluation count
        const size_t row0 = block_start[block], row1 = block_start[block + 1];
        ar.Array(&s.fates[row0 * nx], (row1 - row0) * nx);
        ar(evaluations[block]);
      },
      progress ? ProgressCallback([&](size_t done, size_t) { progress(block_start[done] * nx, ny * nx); })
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
  const auto [separatrix_area, e] = curves.get();
  s.separatrix_area = separatrix_area;
  if (options.exact && sampled) {
    s.exact_message = "a sample period: the exact boundary is the continuous flow's (its stable "
                      "manifolds); the sampled loop's basin is the grid's";
  }
  if (exact) {
    s.exact = e.closed;
    s.exact_message = e.message;
    if (e.closed) {
      s.exact_area = e.area;
      s.exact_area_error = e.area_error;
      s.exact_area_text = ExactAreaText(e);
      s.boundary_length = e.length;
      s.grid_error_bound = e.length * std::hypot((options.alpha_hi - options.alpha_lo) / nx,
                                                 (options.alpha_dot_hi - options.alpha_dot_lo) / ny);
    }
  }
  s.engine = options.engine;
  if (options.engine == Engine::kSimd) {
    s.simd_target = EnsembleTarget();
    s.lanes = EnsembleLanes();
  }
  s.message = fmt::format("{} trajectories: {} caught, {} fell, {} undecided", s.fates.size(),
                          s.caught, s.fell, s.undecided);
  return s;
}

}  // namespace wip

// The soft ground's stick-slip cycle as a fixed point of its event-to-event return map
// (stick_slip_map.cc), continued in one parameter (continuation.h, issue 15 item 4b).
//
// The fixed points: z = (x, p) in R^4, F(z) = P(x; p) - x in R^3 (the entry condition beta' = 0
// is the section itself, so x has three free components and no phase condition is needed),
// Newton from the stick entry a simulation reaches after its transient, then the pseudo-arclength
// engine (engine.cc). dwell: the duration of the stick phase that starts on the section, i.e.
// per stick phase, as `wip cycle` (AnalyseCycle) reports it; the mirror phases of the flat case
// have the same dwell.
//
// The structure (the modes of the phases of a period) is held fixed along the branch; the map's
// margin (stick_slip_map.cc's header) says how far the physical transitions are from changing it,
// and its zero ends the branch.
#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "continuation_internal.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/soft_simulate.h"

namespace wip::detail {
namespace {

// The stick entry a simulation from the paper's initial state (wip cycle's alpha = alpha' = -0.1)
// reaches after its transient, and the number of stick phases per period.
struct Entry {
  Eigen::Vector3d x;
  int stick_phases = 0;
};
Entry SimulatedEntry(const Model& model, const Controller& controller, const ContinuationOptions& o) {
  SoftOptions so;
  so.rtol = o.rtol;
  so.atol = 1e-2 * o.rtol;
  std::vector<State> entries;
  for (double horizon = 4000.0; horizon <= 64000.0; horizon *= 2) {
    so.tau_end = horizon;
    const SoftSummary run = SimulateSoft(model, controller, State{-0.1, -0.1, 0.0, 0.0, 0.0}, so);
    entries.clear();
    for (const Event& e : run.events) {
      if (e.kind == EventKind::kStick) entries.push_back(e.state);
    }
    if (entries.size() >= 7 || run.termination != Termination::kReachedEnd) break;
  }
  const auto far = [](const State& a, const State& b) {
    return std::hypot(a.alpha - b.alpha, a.alpha_dot - b.alpha_dot, a.A - b.A) >
           1e-6 * (1.0 + std::fabs(a.A));
  };
  const size_t n = entries.size();
  for (int q = 1; q <= 3 && n >= static_cast<size_t>(q) + 2; ++q) {
    if (!far(entries[n - 1], entries[n - 1 - q])) {
      const State& e = entries[n - 1];
      return {Eigen::Vector3d(e.alpha, e.alpha_dot, e.A), q};
    }
  }
  throw invalid_choice("from", fmt::format("no periodic stick-slip cycle (at most 3 stick phases "
                                           "per period) from alpha = alpha' = -0.1 at {} = {:g}: "
                                           "allowed a value where {} finds one",
                                           ToString(o.parameter), o.from, AnalysisMention("cycle")));
}

// A margin below this is no continuous change of structure (which passes through 0) but a jump of
// the corrector to another orbit (an entry at |f| = 9 nu, say): such a point is refused.
inline constexpr double kFarOutside = -1.0;

// The map's evaluations, the last one kept (the engine asks for the same z several times).
struct Problem {
  Setting s;
  std::vector<int> structure;
  int stick_phases = 2;
  double rtol = 1e-11;
  Vec last_z;
  StickSlipReturn last;
  std::string last_failure;
  const StickSlipReturn& At(const Vec& z) {
    if (last_z.size() == z.size() && last_z == z) return last;
    last = StickSlipMap(s, z.head<3>(), z[3], structure, stick_phases, rtol);
    last_z = z;
    if (last.failure.empty() && last.margin < kFarOutside) {
      last.failure = fmt::format("the corrector reached an orbit far outside the structure ({}: "
                                 "margin {:.3g})", last.margin_what, last.margin);
    }
    if (!last.failure.empty()) last_failure = last.failure;
    return last;
  }
};

CurveSystem SystemOf(const std::shared_ptr<Problem>& pr) {
  // The map is as smooth as its integration: the corrector's residual bound follows rtol.
  return {3, [pr](const Vec& z, Vec* f, Mat* j) {
            const StickSlipReturn& r = pr->At(z);
            if (!r.failure.empty()) {
              f->setConstant(NAN);
              j->setConstant(NAN);
              return;
            }
            *f = r.x - z.head<3>();
            j->leftCols(3) = r.dx - Eigen::Matrix3d::Identity();
            j->col(3) = r.dp;
          },
          100.0 * pr->rtol};
}

std::vector<TestFunction> Tests(const std::shared_ptr<Problem>& pr) {
  const auto ok = [pr](const Vec& z) -> const StickSlipReturn* {
    const StickSlipReturn& r = pr->At(z);
    return r.failure.empty() ? &r : nullptr;
  };
  return {
      // Fold of cycles: dparameter/ds = 0 (a multiplier +1).
      {SpecialKind::kFoldOfCycles, [](const Vec&, const Vec& t) { return t[3]; }},
      // Period doubling: det(DP + I) = 0 (a multiplier -1).
      {SpecialKind::kPeriodDoubling,
       [ok](const Vec& z, const Vec&) {
         const StickSlipReturn* r = ok(z);
         return r ? (r->dx + Eigen::Matrix3d::Identity()).determinant() : NAN;
       }},
      // Structure change: the margin of the physical transitions (stick_slip_map.cc's header).
      {SpecialKind::kStructureChange,
       [ok](const Vec& z, const Vec&) {
         const StickSlipReturn* r = ok(z);
         return r ? r->margin : NAN;
       }},
  };
}

// Newton on P(x) - x = 0 at p = o.from, from the simulated entry; fixes the structure.
Vec StartingPoint(Problem* pr, const Entry& e, double p) {
  Eigen::Vector3d x = e.x;
  pr->structure.clear();
  for (int it = 0; it < 30; ++it) {
    const StickSlipReturn r = StickSlipMap(pr->s, x, p, pr->structure, pr->stick_phases, pr->rtol);
    if (!r.failure.empty()) {
      throw invalid_choice("from", fmt::format("the stick-slip return map fails at {} = {:g}: "
                                               "{}: allowed a value where {} finds a cycle",
                                               ToString(pr->s.p1), p, r.failure,
                                               AnalysisMention("cycle")));
    }
    if (pr->structure.empty()) pr->structure = r.modes;
    const Eigen::Vector3d dx = (r.dx - Eigen::Matrix3d::Identity()).fullPivLu().solve(-(r.x - x));
    x += dx;
    if (dx.norm() <= std::max(1e-12, pr->rtol) * (1.0 + x.norm())) {
      Vec z(4);
      z << x, p;
      return z;
    }
  }
  throw invalid_argument("from", fmt::format("Newton on the stick-slip return map does not "
                                             "converge at {} = {:g}: allowed a value where `wip "
                                             "cycle` finds a cycle", ToString(pr->s.p1), p));
}

std::vector<std::complex<double>> Multipliers(const Eigen::Matrix3d& dp) {
  Eigen::EigenSolver<Eigen::Matrix3d> solver(dp, false);
  std::vector<std::complex<double>> out;
  for (int i = 0; i < 3; ++i) out.push_back(solver.eigenvalues()[i]);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  return out;
}

ContinuationPoint PointOf(Problem* pr, const CurveSample& c) {
  ContinuationPoint p;
  p.parameter = c.z[3];
  p.alpha = c.z[0];
  p.A = c.z[2];
  p.special = c.special;
  const StickSlipReturn& r = pr->At(c.z);
  if (!r.failure.empty()) return p;
  p.period = r.period;
  p.dwell = r.durations.empty() ? 0.0 : r.durations.front();
  p.amplitude = r.amplitude;
  p.multipliers = Multipliers(r.dx);
  p.stable = std::all_of(p.multipliers.begin(), p.multipliers.end(),
                         [](const auto& m) { return std::abs(m) < 1.0; });
  return p;
}

std::string NoteOf(SpecialKind kind, const StickSlipReturn& r) {
  switch (kind) {
    case SpecialKind::kFoldOfCycles:
      return "fold of cycles: dparameter/ds = 0, a multiplier +1; two stick-slip cycles meet and "
             "the branch turns back";
    case SpecialKind::kPeriodDoubling:
      return "period doubling: a multiplier of the return map passes -1; a cycle of twice the "
             "period branches off";
    case SpecialKind::kStructureChange:
      return fmt::format("the cycle changes structure: {}; the branch ends here",
                         r.margin_what.empty() ? std::string("the mode sequence changes")
                                               : r.margin_what);
    case SpecialKind::kEnd:
      return "the branch left the range";
    default:
      return "not a special point of a stick-slip branch";
  }
}

std::string StructureName(const std::vector<int>& modes) {
  std::string out;
  for (int m : modes) {
    if (!out.empty()) out += ", ";
    out += m == 0 ? "stick" : (m > 0 ? "slip+" : "slip-");
  }
  return out;
}

}  // namespace

Branch StickSlipBranch(const Model& model, const Gains& gains, const ContinuationOptions& o) {
  // The map's state carries the integral A; without integral action A enters nothing, the map's
  // A column is that of the identity and its fixed points are not isolated.
  if (gains.k3 == 0.0 && o.parameter != Parameter::kK3) {
    throw invalid_argument("k3", "k3 = 0 with start = stick-slip: the return map of (alpha, "
                                 "alpha', A) needs integral action: allowed k3 != 0 (the paper's "
                                 "soft-ground PID)");
  }
  Model m = model;
  Controller c = ControllerWith(gains);
  Apply(o.parameter, o.from, &m, &c);
  auto pr = std::make_shared<Problem>();
  pr->s = SettingOf(m, c.gains, o.parameter, std::nullopt);
  pr->rtol = o.rtol;
  const Entry entry = SimulatedEntry(m, c, o);
  pr->stick_phases = entry.stick_phases;
  const Vec z0 = StartingPoint(pr.get(), entry, o.from);

  TraceOptions t;
  t.max_step = o.max_step;
  t.initial_step = std::min(0.25, o.max_step);
  t.min_step = o.min_step;
  t.max_points = o.max_points;
  t.lo = Vec(4);
  t.hi = Vec(4);
  t.lo << -M_PI / 2, -1e3, -1e6, std::min(o.from, o.to);
  t.hi << M_PI / 2, 1e3, 1e6, std::max(o.from, o.to);
  Vec orient = Vec::Zero(4);
  orient[3] = o.to > o.from ? 1.0 : -1.0;
  const Trace trace = TraceCurve(SystemOf(pr), z0, orient, Tests(pr), t);

  Branch b;
  b.curve = CurveKind::kStickSlip;
  b.parameter = o.parameter;
  b.pid = true;
  b.message = trace.message;
  for (const CurveSample& sample : trace.samples) {
    ContinuationPoint p = PointOf(pr.get(), sample);
    b.points.push_back(p);
    if (!sample.special) continue;
    SpecialPoint sp;
    sp.kind = *sample.special;
    sp.point = p;
    sp.note = NoteOf(sp.kind, pr->At(sample.z));
    b.special_points.push_back(sp);
    if (sp.kind == SpecialKind::kStructureChange) {
      b.message = fmt::format("the cycle changes structure at {} = {:.12g} ({})",
                              ToString(o.parameter), p.parameter, pr->At(sample.z).margin_what);
      break;
    }
  }
  const bool changed = !b.special_points.empty() &&
                       b.special_points.back().kind == SpecialKind::kStructureChange;
  if (!changed && trace.message.rfind("the step fell", 0) == 0 && !pr->last_failure.empty()) {
    b.message += fmt::format(" (the map's last failure: {})", pr->last_failure);
  }
  b.message += fmt::format("; structure per period: {}", StructureName(pr->structure));
  return b;
}

}  // namespace wip::detail

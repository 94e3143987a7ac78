// The soft ground's stick-slip cycle as a fixed point of its event-to-event return map, continued
// in one parameter (continuation.h, issue 15 item 4b).
//
// The section is the stick entry: beta' reaches 0 from a slip phase with |f| <= nu (SOFT.md
// section 1), so the wheel sticks; a point of it is x = (alpha, alpha', A) with beta' = 0. From x
// the phases run in turn: STICK (alpha'' = g_a, A' = alpha, beta' = 0) until the exit |f| = nu,
// then SLIP(s) (s = sgn f at the exit) until beta' = 0 again, and so on until the stick_phases-th
// stick entry: that state is P(x). On flat ground with h0 = 0 the cycle has two stick phases per
// period, mirror images; P is the full period (two half maps), which needs no symmetry and so
// also serves h0 != 0. A cycle with more stick phases per period is handled the same way (the
// count is read off the simulation that finds the first cycle).
//
// The state integrated is y = (alpha, alpha', A, beta') in every mode (beta' = 0, beta'' = 0 in
// STICK), with its fundamental matrix Phi = dy/dx (4 x 4) and parameter sensitivity S = dy/dp:
//   Phi' = F_y Phi,  S' = F_y S + F_p,   Phi(0) = I, S(0) = 0,
// F the mode's field, F_y and F_p exact through Jets on the templated right-hand sides. At an
// event g(y; p) = 0 reached with field F- and left with F+ (the state continuous, beta' set to 0),
// the event time tau*(x, p) moves: dtau*/dx = -grad g . Phi / (grad g . F-), dtau*/dp =
// -(grad g . S + g_p) / (grad g . F-). Continuing with F+ from there, y at a fixed later time has
//   Phi+ = [I + (F+ - F-) grad g^T / (grad g . F-)] Phi-           (the saltation matrix),
//   S+  = S- + (F+ - F-) (grad g . S- + g_p) / (grad g . F-).
// Stick entry (g = -s beta'): F- has beta'' = (f - nu s)/D, F+ has beta'' = 0 and alpha'' = g_a:
// the field jumps, the saltation matters (it zeroes the beta' row). Stick exit (g = s f - nu):
// there f = s nu, so the slip field's beta'' = (f - nu s)/D = 0 and alpha'' = g_a - rho cos a
// beta'' = g_a: F+ = F- and the saltation is the identity (applied all the same: it is exact).
// At the map's last event the image is y(tau*(x)), so
//   dP/dx = [I - F- grad g^T / (grad g . F-)] Phi,   dP/dp = S - F- (grad g . S + g_p)/(grad g . F-),
// and the period's gradient is dtau*/dx, dtau*/dp there.
//
// The fixed points: z = (x, p) in R^4, F(z) = P(x; p) - x in R^3 (the entry condition beta' = 0
// is the section itself, so x has three free components and no phase condition is needed),
// Newton from the stick entry a simulation reaches after its transient, then the pseudo-arclength
// engine (engine.cc). dwell: the duration of the stick phase that starts on the section, i.e.
// per stick phase, as `wip cycle` (AnalyseCycle) reports it; the mirror phases of the flat case
// have the same dwell.
//
// The structure (the modes of the phases of a period) is held fixed along the branch, and a
// margin says how far the physical transitions are from changing it: at each stick entry
// nu - |f| (0: the dwell shrinks to 0, the stick becomes a crossing; the map then gives the
// stick phase zero duration, which is the crossing, so it stays continuous), at a crossing
// |f| - nu, at each stick exit s f' (0: the exit becomes tangential), in each stick phase
// nu - the interior maxima of s f before the exit (0: f touches nu earlier, the dwell jumps), in
// each slip phase the interior minima of s beta' (0: the phase grazes beta' = 0). Its zero is the structure-change
// test; the branch ends at the first one.
#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "../integrate/adaptive.h"
#include "../soft/soft_internal.h"
#include "continuation_internal.h"
#include "wip/error.h"
#include "wip/soft.h"

namespace wip::detail {
namespace {

using Jet5 = ceres::Jet<double, 5>;  // d/dy (4) and d/dp
inline constexpr int kN = 4;         // y = (alpha, alpha', A, beta')
inline constexpr int kPhi = kN;      // offset of Phi (row-major)
inline constexpr int kSens = kN + kN * kN;  // offset of S
using Aug = std::array<double, kN + kN * kN + kN>;
using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;
enum YIndex { kY_Alpha = 0, kY_AlphaDot = 1, kY_A = 2, kY_BetaDot = 3 };

inline constexpr double kPhaseHorizon = 1e5;  // no phase of a cycle lasts longer
inline constexpr long kMaxSteps = 20'000'000;

// The flow and nu at s.p1 = p, on T (a Jet carries d/dp in slot 4).
template <typename T>
struct Ground {
  BasicFlow<T> flow;
  T nu;
};
template <typename T>
Ground<T> GroundAt(const Setting& s, const T& p) {
  std::array<T, kParameterCount> v;
  for (int i = 0; i < kParameterCount; ++i) v[i] = T(s.base[i]);
  v[static_cast<int>(s.p1)] = p;
  const auto at = [&](Parameter q) { return v[static_cast<int>(q)]; };
  return {FlowOf<T>(s.preset, at(Parameter::kZeta), at(Parameter::kRho), at(Parameter::kEps),
                    at(Parameter::kH0), at(Parameter::kK1), at(Parameter::kK2), at(Parameter::kK3)),
          at(Parameter::kNu)};
}

// The field of a mode on y (SOFT.md section 1): STICK (alpha', g_a, alpha, 0); SLIP(s) the full
// system with phi = -nu s (dynamics.h FullRhs: beta'' = (f - nu s)/D, alpha'' = g_a - rho cos a
// beta'').
template <typename T>
void Field(const Ground<T>& g, int mode, const T* y, T* dy) {
  if (mode == 0) {
    const T h = Torque(g.flow, y[kY_Alpha], y[kY_AlphaDot], y[kY_A]);
    dy[kY_Alpha] = y[kY_AlphaDot];
    dy[kY_AlphaDot] = StickAlphaDdot(g.flow, y[kY_Alpha], h);
    dy[kY_A] = y[kY_Alpha];
    dy[kY_BetaDot] = T(0.0);
    return;
  }
  const T full[kFullDim] = {y[kY_Alpha], y[kY_AlphaDot], T(0.0), y[kY_BetaDot], y[kY_A]};
  T d[kFullDim];
  FullRhs(g.flow, full, d, T(-1.0 * mode) * g.nu);
  dy[kY_Alpha] = d[kAlpha];
  dy[kY_AlphaDot] = d[kAlphaDot];
  dy[kY_A] = d[kIntegral];
  dy[kY_BetaDot] = d[kBetaDot];
}

Vec4 FieldAt(const Ground<double>& g, int mode, const Aug& y) {
  double dy[kN];
  Field(g, mode, y.data(), dy);
  return Vec4(dy[0], dy[1], dy[2], dy[3]);
}

// The variational system of one mode: y' = F, Phi' = F_y Phi, S' = F_y S + F_p.
struct Variational {
  Ground<Jet5> g;
  int mode;
  void operator()(const Aug& y, Aug& d, double) const {
    Jet5 x[kN], f[kN];
    for (int i = 0; i < kN; ++i) x[i] = Jet5(y[i], i);
    Field(g, mode, x, f);
    for (int r = 0; r < kN; ++r) {
      d[r] = f[r].a;
      for (int c = 0; c < kN; ++c) {
        double acc = 0.0;
        for (int k = 0; k < kN; ++k) acc += f[r].v[k] * y[kPhi + kN * k + c];
        d[kPhi + kN * r + c] = acc;
      }
      double acc = f[r].v[4];
      for (int k = 0; k < kN; ++k) acc += f[r].v[k] * y[kSens + k];
      d[kSens + r] = acc;
    }
  }
};

Mat4 PhiOf(const Aug& y) {
  Mat4 m;
  for (int r = 0; r < kN; ++r) {
    for (int c = 0; c < kN; ++c) m(r, c) = y[kPhi + kN * r + c];
  }
  return m;
}
Vec4 SensOf(const Aug& y) { return Vec4(y[kSens], y[kSens + 1], y[kSens + 2], y[kSens + 3]); }
void Store(const Mat4& phi, const Vec4& sens, Aug* y) {
  for (int r = 0; r < kN; ++r) {
    for (int c = 0; c < kN; ++c) (*y)[kPhi + kN * r + c] = phi(r, c);
    (*y)[kSens + r] = sens[r];
  }
}

// An event function (rising through 0 ends the phase) with its gradient in y and derivative in p.
struct EventGradient {
  Vec4 grad;
  double dp;
};
// Stick exit into SLIP(s): g = s f - nu (SOFT.md section 1).
double ExitEvent(const Ground<double>& g, int s, const Aug& y) {
  return s * soft_detail::Friction(g.flow, y[kY_Alpha], y[kY_AlphaDot], y[kY_A]) - g.nu;
}
EventGradient ExitGradient(const Ground<Jet5>& g, int s, const Aug& y) {
  const Jet5 e = double(s) * soft_detail::Friction(g.flow, Jet5(y[kY_Alpha], 0), Jet5(y[kY_AlphaDot], 1),
                                           Jet5(y[kY_A], 2)) - g.nu;
  return {Vec4(e.v[0], e.v[1], e.v[2], 0.0), e.v[4]};
}
// The end of SLIP(s): g = -s beta' (s beta' falls through 0).
EventGradient EntryGradient(int s) { return {Vec4(0.0, 0.0, 0.0, -1.0 * s), 0.0}; }

// What one phase saw besides its end: the ranges of alpha and beta', the smallest interior
// minimum of s beta' (slip), the smallest (nu + s_next f)/nu (stick: the other exit's distance)
// and the largest interior maximum of s_next f (stick, before the exit).
struct Watch {
  double alpha_lo = INFINITY, alpha_hi = -INFINITY, beta_dot_lo = INFINITY,
         beta_dot_hi = -INFINITY;
  double dip = INFINITY, other_exit = INFINITY, exit_peak = -INFINITY;
  void Extend(const Aug& y) {
    alpha_lo = std::min(alpha_lo, y[kY_Alpha]);
    alpha_hi = std::max(alpha_hi, y[kY_Alpha]);
    beta_dot_lo = std::min(beta_dot_lo, y[kY_BetaDot]);
    beta_dot_hi = std::max(beta_dot_hi, y[kY_BetaDot]);
  }
};

struct PhaseEnd {
  double t = 0.0;
  Aug y{};
  int to = 0;  // the event's mode after it
  std::string failure;
};

// One phase of `mode` from (t, y) until the earliest rising zero of the events (g, the mode it
// leads to), located on the interpolant; the extrema of alpha and beta' and the slip dips on the
// way into `watch`.
PhaseEnd RunPhase(const Ground<double>& g, const Ground<Jet5>& gj, int mode, double t, Aug y,
                  const std::vector<std::pair<std::function<double(const Aug&)>, int>>& events,
                  int next_if_forced, double rtol, Watch* watch) {
  PhaseEnd end;
  Dopri5<Aug> stepper(1e-2 * rtol, rtol);
  StepState st{1e-2};
  st.max_steps = kMaxSteps;
  std::vector<double> g0(events.size());
  for (size_t i = 0; i < events.size(); ++i) g0[i] = events[i].first(y);
  const double t_start = t;
  const auto beta_ddot = [&](const Aug& v) { return FieldAt(g, mode, v)[kY_BetaDot]; };
  const auto alpha_dot = [](const Aug& v) { return v[kY_AlphaDot]; };
  double bdd0 = mode != 0 ? beta_ddot(y) : 0.0;
  // s f' along the stick flow (soft_internal.h FrictionRate), s the exit's sign.
  const auto exit_rate = [&](const Aug& v) {
    const soft_detail::Vec full{v[kY_Alpha], v[kY_AlphaDot], 0.0, 0.0, v[kY_A]};
    return next_if_forced * soft_detail::FrictionRate(g.flow, full);
  };
  double rate0 = mode == 0 && next_if_forced != 0 ? exit_rate(y) : 0.0;
  bool hit = false, fell = false;
  auto observer = [&](double t0, const Aug& y0, double t1, const Aug& y1, auto& interpolate) {
    watch->Extend(y1);
    if (std::fabs(y1[kY_Alpha]) >= M_PI / 2) {
      fell = true;
      return true;
    }
    if (y0[kY_AlphaDot] * y1[kY_AlphaDot] < 0.0) {  // an extremum of alpha inside the step
      const double te =
          LocateEvent<Aug>(alpha_dot, t0, t1, y0[kY_AlphaDot], y1[kY_AlphaDot], interpolate);
      Aug ye;
      interpolate(std::min(te, t1), ye);
      watch->Extend(ye);
    }
    if (mode != 0) {
      const double bdd1 = beta_ddot(y1);
      if (bdd0 * bdd1 < 0.0) {  // an extremum of beta'
        const double te = LocateEvent<Aug>(beta_ddot, t0, t1, bdd0, bdd1, interpolate);
        Aug ye;
        interpolate(std::min(te, t1), ye);
        watch->Extend(ye);
        // A local minimum of s beta' (s beta'' rising through 0) after the phase's first step.
        if (mode * bdd1 > 0.0 && t0 > t_start) watch->dip = std::min(watch->dip, mode * ye[kY_BetaDot]);
      }
      bdd0 = bdd1;
    } else if (next_if_forced != 0) {
      const double f = soft_detail::Friction(g.flow, y1[kY_Alpha], y1[kY_AlphaDot], y1[kY_A]);
      watch->other_exit = std::min(watch->other_exit, (g.nu + next_if_forced * f) / g.nu);
      // An interior maximum of s f (s f' falling through 0) before the exit: where it touches nu
      // the exit time jumps.
      const double rate1 = exit_rate(y1);
      if (rate0 > 0.0 && rate1 <= 0.0) {
        const double te = LocateEvent<Aug>(exit_rate, t0, t1, rate0, rate1, interpolate);
        Aug ye;
        interpolate(std::min(te, t1), ye);
        watch->exit_peak = std::max(watch->exit_peak, ExitEvent(g, next_if_forced, ye) + g.nu);
      }
      rate0 = rate1;
    }
    int first = -1;
    double t_event = t1;
    for (size_t i = 0; i < events.size(); ++i) {
      const double g1 = events[i].first(y1);
      if (g0[i] < 0.0 && g1 >= 0.0) {
        const double root = LocateEvent<Aug>(events[i].first, t0, t1, g0[i], g1, interpolate);
        if (first < 0 || root < t_event) {
          first = static_cast<int>(i);
          t_event = root;
        }
      }
      g0[i] = g1;
    }
    if (first < 0) return false;
    end.t = t_event;
    if (t_event >= t1) end.y = y1; else interpolate(t_event, end.y);
    end.to = events[first].second;
    hit = true;
    return true;
  };
  const Stop stop = Integrate(stepper, Variational{gj, mode}, t, y, t_start + kPhaseHorizon, st,
                              observer);
  if (fell) {
    end.failure = fmt::format("the body fell (|alpha| = pi/2) at tau = {:.6g}", t);
  } else if (!hit) {
    end.failure = stop == Stop::kEnd
                      ? fmt::format("no mode event within tau = {:g} of the phase's start "
                                    "(mode {})", kPhaseHorizon, mode)
                      : "the integration of a phase failed (step budget, step size or a "
                        "non-finite state)";
  }
  return end;
}

}  // namespace

StickSlipReturn StickSlipMap(const Setting& s, const Eigen::Vector3d& x, double p,
                             const std::vector<int>& structure, int stick_phases, double rtol,
                             int events) {
  const Ground<double> g = GroundAt(s, p);
  const Ground<Jet5> gj = GroundAt(s, Jet5(p, 4));
  StickSlipReturn r;
  const bool forced = !structure.empty();
  const auto forced_mode = [&](size_t phase) { return structure[phase % structure.size()]; };
  Aug y{};
  for (int i = 0; i < 3; ++i) y[i] = x[i];
  Store(Mat4::Identity(), Vec4::Zero(), &y);
  Watch watch;
  watch.Extend(y);
  double t = 0.0;
  int mode = 0, entries = 0, passed = 0;
  const auto margin = [&](double m, const std::string& what) {
    if (m < r.margin) {
      r.margin = m;
      r.margin_what = what;
    }
  };
  for (size_t phase = 0;; ++phase) {
    if (forced && (forced_mode(phase) != mode || (mode == 0) == (forced_mode(phase + 1) == 0))) {
      r.failure = "the forced structure does not chain stick and slip phases";
      return r;
    }
    std::vector<std::pair<std::function<double(const Aug&)>, int>> ev;
    const int next_forced = forced ? forced_mode(phase + 1) : 0;
    if (mode == 0) {
      for (int to : {+1, -1}) {
        if (forced && to != next_forced) continue;
        ev.emplace_back([&g, to](const Aug& v) { return ExitEvent(g, to, v); }, to);
      }
    } else {
      const int sm = mode;
      ev.emplace_back([sm](const Aug& v) { return -sm * v[kY_BetaDot]; }, 0);
    }
    const double t_phase = t;
    PhaseEnd end;
    Watch pw;
    if (mode == 0 && forced && ev.front().first(y) >= 0.0) {
      end.t = t;  // the exit condition holds on entry: zero dwell, the stick is a crossing
      end.y = y;
      end.to = next_forced;
    } else {
      end = RunPhase(g, gj, mode, t, y, ev, mode == 0 ? next_forced : 0, rtol, &pw);
    }
    if (!end.failure.empty()) {
      r.failure = end.failure;
      return r;
    }
    watch.alpha_lo = std::min(watch.alpha_lo, pw.alpha_lo);
    watch.alpha_hi = std::max(watch.alpha_hi, pw.alpha_hi);
    watch.beta_dot_lo = std::min(watch.beta_dot_lo, pw.beta_dot_lo);
    watch.beta_dot_hi = std::max(watch.beta_dot_hi, pw.beta_dot_hi);
    if (pw.dip < INFINITY) {
      margin(pw.dip / std::max(1e-300, std::max(-pw.beta_dot_lo, pw.beta_dot_hi)),
             fmt::format("a slip phase (mode {:+d}) grazes beta' = 0", mode));
    }
    if (pw.exit_peak > -INFINITY) {
      margin((g.nu - pw.exit_peak) / g.nu, "a stick phase's f touches the exit |f| = nu before "
                                           "its exit (the dwell jumps)");
    }
    if (pw.other_exit < INFINITY) {
      margin(pw.other_exit, "a stick phase reaches the opposite exit |f| = nu");
    }
    t = end.t;
    y = end.y;
    r.modes.push_back(mode);
    r.durations.push_back(t - t_phase);
    // The mode after the event, and the event's gradient.
    const Vec4 f_minus = FieldAt(g, mode, y);
    EventGradient eg;
    int next = end.to;
    if (mode == 0) {
      eg = ExitGradient(gj, next, y);
      margin(eg.grad.dot(f_minus) / g.nu, "a stick exit becomes tangential (f' = 0 at |f| = nu)");
    } else {
      eg = EntryGradient(mode);
      const double f = soft_detail::Friction(g.flow, y[kY_Alpha], y[kY_AlphaDot], y[kY_A]);
      if (forced) {
        next = next_forced;
      } else {
        next = std::fabs(f) <= g.nu ? 0 : (f > 0 ? 1 : -1);
      }
      if (next == 0) {
        margin((g.nu - std::fabs(f)) / g.nu, "a stick phase shrinks to zero dwell (|f| = nu at "
                                             "the stick entry): it becomes a crossing");
      } else {
        margin((std::fabs(f) - g.nu) / g.nu, "a crossing of beta' = 0 becomes a stick (|f| = nu)");
      }
    }
    y[kY_BetaDot] = 0.0;  // exactly, at an entry and at an exit
    ++passed;
    if (mode != 0 && next == 0) ++entries;
    Mat4 phi = PhiOf(y);
    Vec4 sens = SensOf(y);
    const double denominator = eg.grad.dot(f_minus);
    const double g_of_sens = eg.grad.dot(sens) + eg.dp;
    const bool last = events >= 0 ? passed == events : (mode != 0 && entries == stick_phases);
    if (last) {
      // The image at the event: [I - F- grad g^T / (grad g . F-)] Phi (header comment).
      const Mat4 image = (Mat4::Identity() - f_minus * eg.grad.transpose() / denominator) * phi;
      const Vec4 image_p = sens - f_minus * g_of_sens / denominator;
      r.x = Eigen::Vector3d(y[0], y[1], y[2]);
      r.beta_dot = y[kY_BetaDot];
      r.dx = image.topLeftCorner<3, 3>();
      r.dp = image_p.head<3>();
      r.period = t;
      r.dperiod_dx = (-(eg.grad.transpose() * phi) / denominator).transpose().head<3>();
      r.dperiod_dp = -g_of_sens / denominator;
      r.amplitude = {0.5 * (watch.alpha_hi - watch.alpha_lo),
                     0.5 * (watch.beta_dot_hi - watch.beta_dot_lo)};
      return r;
    }
    // A zero-dwell stick (forced, the exit holding on entry) is the crossing: straight into the
    // slip after it.
    int after = next;
    if (forced && next == 0 && ExitEvent(g, forced_mode(phase + 2), y) >= 0.0) {
      after = forced_mode(phase + 2);
      r.modes.push_back(0);
      r.durations.push_back(0.0);
      ++phase;
    }
    // The saltation matrix: [I + (F+ - F-) grad g^T / (grad g . F-)] (header comment).
    const Vec4 jump = FieldAt(g, after, y) - f_minus;
    phi += jump * (eg.grad.transpose() * phi) / denominator;
    sens += jump * g_of_sens / denominator;
    Store(phi, sens, &y);
    mode = after;
  }
}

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
  throw invalid_argument("from", fmt::format("no periodic stick-slip cycle (at most 3 stick phases "
                                             "per period) from alpha = alpha' = -0.1 at {} = {:g}: "
                                             "allowed a value where `wip cycle` finds one",
                                             ToString(o.parameter), o.from));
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
      // Structure change: the margin of the physical transitions (header comment).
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
      throw invalid_argument("from", fmt::format("the stick-slip return map fails at {} = {:g}: "
                                                 "{}: allowed a value where `wip cycle` finds a "
                                                 "cycle", ToString(pr->s.p1), p, r.failure));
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

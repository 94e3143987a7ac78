// The soft ground's stick-slip return map (continuation_internal.h StickSlipMap), event to event,
// with its derivatives; its fixed points are continued in stick_slip.cc (issue 15 item 4b).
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
// The structure (the modes of the phases of a period) is held fixed along the branch, and a
// margin says how far the physical transitions are from changing it: at each stick entry
// nu - |f| (0: the dwell shrinks to 0, the stick becomes a crossing; the map then gives the
// stick phase zero duration, which is the crossing, so it stays continuous), at a crossing
// |f| - nu, at each stick exit s f' (0: the exit becomes tangential), in each stick phase
// nu - the interior maxima of s f before the exit (0: f touches nu earlier, the dwell jumps), in
// each slip phase the interior minima of s beta' (0: the phase grazes beta' = 0). Its zero is the
// structure-change test (stick_slip.cc); the branch ends at the first one.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "../integrate/adaptive.h"
#include "continuation_internal.h"
#include "wip/dynamics.h"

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
  return s * StickFriction(g.flow, y[kY_Alpha], y[kY_AlphaDot], y[kY_A]) - g.nu;
}
EventGradient ExitGradient(const Ground<Jet5>& g, int s, const Aug& y) {
  const Jet5 e = double(s) * StickFriction(g.flow, Jet5(y[kY_Alpha], 0), Jet5(y[kY_AlphaDot], 1),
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

// The events that end a phase: each an event function (rising through 0 ends it) and the mode
// it leads to.
using Events = std::vector<std::pair<std::function<double(const Aug&)>, int>>;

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
                  const Events& events, int next_if_forced, double rtol, Watch* watch) {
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
  // s f' along the stick flow (dynamics.h StickFrictionRate), s the exit's sign.
  const auto exit_rate = [&](const Aug& v) {
    return next_if_forced *
           StickFrictionRate<ceres::Jet<double, 1>>(g.flow, v[kY_Alpha], v[kY_AlphaDot], v[kY_A]);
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
      const double f = StickFriction(g.flow, y1[kY_Alpha], y1[kY_AlphaDot], y1[kY_A]);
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

// The smaller of the margin so far and m, with what it measures (the header's structure test).
void Tighten(double m, const std::string& what, StickSlipReturn* r) {
  if (m < r->margin) {
    r->margin = m;
    r->margin_what = what;
  }
}

// The events that end a phase of `mode`: from STICK the exits |f| = nu into SLIP(+1) and
// SLIP(-1) (under a forced structure only the one into `next_forced`), from SLIP(s) the stick
// entry -s beta' = 0.
Events PhaseEvents(const Ground<double>& g, int mode, bool forced, int next_forced) {
  Events ev;
  if (mode == 0) {
    for (int to : {+1, -1}) {
      if (forced && to != next_forced) continue;
      ev.emplace_back([&g, to](const Aug& v) { return ExitEvent(g, to, v); }, to);
    }
  } else {
    const int sm = mode;
    ev.emplace_back([sm](const Aug& v) { return -sm * v[kY_BetaDot]; }, 0);
  }
  return ev;
}

// A phase's extrema into the map's, and the margins it saw: a slip phase's dip towards beta' =
// 0, a stick phase's peak of s f before its exit and its distance to the opposite exit.
void Record(const Ground<double>& g, int mode, const Watch& pw, Watch* watch, StickSlipReturn* r) {
  watch->alpha_lo = std::min(watch->alpha_lo, pw.alpha_lo);
  watch->alpha_hi = std::max(watch->alpha_hi, pw.alpha_hi);
  watch->beta_dot_lo = std::min(watch->beta_dot_lo, pw.beta_dot_lo);
  watch->beta_dot_hi = std::max(watch->beta_dot_hi, pw.beta_dot_hi);
  if (pw.dip < INFINITY) {
    Tighten(pw.dip / std::max(1e-300, std::max(-pw.beta_dot_lo, pw.beta_dot_hi)),
            fmt::format("a slip phase (mode {:+d}) grazes beta' = 0", mode), r);
  }
  if (pw.exit_peak > -INFINITY) {
    Tighten((g.nu - pw.exit_peak) / g.nu, "a stick phase's f touches the exit |f| = nu before "
                                          "its exit (the dwell jumps)", r);
  }
  if (pw.other_exit < INFINITY) {
    Tighten(pw.other_exit, "a stick phase reaches the opposite exit |f| = nu", r);
  }
}

// An event at the end of a phase: the field F- before it, the event function's gradient and
// the mode after it.
struct Crossing {
  Vec4 f_minus;
  EventGradient eg;
  int next = 0;
};
// The event that ended a phase of `mode` at y, leading to `to`: a stick exit into SLIP(to), with
// the margin of its tangency; or a slip's end at beta' = 0, into STICK where |f| <= nu (SOFT.md
// section 1) or else SLIP(sgn f), or under a forced structure into `next_forced`, with the
// margin of |f| = nu.
Crossing CrossingAt(const Ground<double>& g, const Ground<Jet5>& gj, int mode, int to, bool forced,
                    int next_forced, const Aug& y, StickSlipReturn* r) {
  Crossing c;
  c.f_minus = FieldAt(g, mode, y);
  c.next = to;
  if (mode == 0) {
    c.eg = ExitGradient(gj, c.next, y);
    Tighten(c.eg.grad.dot(c.f_minus) / g.nu, "a stick exit becomes tangential (f' = 0 at |f| = nu)", r);
    return c;
  }
  c.eg = EntryGradient(mode);
  const double f = StickFriction(g.flow, y[kY_Alpha], y[kY_AlphaDot], y[kY_A]);
  c.next = forced ? next_forced : ModeAtRest(f, g.nu);
  if (c.next == 0) {
    Tighten((g.nu - std::fabs(f)) / g.nu, "a stick phase shrinks to zero dwell (|f| = nu at "
                                          "the stick entry): it becomes a crossing", r);
  } else {
    Tighten((std::fabs(f) - g.nu) / g.nu, "a crossing of beta' = 0 becomes a stick (|f| = nu)", r);
  }
  return c;
}

// The map's image at its last event, at time t: dP/dx = [I - F- grad g^T / (grad g . F-)] Phi,
// dP/dp = S - F- (grad g . S + g_p) / (grad g . F-), the period and its gradient dtau*/dx,
// dtau*/dp (header comment), and the amplitudes of the extrema `watch` saw.
void Image(const Aug& y, double t, const Crossing& c, const Watch& watch, StickSlipReturn* r) {
  const Mat4 phi = PhiOf(y);
  const Vec4 sens = SensOf(y);
  const double denominator = c.eg.grad.dot(c.f_minus);
  const double g_of_sens = c.eg.grad.dot(sens) + c.eg.dp;
  const Mat4 image = (Mat4::Identity() - c.f_minus * c.eg.grad.transpose() / denominator) * phi;
  const Vec4 image_p = sens - c.f_minus * g_of_sens / denominator;
  r->x = Eigen::Vector3d(y[0], y[1], y[2]);
  r->beta_dot = y[kY_BetaDot];
  r->dx = image.topLeftCorner<3, 3>();
  r->dp = image_p.head<3>();
  r->period = t;
  r->dperiod_dx = (-(c.eg.grad.transpose() * phi) / denominator).transpose().head<3>();
  r->dperiod_dp = -g_of_sens / denominator;
  r->amplitude = {0.5 * (watch.alpha_hi - watch.alpha_lo),
                  0.5 * (watch.beta_dot_hi - watch.beta_dot_lo)};
}

// Phi and S across the event into `after`, by the saltation matrix [I + (F+ - F-) grad g^T /
// (grad g . F-)] (header comment).
void Saltate(const Ground<double>& g, int after, const Crossing& c, Aug* y) {
  Mat4 phi = PhiOf(*y);
  Vec4 sens = SensOf(*y);
  const double denominator = c.eg.grad.dot(c.f_minus);
  const double g_of_sens = c.eg.grad.dot(sens) + c.eg.dp;
  const Vec4 jump = FieldAt(g, after, *y) - c.f_minus;
  phi += jump * (c.eg.grad.transpose() * phi) / denominator;
  sens += jump * g_of_sens / denominator;
  Store(phi, sens, y);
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
  for (size_t phase = 0;; ++phase) {
    if (forced && (forced_mode(phase) != mode || (mode == 0) == (forced_mode(phase + 1) == 0))) {
      r.failure = "the forced structure does not chain stick and slip phases";
      return r;
    }
    const int next_forced = forced ? forced_mode(phase + 1) : 0;
    const Events ev = PhaseEvents(g, mode, forced, next_forced);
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
    Record(g, mode, pw, &watch, &r);
    t = end.t;
    y = end.y;
    r.modes.push_back(mode);
    r.durations.push_back(t - t_phase);
    const Crossing c = CrossingAt(g, gj, mode, end.to, forced, next_forced, y, &r);
    y[kY_BetaDot] = 0.0;  // exactly, at an entry and at an exit
    ++passed;
    if (mode != 0 && c.next == 0) ++entries;
    if (events >= 0 ? passed == events : (mode != 0 && entries == stick_phases)) {
      Image(y, t, c, watch, &r);
      return r;
    }
    // A zero-dwell stick (forced, the exit holding on entry) is the crossing: straight into the
    // slip after it.
    int after = c.next;
    if (forced && c.next == 0 && ExitEvent(g, forced_mode(phase + 2), y) >= 0.0) {
      after = forced_mode(phase + 2);
      r.modes.push_back(0);
      r.durations.push_back(0.0);
      ++phase;
    }
    Saltate(g, after, c, &y);
    mode = after;
  }
}

}  // namespace wip::detail

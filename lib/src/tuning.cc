// The only file that includes NLopt.
#include "wip/tuning.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <utility>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "wip/basin.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"
#include "wip/parse.h"
#include "wip/linearize.h"
#include "wip/separatrix.h"
#include "wip/simulate.h"

namespace wip {

std::string_view ToString(TuneObjective o) { return NameIn(kTuneObjectiveNames, o); }
std::string_view ToString(TunePhase phase) { return NameIn(kTunePhaseNames, phase); }
std::string_view ToString(TuneTermination t) { return NameIn(kTuneTerminationNames, t); }
std::string_view ToString(TuneStatus status) { return NameIn(kTuneStatusNames, status); }

TuneObjective ParseTuneObjective(std::string_view name) {
  return ValueIn(kTuneObjectiveNames, "objective", name);
}

GainBound ParseGainBound(const std::string& spec) {
  const std::vector<std::string> parts = SplitAt(spec, ':');
  GainBound b;
  auto fail = [&] {
    return invalid_argument("bound", fmt::format("bound = '{}' is malformed: allowed NAME:LO:HI with "
                                                 "NAME in {} and LO <= HI", spec,
                                                 AllowedNames(kGainNames)));
  };
  if (parts.size() != 3) throw fail();
  const auto gain = std::find_if(std::begin(kGainNames), std::end(kGainNames),
                                 [&](const EnumName<Parameter>& e) { return e.name == parts[0]; });
  if (gain == std::end(kGainNames)) throw fail();
  b.gain = gain->value;
  b.lo = ParseReal("bound", parts[1]);
  b.hi = ParseReal("bound", parts[2]);
  RequireMagnitude("bound", b.lo, limits::kMaxGain);
  RequireMagnitude("bound", b.hi, limits::kMaxGain);
  if (!(b.lo <= b.hi)) throw fail();
  return b;
}

void TuneOptions::Validate() const {
  if (bounds.empty()) {
    throw invalid_choice("bound", "bound is missing: allowed one or more " +
                                  FieldMention("bound", {"NAME:LO:HI"}) + ", NAME in " + AllowedNames(kGainNames));
  }
  for (size_t i = 0; i < bounds.size(); ++i) {
    RequireMagnitude("bound", bounds[i].lo, limits::kMaxGain);
    RequireMagnitude("bound", bounds[i].hi, limits::kMaxGain);
    if (!(bounds[i].lo <= bounds[i].hi)) {
      throw invalid_argument("bound", fmt::format("bound {} = {:g}:{:g} is not LO:HI: allowed LO <= HI",
                                                  ToString(bounds[i].gain), bounds[i].lo,
                                                  bounds[i].hi));
    }
    for (size_t j = 0; j < i; ++j) {
      if (bounds[i].gain == bounds[j].gain) {
        throw invalid_argument("bound", "bound " + std::string(ToString(bounds[i].gain)) +
                                            " is given twice: allowed each gain once");
      }
    }
  }
  limits::RequireCount("global_evaluations", global_evaluations, 0, limits::kMaxEvaluations);
  limits::RequireCount("local_evaluations", local_evaluations, 0, limits::kMaxEvaluations);
  RequireInRange("damping_floor", damping_floor, 0.0, 1.0, true, true);
  RequireNonNegative("hurwitz_margin", hurwitz_margin);
  // Each tilt is a run per evaluation: at most 64, as a study's lists.
  limits::RequireCount("initial_tilts", static_cast<long>(initial_tilts.size()), 1, 64);
  for (double t : initial_tilts) RequireInRange("initial_tilts", t, -M_PI / 2, M_PI / 2, false, false);
  RequirePositive("ise_tau", ise_tau);
  RequireInRange("zeta_spread", zeta_spread, 0.0, 1.0, true, false);
  RequireInRange("rho_spread", rho_spread, 0.0, 1.0, true, false);
  RequireInRange("eps_max", eps_max, 0.0, M_PI / 2, true, false);
}

namespace {

constexpr double kInfeasible = 1e10;

// {objective, constraint <= 0} of the decay objective for one model.
std::array<double, 2> Decay(const Model& m, const Controller& c, const TuneOptions& o) {
  const Linearization l = Linearize(m, c);
  if (!l.found) return {kInfeasible, kInfeasible};
  const double margin = l.spectral_abscissa + o.hurwitz_margin;
  const double damping = o.damping_floor - l.damping_ratio;
  return {l.spectral_abscissa, std::max(margin, damping)};
}

// Whether the linearization's fastest decaying mode would bind an explicit method's step over a run of
// length tau: Dormand-Prince is stable for |lambda| dt below about 3.3, so |lambda| tau > 1e5
// means over 3e4 steps the accuracy does not ask for (a wheel mode at -4e6 with rho = 1e3 took
// 3.6e7 steps and 15 s a run; Rosenbrock took 606 steps and 0.1 s, the states agreeing to 1e-9).
constexpr double kStiffModeTimesTau = 1e5;
bool IsStiff(const Linearization& l, double tau) {
  double fastest = 0.0;
  for (const std::complex<double>& r : l.roots) fastest = std::max(fastest, -r.real());  // decaying
  return fastest * tau > kStiffModeTimesTau;
}

// Integrated squared error of alpha from each initial tilt, with the torque and wheel-speed
// limits as constraints (the runs are unsaturated: the limits bound what the gains may demand);
// a stiff flow runs on the L-stable method.
std::array<double, 2> Ise(const Model& m, const Controller& c, const TuneOptions& o) {
  const Linearization l = Linearize(m, c);
  if (!l.found) return {kInfeasible, kInfeasible};
  const Method method = IsStiff(l, o.ise_tau) ? Method::kRosenbrock4 : Method::kDopri5;
  double constraint = l.spectral_abscissa + o.hurwitz_margin;
  double total = 0.0;
  Controller free = c;
  free.torque_limit.reset();
  free.wheel_speed_limit.reset();
  for (double tilt : o.initial_tilts) {
    SimulateOptions so;
    so.equations = m.is_straight() ? Equations::kReduced : Equations::kFull;
    so.tau_end = o.ise_tau;
    so.method = method;
    so.rtol = 1e-8;
    so.atol = 1e-10;
    so.dt_out = 0.01;
    State s0;
    s0.alpha = tilt;
    const SimulateSummary run = Simulate(m, free, s0, so);
    if (run.termination != Termination::kReachedEnd) return {kInfeasible, kInfeasible};
    const auto& t = run.trajectory;
    // Simpson on the uniform samples (tau_end is a multiple of dt_out).
    const size_t n = (t.size() - 1) & ~size_t{1};
    for (size_t i = 0; i + 2 <= n; i += 2) {
      const double h = t[i + 1].tau - t[i].tau;
      const double a0 = t[i].state.alpha, a1 = t[i + 1].state.alpha, a2 = t[i + 2].state.alpha;
      total += h / 3 * (a0 * a0 + 4 * a1 * a1 + a2 * a2);
    }
    double max_h = 0.0, max_speed = 0.0;
    for (const Sample& p : t) {
      max_h = std::max(max_h, std::fabs(Torque(c, p.state.alpha, p.state.alpha_dot, p.state.A)));
      max_speed = std::max(max_speed, std::fabs(p.state.beta_dot));
    }
    if (c.torque_limit) constraint = std::max(constraint, max_h / *c.torque_limit - 1.0);
    if (c.wheel_speed_limit) constraint = std::max(constraint, max_speed / *c.wheel_speed_limit - 1.0);
  }
  return {total, constraint};
}

// The basin objective: where the flow is planar (PD, k3 = 0, k2 > 0) the true damped basin's area
// in the basin window (ExactBasin); with k3 != 0 the flow is 3-D in (alpha, alpha', A) and the
// area is the caught area of a kTuneBasinGrid^2 grid of (alpha, alpha', A = 0) on the ensemble
// engine's lanes (issue 14 items 2-3); where neither applies (k2 <= 0, or a planar basin that does
// not close), the k2 = 0 separatrix's area.
constexpr int kTuneBasinGrid = 40;
std::array<double, 2> Basin(const Model& m, const Controller& c, const TuneOptions& o) {
  const Linearization l = Linearize(m, c);
  const double constraint = l.found ? l.spectral_abscissa + o.hurwitz_margin : kInfeasible;
  if (!c.is_pid() && c.gains.k2 > 0.0) {
    BasinOptions bo;
    bo.exact_error = false;  // the area alone: its error estimate would trace it twice
    const ExactBasinSummary e = ExactBasin(m, c, bo);
    if (e.closed) return {-e.area, constraint};
  }
  if (c.is_pid() && c.gains.k2 > 0.0 && m.is_straight()) {
    BasinOptions grid;
    grid.alpha_points = grid.alpha_dot_points = kTuneBasinGrid;
    grid.exact = false;
    grid.threads = 0;  // all cores: the optimiser evaluates one point at a time
    return {-wip::Basin(m, c, grid).caught_area, constraint};
  }
  const SeparatrixSummary s = TraceSeparatrix(m, c.gains);
  return {s.found() ? -s.area : 0.0, constraint};
}

std::array<double, 2> Robust(const Model& m, const Controller& c, const TuneOptions& o) {
  std::array<double, 2> worst{-std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity()};
  const double z = m.zeta(), r = m.rho();
  std::vector<std::array<double, 3>> box;
  for (double dz : {-1.0, 1.0}) {
    for (double dr : {-1.0, 1.0}) {
      for (double de : {-1.0, 1.0}) box.push_back({dz, dr, de});
    }
  }
  box.push_back({0.0, 0.0, 0.0});
  for (const auto& corner : box) {
    const Model mm(Params(z * (1 + corner[0] * o.zeta_spread), r * (1 + corner[1] * o.rho_spread)),
                   m.preset(), corner[2] == 0.0 && o.eps_max == 0.0
                                   ? Surface(Flat{})
                                   : Surface(Incline{corner[2] * o.eps_max}));
    const auto v = o.robust_ise ? Ise(mm, c, o) : Decay(mm, c, o);
    worst[0] = std::max(worst[0], v[0]);
    worst[1] = std::max(worst[1], v[1]);
  }
  return worst;
}

// The objective and constraint as Tune evaluates them: {objective, constraint}; throws nothing
// (a failure gives {inf, inf}).
std::array<double, 2> EvaluateTuneObjective(const Model& model, const Controller& controller,
                                            const TuneOptions& options) {
  try {
    switch (options.objective) {
      case TuneObjective::kDecay: return Decay(model, controller, options);
      case TuneObjective::kIse: return Ise(model, controller, options);
      case TuneObjective::kBasin: return Basin(model, controller, options);
      case TuneObjective::kRobust: return Robust(model, controller, options);
    }
  } catch (const std::exception&) {
  }
  return {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
}

}  // namespace

CsvTable TuneSummary::HistoryTable() const {
  CsvTable t({"index", "phase", "k1", "k2", "k3", "h0", "objective", "constraint", "feasible",
              "failed"});
  for (const TuneEvaluation& e : history) {
    t.AddTextRow({std::to_string(e.index), std::string(ToString(e.phase)), FormatNumber(e.gains.k1),
                  FormatNumber(e.gains.k2), FormatNumber(e.gains.k3), FormatNumber(e.gains.h0),
                  FormatNumber(e.objective), FormatNumber(e.constraint), e.feasible ? "1" : "0",
                  e.failed ? "1" : "0"});
  }
  return t;
}

namespace {

struct Problem {
  const Model* model;
  Controller base;
  const TuneOptions* options;
  std::vector<GainBound> bounds;
  std::vector<TuneEvaluation>* history;
  TunePhase phase;
  const ProgressCallback* progress;
  int budget = 0;
  // Cache of the last evaluation (NLopt asks for the objective and the constraint separately).
  std::vector<double> last_x;
  std::array<double, 2> last{0.0, 0.0};

  Gains GainsAt(const double* x) const {
    Gains g = base.gains;
    for (size_t i = 0; i < bounds.size(); ++i) {
      SetGain(bounds[i].gain, x[i], &g);
    }
    return g;
  }

  const std::array<double, 2>& At(const double* x) {
    // A cancellation stops the phase (nlopt.hpp's wrapper turns forced_stop into a stop; never
    // an exception across NLopt's C code); Tune then throws wip::cancelled.
    if (CancelRequested()) throw nlopt::forced_stop();
    const std::vector<double> key(x, x + bounds.size());
    if (key == last_x) return last;
    TuneEvaluation e;
    e.index = static_cast<int>(history->size());
    e.phase = phase;
    e.gains = GainsAt(x);
    Controller c = base;
    c.gains = e.gains;
    try {
      last = EvaluateTuneObjective(*model, c, *options);
      e.failed = !std::isfinite(last[0]) || !std::isfinite(last[1]);
    } catch (...) {  // never across the callback
      e.failed = true;
    }
    if (e.failed) {
      last = {kInfeasible, kInfeasible};
      e.note = "evaluation failed";
    }
    e.objective = last[0];
    e.constraint = last[1];
    e.feasible = !e.failed && last[1] <= 0.0;
    history->push_back(e);
    last_x = key;
    if (*progress) (*progress)(history->size(), static_cast<size_t>(budget));
    if (CancelRequested()) throw nlopt::forced_stop();
    return last;
  }
};

double ObjectiveCallback(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithms only
  return static_cast<Problem*>(data)->At(x)[0];
}

double ConstraintCallback(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;
  return static_cast<Problem*>(data)->At(x)[1];
}

TuneTermination TerminationOf(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return TuneTermination::kSuccess;
    case nlopt::STOPVAL_REACHED: return TuneTermination::kStopvalReached;
    case nlopt::FTOL_REACHED: return TuneTermination::kFtolReached;
    case nlopt::XTOL_REACHED: return TuneTermination::kXtolReached;
    case nlopt::MAXEVAL_REACHED: return TuneTermination::kMaxevalReached;
    case nlopt::MAXTIME_REACHED: return TuneTermination::kMaxtimeReached;
    default: return TuneTermination::kFailure;
  }
}

// One phase of the optimisation: `algorithm` over the box [lo, hi] under the tuning constraint,
// from x (overwritten by NLopt's result) with at most `evaluations`; `configure` adds the phase's
// own settings. A throw inside NLopt (a roundoff-limited stop) ends the phase as a failure; a
// cancellation requested by the progress callback throws wip::cancelled.
template <class Configure>
nlopt::result RunPhase(nlopt::algorithm algorithm, Problem* p, const std::vector<double>& lo,
                       const std::vector<double>& hi, int evaluations, Configure&& configure,
                       std::vector<double>* x) {
  nlopt::opt opt(algorithm, static_cast<unsigned>(x->size()));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(ObjectiveCallback, p);
  opt.add_inequality_constraint(ConstraintCallback, p, 0.0);
  opt.set_maxeval(evaluations);
  configure(opt);
  double best = 0.0;
  nlopt::result result = nlopt::FAILURE;
  try {
    result = opt.optimize(*x, best);
  } catch (const std::exception&) {  // nlopt::forced_stop of a cancellation included
  }
  ThrowIfCancelled();  // a progress callback asked to stop: the phase ended by forced_stop
  return result;
}

// The global and local evaluation budgets: the options' where given, else by the objective's
// cost (a basin or an ISE run costs many trajectories).
std::pair<int, int> EvaluationBudget(const TuneOptions& o) {
  const bool heavy = o.objective == TuneObjective::kIse ||
                     (o.objective == TuneObjective::kRobust && o.robust_ise);
  const int global = o.global_evaluations > 0 ? o.global_evaluations
                     : o.objective == TuneObjective::kBasin ? 300 : heavy ? 400 : 1500;
  const int local = o.local_evaluations > 0 ? o.local_evaluations
                    : o.objective == TuneObjective::kBasin ? 100 : heavy ? 150 : 400;
  return {global, local};
}

}  // namespace

TuneSummary Tune(const Model& model, const Controller& controller, const TuneOptions& o,
                 const ProgressCallback& progress) {
  o.Validate();
  controller.Validate();
  RequireIdealTorque(controller, "tune");  // the reduced flow: no motor
  for (const GainBound& b : o.bounds) {
    RequireFinite(std::string(ToString(b.gain)), b.lo);
    RequireFinite(std::string(ToString(b.gain)), b.hi);
  }
  const auto [global, local] = EvaluationBudget(o);
  TuneSummary s;
  Problem p{&model, controller, &o, o.bounds, &s.history, TunePhase::kGlobal, &progress, global + local, {}, {0.0, 0.0}};
  const unsigned n = static_cast<unsigned>(o.bounds.size());
  std::vector<double> lo, hi, x;
  for (const GainBound& b : o.bounds) {
    lo.push_back(b.lo);
    hi.push_back(b.hi);
    x.push_back(0.5 * (b.lo + b.hi));
  }
  nlopt::srand(o.seed);
  nlopt::result result = RunPhase(nlopt::GN_ISRES, &p, lo, hi, global, [](nlopt::opt&) {}, &x);
  // Start the local phase from the best feasible point seen (ISRES returns its own best).
  const TuneEvaluation* incumbent = nullptr;
  for (const TuneEvaluation& e : s.history) {
    if (e.feasible && (incumbent == nullptr || e.objective < incumbent->objective)) incumbent = &e;
  }
  if (incumbent != nullptr) {
    const Gains g = incumbent->gains;
    for (size_t i = 0; i < n; ++i) {
      x[i] = GainOf(o.bounds[i].gain, g);
    }
  }
  p.phase = TunePhase::kLocal;
  p.last_x.clear();
  result = RunPhase(nlopt::LN_COBYLA, &p, lo, hi, local, [&](nlopt::opt& opt) {
    opt.set_xtol_rel(1e-10);
    opt.set_ftol_abs(1e-14);
    std::vector<double> dx;
    for (size_t i = 0; i < n; ++i) dx.push_back(std::max(1e-6, 0.05 * (hi[i] - lo[i])));
    opt.set_initial_step(dx);
  }, &x);
  s.termination = TerminationOf(result);
  s.evaluations = static_cast<int>(s.history.size());
  // The optimum: the best feasible evaluation of both phases.
  incumbent = nullptr;
  for (const TuneEvaluation& e : s.history) {
    if (e.feasible && (incumbent == nullptr || e.objective < incumbent->objective)) incumbent = &e;
  }
  const bool negate = o.objective == TuneObjective::kBasin;
  if (incumbent != nullptr) {
    s.feasible = true;
    s.gains = incumbent->gains;
    s.objective = negate ? -incumbent->objective : incumbent->objective;
  } else {
    // No feasible point: report the least violation, not a number where there is none.
    const TuneEvaluation* least = nullptr;
    for (const TuneEvaluation& e : s.history) {
      if (!e.failed && (least == nullptr || e.constraint < least->constraint)) least = &e;
    }
    s.gains = least != nullptr ? least->gains : p.GainsAt(x.data());
    s.objective = NAN;
    s.status = TuneStatus::kInfeasible;
  }
  Controller paper = controller;
  paper.gains = kPaperPidGains;
  const auto at_paper = EvaluateTuneObjective(model, paper, o);
  s.paper_objective = negate ? -at_paper[0] : at_paper[0];
  s.paper_feasible = at_paper[1] <= 0.0;
  if (o.objective == TuneObjective::kBasin && s.feasible) {
    Controller c = controller;
    c.gains = s.gains;
    BasinOptions bo;
    bo.alpha_points = bo.alpha_dot_points = 40;
    bo.alpha_lo = bo.alpha_dot_lo = -2.0;
    bo.alpha_hi = bo.alpha_dot_hi = 2.0;
    bo.fate.tau_end = 200.0;
    bo.exact = false;  // the grid's area is reported
    if (c.gains.k2 > 0) s.basin_caught_area = wip::Basin(model, c, bo).caught_area;
  }
  s.message = s.feasible
      ? fmt::format("{}: {} evaluations, optimum {:.10g} at k1 = {:.8g}, k2 = {:.8g}, k3 = {:.8g}, "
                    "h0 = {:.8g} (paper's gains: {:.10g})", ToString(o.objective), s.evaluations,
                    s.objective, s.gains.k1, s.gains.k2, s.gains.k3, s.gains.h0, s.paper_objective)
      : fmt::format("{}: {} evaluations, infeasible: no evaluated gains met the constraints "
                    "(Hurwitz margin {:g}{}); least violation at k1 = {:.8g}, k2 = {:.8g}, k3 = "
                    "{:.8g}, h0 = {:.8g}", ToString(o.objective), s.evaluations, o.hurwitz_margin,
                    o.objective == TuneObjective::kDecay
                        ? fmt::format(", damping floor {:g}", o.damping_floor) : "",
                    s.gains.k1, s.gains.k2, s.gains.k3, s.gains.h0);
  return s;
}

}  // namespace wip

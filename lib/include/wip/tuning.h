// Gain tuning with NLopt (the only file that touches NLopt, STYLE.md practice 8): a global
// algorithm (ISRES, seeded) then a local polish (COBYLA), with bounds, a Hurwitz-margin
// constraint, and a history of every evaluation. Exceptions never cross an NLopt callback: a
// failed evaluation is recorded and scored as infeasible (STYLE.md practice 5).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "wip/enum_names.h"
#include "wip/control.h"
#include "wip/io.h"
#include "wip/model.h"
#include "wip/parallel.h"
#include "wip/parameter.h"

namespace wip {

enum class TuneObjective {
  kDecay,   // minimise the spectral abscissa, subject to a damping-ratio floor
  kBasin,   // maximise the basin: PD with k2 > 0, the exact damped basin's area in the default
            // basin window (ExactBasin); else the area inside the k2 = 0 separatrix (checked at
            // the optimum by a basin grid)
  kIse,     // minimise sum of int alpha^2 dtau from a set of initial tilts, within the limits
  kRobust,  // minimise the worst case of kDecay (or kIse) over ranges of zeta, rho, eps
};
inline constexpr EnumName<TuneObjective> kTuneObjectiveNames[] = {
    {TuneObjective::kDecay, "decay"},
    {TuneObjective::kBasin, "basin"},
    {TuneObjective::kIse, "ise"},
    {TuneObjective::kRobust, "robust"},
};
std::string_view ToString(TuneObjective o);
TuneObjective ParseTuneObjective(std::string_view name);  // throws invalid_argument("objective")

struct GainBound {
  Parameter gain = Parameter::kK1;  // k1, k2, k3 or h0 (parameter.h kGainNames)
  double lo = 0.0, hi = 1.0;
};
GainBound ParseGainBound(const std::string& spec);  // NAME:LO:HI; throws invalid_argument("bound")

struct TuneOptions {
  TuneObjective objective = TuneObjective::kDecay;
  std::vector<GainBound> bounds;     // the free gains; the others keep the controller's values
  unsigned seed = 1;                 // the global phase is stochastic: the same seed, the same run
  int global_evaluations = 0;        // 0: the objective's default budget (under a minute here)
  int local_evaluations = 0;
  double damping_floor = 0.2;        // kDecay: min over roots of -Re/|lambda|
  double hurwitz_margin = 1e-3;      // every objective: spectral abscissa <= -margin
  std::vector<double> initial_tilts = {0.1, 0.2, 0.3};  // kIse
  double ise_tau = 30.0;             // kIse horizon
  // kRobust: the parameter box sampled at its corners and centre.
  double zeta_spread = 0.1;          // relative, zeta (1 +- spread)
  double rho_spread = 0.1;
  double eps_max = 0.05;             // eps in [-eps_max, eps_max]
  bool robust_ise = false;           // kRobust over kIse instead of kDecay
  void Validate() const;
};

// The optimiser's phases: NLopt's global ISRES, then the local COBYLA from the best point.
enum class TunePhase { kGlobal, kLocal };
inline constexpr EnumName<TunePhase> kTunePhaseNames[] = {
    {TunePhase::kGlobal, "global"},
    {TunePhase::kLocal, "local"},
};
std::string_view ToString(TunePhase phase);

// NLopt's result of the last phase (nlopt::result, named as NLopt's documentation does).
enum class TuneTermination {
  kSuccess, kStopvalReached, kFtolReached, kXtolReached, kMaxevalReached, kMaxtimeReached, kFailure
};
inline constexpr EnumName<TuneTermination> kTuneTerminationNames[] = {
    {TuneTermination::kSuccess, "success"},
    {TuneTermination::kStopvalReached, "stopval_reached"},
    {TuneTermination::kFtolReached, "ftol_reached"},
    {TuneTermination::kXtolReached, "xtol_reached"},
    {TuneTermination::kMaxevalReached, "maxeval_reached"},
    {TuneTermination::kMaxtimeReached, "maxtime_reached"},
    {TuneTermination::kFailure, "failure"},
};
std::string_view ToString(TuneTermination termination);

// Whether a feasible point was found.
enum class TuneStatus { kOptimal, kInfeasible };
inline constexpr EnumName<TuneStatus> kTuneStatusNames[] = {
    {TuneStatus::kOptimal, "optimal"},
    {TuneStatus::kInfeasible, "infeasible"},
};
std::string_view ToString(TuneStatus status);

struct TuneEvaluation {
  int index = 0;
  TunePhase phase = TunePhase::kGlobal;
  Gains gains;
  double objective = 0.0;     // the value minimised (areas are negated)
  double constraint = 0.0;    // <= 0 when feasible
  bool feasible = false;
  bool failed = false;        // the evaluation threw; recorded, never propagated
  std::string note;
};

struct TuneSummary {
  Gains gains;                 // the optimum
  double objective = 0.0;      // at the optimum (natural sign: areas positive)
  double paper_objective = 0.0;  // the same objective at the paper's gains (1.5, 0.2, 0.05)
  bool paper_feasible = false;
  int evaluations = 0;
  TuneTermination termination = TuneTermination::kFailure;  // NLopt's result of the last phase
  std::vector<TuneEvaluation> history;
  double basin_caught_area = 0.0;  // kBasin: caught area of a basin grid at the optimum (k2 of
                                   // the controller, > 0)
  bool feasible = false;
  // kOptimal when a feasible point was found; else kInfeasible (objective NaN internally, null in
  // JSON, "none" in CSV) and `gains` are those of the least constraint violation.
  TuneStatus status = TuneStatus::kOptimal;
  std::string message;
  CsvTable HistoryTable() const;
};

// A cancellation requested by `progress` (parallel.h) stops it with wip::cancelled.
TuneSummary Tune(const Model& model, const Controller& controller, const TuneOptions& options,
                 const ProgressCallback& progress = {});

}  // namespace wip

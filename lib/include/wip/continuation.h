// Pseudo-arclength continuation of the equilibria of the reduced flow (alpha, alpha', A) in one
// parameter, and of its fold and Hopf points in two (issue 15, items 1-3). PD (k3 = 0): the
// equilibria are the zeros of G(alpha; parameter) (ERRATA.md 2.4), the flow is planar. PID: alpha
// = 0 and the integral state A solves G(0) = 0 with h0 + k3 A (ERRATA.md 2.4-2.5); the flow is
// the 3-D (alpha, alpha', A) system. Every derivative is exact (Jets and forward Taylor numbers on
// the templated right-hand side of dynamics.h); the control law is followed unsaturated.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wip/classify.h"
#include "wip/control.h"
#include "wip/enum_names.h"
#include "wip/io.h"
#include "wip/model.h"
#include "wip/parameter.h"

namespace wip {

// What a continuation starts from (CLI.md `wip continue --start`).
enum class ContinuationStart { kEquilibrium, kFold, kHopf, kCycle, kStickSlip };
inline constexpr EnumName<ContinuationStart> kContinuationStartNames[] = {
    {ContinuationStart::kEquilibrium, "equilibrium"},
    {ContinuationStart::kFold, "fold"},
    {ContinuationStart::kHopf, "hopf"},
    {ContinuationStart::kCycle, "cycle"},
    {ContinuationStart::kStickSlip, "stick-slip"},
};
std::string_view ToString(ContinuationStart start);

// The special points of CLI.md that equilibrium, fold and Hopf curves carry.
enum class SpecialKind {
  kFold,             // limit point of an equilibrium branch: G_alpha = 0 (dparameter/ds = 0)
  kBranchPoint,      // two branches cross: G = G_alpha = G_parameter = 0 (the flat pitchfork)
  kHopf,             // a pair +-i omega, omega > 0, no zero eigenvalue
  kGeneralisedHopf,  // on a Hopf curve: the first Lyapunov coefficient changes sign
  kBogdanovTakens,   // on a fold or Hopf curve: a double zero eigenvalue
  kCusp,             // on a fold curve: G = G_alpha = G_alpha_alpha = 0
  kFoldOfCycles,     // on a cycle branch: dparameter/ds = 0, a multiplier +1 (two cycles meet)
  kPeriodDoubling,   // on a cycle branch: a multiplier -1
  kStructureChange,  // a stick-slip cycle gains or loses a phase (dwell -> 0, grazing)
  kEnd,              // the branch left the range
};
inline constexpr EnumName<SpecialKind> kSpecialKindNames[] = {
    {SpecialKind::kFold, "fold"},
    {SpecialKind::kBranchPoint, "branch_point"},
    {SpecialKind::kHopf, "hopf"},
    {SpecialKind::kGeneralisedHopf, "generalised_hopf"},
    {SpecialKind::kBogdanovTakens, "bogdanov_takens"},
    {SpecialKind::kCusp, "cusp"},
    {SpecialKind::kFoldOfCycles, "fold_of_cycles"},
    {SpecialKind::kPeriodDoubling, "period_doubling"},
    {SpecialKind::kStructureChange, "structure_change"},
    {SpecialKind::kEnd, "end"},
};
std::string_view ToString(SpecialKind kind);

// The curve a Branch follows: equilibria in one parameter, folds or Hopf points in two, the
// periodic orbits born at a Hopf point, or the soft ground's stick-slip cycle, in one parameter.
enum class CurveKind { kEquilibria, kFolds, kHopf, kCycles, kStickSlip };
inline constexpr EnumName<CurveKind> kCurveKindNames[] = {
    {CurveKind::kEquilibria, "equilibria"}, {CurveKind::kFolds, "fold"}, {CurveKind::kHopf, "hopf"},
    {CurveKind::kCycles, "cycle"}, {CurveKind::kStickSlip, "stick-slip"}};
std::string_view ToString(CurveKind kind);

// How the first Lyapunov coefficient is normalised (MATCONT's convention), as the JSON states it.
inline constexpr std::string_view kLyapunovNormalisation =
    "MATCONT: A q = i omega q, A^T p = -i omega p, <q,q> = <p,q> = 1; l1 = Re[<p,C(q,q,qbar)> - "
    "2 <p,B(q,A^-1 B(q,qbar))> + <p,B(qbar,(2 i omega - A)^-1 B(q,q))>] / (2 omega); negative: "
    "supercritical";

struct ContinuationOptions {
  Parameter parameter = Parameter::kK1;
  double from = 0.0, to = 1.0;           // the branch starts at `from` and heads for `to`
  std::optional<Parameter> parameter2;   // fold and Hopf curves only
  double from2 = 0.0, to2 = 1.0;         // parameter2 is `from2` on the starting branch
  ContinuationStart start = ContinuationStart::kEquilibrium;
  double alpha = 0.0;          // guess of the starting equilibrium's alpha (PD), [-pi, pi]
  double max_step = 0.02;      // arclength step bound, (0, 1]
  double min_step = 1e-9;      // (0, max_step]: a smaller step ends the branch
  int max_points = 20000;      // [2, 1e6]
  double rtol = 1e-11;         // cycles: relative (and, x 1e-2, absolute) tolerance, [1e-13, 1e-6]
  // Throws wip::invalid_argument naming the field: parameter values in their domains (parameter.h),
  // from != to, parameter2 distinct and only with start fold|hopf (then required), nu only with
  // start stick-slip and eps not with it (soft ground is flat), k3 ranges that do not contain 0
  // (A* = h*/k3 leaves to infinity).
  void Validate() const;
};

// Half the range of alpha, and of beta' about its steady drift (beta'(T) t / T: on an incline the
// wheel accelerates while the body wobbles), over one period of a cycle.
struct CycleAmplitude {
  double alpha = 0.0, beta_dot = 0.0;
};

struct ContinuationPoint {
  double parameter = 0.0;
  std::optional<double> parameter2;
  double alpha = 0.0;
  double A = 0.0;  // integral state (PID); 0 for PD
  EquilibriumType type = EquilibriumType::kUndetermined;
  std::vector<std::complex<double>> eigenvalues;   // of the 2x2 (PD) or 3x3 (PID) Jacobian
  std::optional<SpecialKind> special;              // a located special point, else a step
  std::optional<double> lyapunov_coefficient;      // along Hopf curves (and at Hopf points)
  // Cycles (curve cycle | stick-slip): alpha, A above are the orbit's point on its section, the
  // period (tau), the dwell of the stick phase that starts on the section (stick-slip; as
  // wip cycle's stick_dwell), the amplitudes, and the multipliers:
  // Floquet (cycle: the monodromy matrix's, the trivial +1 included) or the return map's.
  std::optional<double> period, dwell;
  std::optional<CycleAmplitude> amplitude;
  std::vector<std::complex<double>> multipliers;
  bool stable = false;  // cycles: every nontrivial multiplier inside the unit circle
};

struct SpecialPoint {
  SpecialKind kind = SpecialKind::kEnd;
  ContinuationPoint point;
  // Hopf (and along Hopf curves): the first Lyapunov coefficient, normalised as MATCONT
  // (<q, q> = <p, q> = 1); negative: supercritical, a small stable cycle is born.
  std::optional<double> lyapunov_coefficient;
  std::optional<double> frequency;  // omega of the pair +-i omega
  std::string note;
};

struct Branch {
  CurveKind curve = CurveKind::kEquilibria;
  Parameter parameter = Parameter::kK1;
  std::optional<Parameter> parameter2;
  bool pid = false;
  std::vector<ContinuationPoint> points;  // in arclength order, special points included
  std::vector<SpecialPoint> special_points;
  int rejected_neutral_saddles = 0;  // H = 0 crossings with a real pair +-lambda: not Hopf points
  std::string message;
};

// Continues from `start`: equilibrium: the branch in `parameter` from the equilibrium nearest
// options.alpha at `from`; fold | hopf: the first such point on that branch (parameter2 at from2)
// is continued as a curve in (parameter, parameter2), both ways, inside the box of the two ranges;
// cycle: the periodic orbits born at the first Hopf point of that branch, continued in
// `parameter` by shooting; stick-slip: the soft ground's stick-slip cycle at `from` (nu or a
// gain), continued in `parameter` as a fixed point of its event-to-event return map.
// equilibrium, fold, hopf and cycle need a straight rigid path (flat or incline), stick-slip soft
// ground; throws wip::invalid_argument on bad input, including a branch without the requested
// starting point.
Branch Continue(const Model& model, const Gains& gains, const ContinuationOptions& options);

// The first special point of `kind` on the branch, or null.
const SpecialPoint* FirstSpecialPoint(const Branch& b, SpecialKind kind);

// The verdict of a Hopf point's first Lyapunov coefficient, in words.
std::string HopfVerdict(double l1);

// The type a point is listed with: its equilibrium's, or stable_cycle | unstable_cycle.
std::string_view PointType(const Branch& b, const ContinuationPoint& p);
// The branch as a CSV table, one row a point with its special kind (CLI.md `wip continue --out`).
CsvTable BranchTable(const Branch& b, std::vector<std::string> provenance);

// The Hopf normal form at an equilibrium (alpha, 0, A) with a pair +-i omega: eigenvectors
// A q = i omega q, A^T p = -i omega p with <q, q> = 1, <p, q> = conj(p)^T q = 1, and Kuznetsov's
// first Lyapunov coefficient (Elements of Applied Bifurcation Theory, eq. 3.20; MATCONT nf_H):
// l1 = Re[<p, C(q,q,qbar)> - 2 <p, B(q, A^-1 B(q,qbar))> + <p, B(qbar, (2 i omega - A)^-1 B(q,q))>]
// / (2 omega), B and C the exact second and third derivatives of the reduced flow. PID where
// gains.k3 != 0 (3-D), else the planar PD flow; throws wip::invalid_argument("hopf") where the
// Jacobian has no complex pair.
struct HopfNormalForm {
  double omega = 0.0;
  double lyapunov_coefficient = 0.0;
  std::vector<std::complex<double>> q, p;  // (alpha, alpha'[, A])
};
HopfNormalForm HopfCoefficients(const Model& model, const Gains& gains, double alpha, double A);

}  // namespace wip

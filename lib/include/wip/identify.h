// Identification of a robot's model from its own logged runs (CLI.md `wip identify`): nonlinear
// least squares with Ceres by multiple shooting over the full 2-DOF equations (dynamics.h FullRhs,
// SOFT.md's stick-slip law on soft ground), exact derivatives by Jets through the integrator, the
// covariance of the estimates under the continuity constraints (from the Jacobian Ceres
// evaluates) and a whiteness test of the residuals.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wip/control.h"
#include "wip/enum_names.h"
#include "wip/model.h"
#include "wip/parallel.h"
#include "wip/si.h"

namespace wip {

// One logged run, as read: time, tilt and wheel angle, and where the log has them the rates and
// the commanded torque. A log of `wip simulate --out` (column `tau`) is dimensionless; one with
// column `t` is in seconds, rad/s and N m and needs the robot's units (ToDimensionless).
struct RunLog {
  std::string source;         // the file's name, for messages
  bool dimensionless = false;
  std::vector<double> time;   // t [s] or tau
  std::vector<double> alpha;  // rad
  std::vector<double> beta;   // rad
  std::vector<double> alpha_dot, beta_dot;  // rad/s or per tau; empty where the log has none
  std::vector<double> torque;               // the commanded motor torque, N m or h; empty: none
  std::vector<int> line;      // the file line of each sample, for messages
  size_t size() const { return time.size(); }
};

// Reads a CSV log: '#' lines are comments, the first other line the header (t or tau, alpha, beta,
// optional alpha_dot, beta_dot, torque; other columns are ignored). Every bad log throws
// wip::invalid_argument("data", "FILE:LINE: ...") naming what is wrong and what is allowed: a
// missing column, a field that is no finite number or beyond its bound (limits.h: |t| <=
// kMaxLogTime, |alpha| <= pi, |beta| <= kMaxLogBeta, rates within kMaxLogRate, |torque| <=
// kMaxLogTorque), time not increasing, fewer than two samples.
RunLog ReadRunLog(const std::string& path);
RunLog ParseRunLog(std::string_view text, const std::string& source);
// The log in the model's units (tau, per tau, h): unchanged if it is dimensionless; else `si`
// converts it, and without units a log in seconds is refused (wip::invalid_argument "data").
RunLog ToDimensionless(const RunLog& log, const SiUnits* si);
// The same for several logs, which must be of one kind: all in seconds or all in tau (a mix is
// refused naming the first log of the other kind).
std::vector<RunLog> ToDimensionless(const std::vector<RunLog>& logs, const SiUnits* si);

// The quantities a fit may estimate. The motor factor kappa scales the applied torque
// (h_applied = kappa h), so kappa and a gain enter only as their product: asking for both is refused.
enum class FitParameter { kZeta, kRho, kNu, kMotorGain, kK1, kK2, kK3, kH0, kInitialState };
inline constexpr EnumName<FitParameter> kFitParameterNames[] = {
    {FitParameter::kZeta, "zeta"},       {FitParameter::kRho, "rho"},
    {FitParameter::kNu, "nu"},           {FitParameter::kMotorGain, "motor_gain"},
    {FitParameter::kK1, "k1"},           {FitParameter::kK2, "k2"},
    {FitParameter::kK3, "k3"},           {FitParameter::kH0, "h0"},
    {FitParameter::kInitialState, "initial_state"},
};
std::string_view ToString(FitParameter p);
// "zeta,rho,motor_gain": each once, in any order; returned in the table's order. Throws
// wip::invalid_argument("fit") for an unknown or repeated name, an empty list, or motor_gain with
// a gain or h0.
std::vector<FitParameter> ParseFitList(std::string_view list);

// The loss on each sample's residual (in units of its signal's sigma): squared, or Ceres's Huber or
// Cauchy loss at the scale of 95% efficiency for Gaussian noise (1.345, 2.385), by iteratively
// reweighted least squares.
enum class FitLoss { kSquared, kHuber, kCauchy };
inline constexpr EnumName<FitLoss> kFitLossNames[] = {
    {FitLoss::kSquared, "squared"}, {FitLoss::kHuber, "huber"}, {FitLoss::kCauchy, "cauchy"}};
std::string_view ToString(FitLoss loss);
FitLoss ParseFitLoss(std::string_view name);  // throws wip::invalid_argument("loss")

// How the last Ceres solve of a fit ended: converged, stopped at its iteration budget, or failed
// (the residuals could not be evaluated at the start, or the fit's residuals are not finite); a fit
// that did not converge reports no statistics it could not compute.
enum class FitTermination { kConvergence, kNoConvergence, kFailure };
inline constexpr EnumName<FitTermination> kFitTerminationNames[] = {
    {FitTermination::kConvergence, "CONVERGENCE"},
    {FitTermination::kNoConvergence, "NO_CONVERGENCE"},
    {FitTermination::kFailure, "FAILURE"}};
std::string_view ToString(FitTermination t);

struct IdentifyOptions {
  std::vector<FitParameter> fit;  // what to estimate; the model's values hold the rest
  FitLoss loss = FitLoss::kSquared;
  // Shooting segments per log, at most samples/4 of every log (refused beyond); 0: one per 50
  // samples (at most 32), or with a torque column one per unit of tau (at most 256), since the
  // replayed flow is open-loop unstable.
  int segments = 0;
  double step = 0.02;     // the largest Runge-Kutta 4 step in tau, (0, 1]
  int max_iterations = 200;   // per Ceres solve, [1, 10000]
  double significance = 0.01;  // of the whiteness test, (0, 0.5)
  int lags = 20;          // autocorrelation lags of the whiteness test, [1, 200]
  // Whether the gains and the logged torques were made dimensionless with U = 2 M r g of a robot
  // file (UseRobotUnits): rho = r/l then also sets that unit, and fitting it is refused.
  bool rho_sets_torque_unit = false;
  void Validate() const;  // throws wip::invalid_argument naming the field and its range
};
// Marks the options for gains and logs converted with the robot's units (si.h): under a preset
// whose torque unit is 2 M r g (paper, physical), rho_sets_torque_unit.
void UseRobotUnits(const SiUnits& si, IdentifyOptions* options);

struct Estimate {
  std::string name;  // zeta, rho, nu, motor_gain, k1, ..., alpha0 (log i > 1: alpha0_i), ...
  double value = 0.0;
  std::optional<double> std;  // none where the covariance is rank-deficient
};

// The Ljung-Box test of each signal's standardised residuals in each log, over `lags` lags; the
// worst one, its p-value Bonferroni-corrected for the number of tests, decides.
// statistic and p_value are none (and passed false) where the residuals are not finite: a failed fit.
struct Whiteness {
  bool passed = false;
  std::optional<double> statistic;  // Ljung-Box Q of the worst signal
  std::optional<double> p_value;    // corrected, in [0, 1]
  int lags = 0;
  std::string worst;       // "alpha" or "beta" (with the log's index when there are several)
};

struct SignalRms {
  std::string signal;  // alpha, beta, alpha_dot, beta_dot
  // of model - data: rad, and rates per tau (InLogUnits: rad/s for a log in s); none where the
  // residuals are not finite (a failed fit)
  std::optional<double> rms;
};

struct ResidualRow {
  int log = 0;       // index of the log
  double time = 0.0;  // tau (InLogUnits: t in s for a log in seconds)
  double alpha = 0.0, beta = 0.0;  // model - data
  double weight = 1.0;  // the robust loss's weight of the sample (1 under squared loss)
};

struct IdentifySummary {
  std::vector<Estimate> estimates;
  std::vector<std::vector<double>> correlation;  // of the estimates, in their order; empty: none
  std::vector<SignalRms> residual_rms;
  Whiteness whiteness;
  int iterations = 0;      // Ceres iterations, all solves together
  FitTermination termination = FitTermination::kFailure;  // of the last solve
  bool converged() const { return termination == FitTermination::kConvergence; }
  int segments = 0;         // shooting segments per log used
  double seconds = 0.0;     // wall time of the fit
  std::optional<Model> model;  // the model and controller with the estimates in place
  Controller controller;
  std::vector<ResidualRow> residuals;
  std::vector<std::string> warnings;
};

// Fits `model` and `controller` (the known values and the starting point of the estimates) to the
// logs, given in the model's units (ToDimensionless). Validates the options against the model
// (nu only on soft ground, gains not with a torque column, at least as many samples as unknowns)
// before any work, throwing wip::invalid_argument naming the field. The work is bounded before it
// starts (README "Limits"): a fit over limits::kMaxIdentifyWork, or whose dense matrices would
// not fit in memory, is refused with the estimate. `progress` (parallel.h) is called on the
// calling thread at each Ceres iteration and about ten times a second during an evaluation; a
// cancellation it requests stops the fit within one integration segment and throws wip::cancelled.
IdentifySummary Identify(const Model& model, const Controller& controller,
                         const std::vector<RunLog>& logs, const IdentifyOptions& options,
                         const ProgressCallback& progress = {});

// The result's residual times and rate RMS in the units of logs in seconds (t, rad/s), as read
// (`seconds`: the logs had a column t); unchanged otherwise.
IdentifySummary InLogUnits(IdentifySummary result, const SiUnits* si, bool seconds);

}  // namespace wip

// The JSON of every result (CLI.md), written once for both faces: the CLI prints it (`--json`) and
// the Python module returns it (to_dict(), the "si" blocks). One ToJson per library type, so that a
// type reads the same wherever it appears; a command adds its context (the Envelope, the options it
// echoes) next to ToJson(summary). nlohmann::json stays here, out of lib/. The definitions lie
// in front/src/, one file per kind of result (model, simulate, phase, pid, continuation, identify,
// report).
#pragma once

#include <complex>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wip/basin.h"
#include "wip/certify.h"
#include "wip/continuation.h"
#include "wip/control.h"
#include "wip/digital.h"
#include "wip/equilibria.h"
#include "wip/identify.h"
#include "wip/linearize.h"
#include "wip/margins.h"
#include "wip/model.h"
#include "wip/model_choice.h"
#include "wip/report.h"
#include "wip/routh_hurwitz.h"
#include "wip/separatrix.h"
#include "wip/simulate.h"
#include "wip/simulation.h"
#include "wip/soft_cycle.h"
#include "wip/soft_equilibria.h"
#include "wip/soft_simulate.h"
#include "wip/stability_map.h"
#include "wip/sweep.h"
#include "wip/symbolic.h"
#include "wip/tuning.h"
#include "wip/uneven.h"

namespace wip::front {

using nlohmann::json;

// Prints a JSON document (2-space indent) on stdout.
void PrintJson(const json& j);

// The model echo of every command: preset, parameters, coefficients, gains, convention, limits.
json ModelJson(const Model& model, const Controller& controller);
// Its two halves (Python's Model.to_dict() and Controller.to_dict()): the model alone (preset,
// parameters, coefficients, convention, curve), and the gains with the limits (null where none).
json ToJson(const Model& model);
json ToJson(const Controller& controller);
// The motor (motor.h): {"c_m", "h_s", "back_emf_compensation"} and, where it came from a robot
// file, its SI keys (SiMotorJson); the model echo and the si block carry it only with a motor.
json MotorJson(const Motor& motor);
json SiMotorJson(const SiMotor& motor);
// {"wip_version", "model"}: what every model-based command's document starts from.
json Envelope(const Model& model, const Controller& controller);
// The envelope with a summary's `fields` beside it: Envelope(m, c, ToJson(summary)).
json Envelope(const Model& model, const Controller& controller, const json& fields);
// As above, and "si" (SiJson) where a robot file was given.
json Envelope(const ModelAndController& r, const json& fields);
// The SI echo of a robot file (CLI.md "si"): whether the preset is physical, the time and torque
// units, the gains and limits of `controller` in SI, each quantity's unit in its name.
json SiJson(const SiUnits& si, const Model& model, const Controller& controller);
// `gains` in SI: kp_N_m_per_rad, kd_N_m_s_per_rad, ki_N_m_per_rad_s, h0_N_m.
json SiGainsJson(const SiUnits& si, const Gains& gains);
// A time (tau) in seconds and a list of them; null stays null.
json SecondsJson(const SiUnits& si, const json& tau);

// ---- SI, with a robot file (si.h): the fields a summary adds to "si" -------------------------
json SiJson(const SiUnits& si, const State& s);           // alpha_rad, rates in rad/s, ground speed
json SiJson(const SiUnits& si, const SimulateSummary& s);  // final time and state, event times
json SiJson(const SiUnits& si, const SoftSummary& s);      // as above, and the switch times
json SiJson(const SiUnits& si, const SimulationResult& r);  // its summary's, of either ground
json SiJson(const SiUnits& si, const CycleSummary& s);     // period, dwell, switch times, amplitudes
json SiJson(const SiUnits& si, const BasinSummary& s, const BasinOptions& o);  // windows, areas
json SiJson(const SiUnits& si, const TuneSummary& s);      // the tuned gains (firmware-ready)
json SiJson(const SiUnits& si, const Linearization& l, const PidConditions& c);  // thresholds, roots
json SiJson(const SiUnits& si, const SeparatrixSummary& s);  // alpha_dot_max, area
json SiJson(const SiUnits& si, const Branch& b);             // each point's period and dwell
// The swept values and folds in SI (a gain, h0 or eps; zeta, rho and nu have no unit: null), and
// the rows' thresholds as Kp.
json SiJson(const SiUnits& si, const SweepSummary& s, Parameter parameter, SweepQuantity quantity);
json SiJson(const SiUnits& si, const UnevenSummary& s);      // the holding torque
// the axes and the boundary in SI (gains as Kp, Kd, Ki; nu in N m; null for zeta, rho)
json SiJson(const SiUnits& si, const MapSummary& s, const MapOptions& o);
json SiJson(const SiUnits& si, const IdentifySummary& r);     // nu in N m, the estimates' SI values
// the controller's times and the bounds in milliseconds (sample_period_ms, delay_max_ms, ...)
json SiJson(const SiUnits& si, const DigitalSummary& s);

// The whole "si" block of a subcommand's document, as the CLI and the Python module print it: the
// units, gains and limits (SiJson of the model and controller), then the summary's own quantities.
template <typename... Summary>
json SiBlock(const SiUnits& si, const Model& m, const Controller& c, const Summary&... summary) {
  json j = SiJson(si, m, c);
  if constexpr (sizeof...(Summary) > 0) j.update(SiJson(si, summary...));
  return j;
}
// wip tune: the tuned gains, and under "start" the gains the tuning started from.
json TuneSiBlock(const SiUnits& si, const Model& m, const Controller& start, const TuneSummary& s);
// wip identify (at the fitted model): the estimates with units under "estimates".
json IdentifySiBlock(const SiUnits& si, const Model& fitted, const Controller& c,
                     const IdentifySummary& r);
// wip equilibria: the threshold k1* as Kp and, where given, the k1 folds as Kp (the eps folds
// are angles, rad).
json EquilibriaSiBlock(const SiUnits& si, const Model& m, const Controller& c, double k1_threshold,
                       const ThresholdFolds* folds);

// ---- elements ------------------------------------------------------------------------------
json ToJson(const std::complex<double>& z);  // {"re", "im"}
json ToJson(const Enclosure& e);             // [lo, hi]
json ToJson(const Gains& g);                 // {"k1", "k2", "k3", "h0"}
json ToJson(const State& s);                 // {"alpha", "alpha_dot", "beta", "beta_dot", "A"}
json ToJson(const Event& e);                 // {"tau", "kind", "mode_after", "state"}
// An equilibrium in full; "A", its integral state, only where `pid` (the controller has k3).
json ToJson(const Equilibrium& e, bool pid);
// The brief form a sweep row lists: alpha, type, energy, beta_ddot, tangent.
json BriefJson(const Equilibrium& e);
json ToJson(const BranchEquilibrium& e, bool pid);  // the equilibrium and "virtual"
json ToJson(const BlockedEquilibrium& e);
json ToJson(const InclusionCheck& c);
json ToJson(const Fold& f);                 // {"value", "alpha"}
json ToJson(const ThresholdFolds& folds);   // the k1 folds then the eps folds, each with "parameter"
json ToJson(const SeparatrixLoop& l);
json ToJson(const RestPoint& p);
json ToJson(const SweepRow& row, SweepQuantity quantity);  // "value" and the quantity's fields
json ToJson(const MapAxis& axis);           // {"param", "lo", "hi", "n"}
json ToJson(const CycleSummary::Range& r);  // [lo, hi]
json ToJson(const PaperVerdict& v);
json ToJson(const Derivation& d);

// ---- summaries -----------------------------------------------------------------------------
json ToJson(const SimulateSummary& s);  // final (mode 1), events, counters, termination
json ToJson(const SoftSummary& s);      // final with its mode, events, switches, counters
// CLI.md: estimates {name: {value, std}}, correlation, residual_rms, whiteness, iterations,
// termination, and converged, segments, seconds, warnings.
json ToJson(const IdentifySummary& r);
json ToJson(const EquilibriaSummary& s, bool pid);
json ToJson(const SeparatrixSummary& s);
json ToJson(const BasinSummary& s);
json ToJson(const SweepSummary& s, SweepQuantity quantity);  // rows and folds
json ToJson(const UnevenSummary& s);
json ToJson(const Linearization& l);   // equilibrium, polynomial, roots, wheel holding
json ToJson(const RouthResult& r);     // verdict, array, sign changes, exceptional cases
json ToJson(const PidConditions& c);   // s, closed-form conditions, k1_min, k3_max, the paper's
json ToJson(const MapSummary& s);
json ToJson(const TuneSummary& s);     // the optimum, its objective, the paper's, the status
json ToJson(const TuneEvaluation& e);  // one evaluation: index, phase, gains, objective, ...
json ToJson(const CycleSummary& s);    // the cycle, its amplitudes and the noise statistics
json ToJson(const Branch& b);          // curve, branch points, special points (continuation)
json ToJson(const ReportSummary& s);   // files, the PDF's status, key numbers
// The digital loop (digital.h): the controller's echo, the Jury test, a bound (T_max, D_max) and
// the continuous delay margin.
json ToJson(const DigitalController& c);
json ToJson(const JuryResult& r);
json ToJson(const StabilityBound& b);
json ToJson(const DelayMargin& m);
// The loop's margins (margins.h): a gain margin with its "direction", a phase margin, a peak
// (frequency null at infinity), the Nyquist count.
json ToJson(const GainMargin& g);
json ToJson(const PhaseMargin& p);
json ToJson(const Peak& p);
json ToJson(const NyquistCount& n);

// ---- documents: a subcommand's fields, less the Envelope and "si" ------------------------------
// What `wip CMD --json` holds beside the model echo: ToJson(summary) and the fields the command
// adds (the options it echoes, the thresholds it computes), for the CLI to print in its Envelope
// and the Python module to return (front/src/documents.cc). A command whose document is its
// summary alone (basin, continue) uses ToJson(summary).
json SimulateJson(const SimulateSummary& s, const SimulateOptions& o);  // "method", "equations"
json SimulateJson(const SoftSummary& s, const SoftOptions& o);          // "method"
json SimulateJson(const SimulationResult& r, const SimulationPlan& p);  // either of the above
json CycleJson(const CycleSummary& s, const CycleOptions& o);           // noise "amplitude"
// Off soft ground: "k1_threshold", its "folds" and the "range" searched.
json EquilibriaJson(const EquilibriaSummary& s, bool pid, double k1_threshold,
                    const ThresholdFolds& folds, const EquilibriaOptions& o);
// On soft ground (SoftEquilibria): each slip branch's equilibria with its "branch", the blocked
// wheel, the branch fixed point, "k1_threshold", no folds, and "certified": every root proved.
json SoftEquilibriaJson(const SoftEquilibriaSummary& s, bool pid, double k1_threshold);
json SeparatrixJson(const SeparatrixSummary& s);                         // "note"
json SweepJson(const SweepSummary& s, const SweepOptions& o);            // "param", "quantity"
// The linearisation, the Routh-Hurwitz test and the PID conditions, with "closed_form_applies".
json RhJson(const Linearization& l, const RouthResult& r, const PidConditions& c,
            bool closed_form_applies);
json MapJson(const MapSummary& s, const MapOptions& o);     // the axes "x", "y" and "metric"
// "objective_name", "seed" and, for the basin objective, "basin_caught_area".
json TuneJson(const TuneSummary& s, const TuneOptions& o);
// wip digital (CLI.md's third round): multipliers, spectral_radius, stable, jury,
// sample_period_max, delay_max, continuous_delay_margin, and the equilibrium, the plant, the
// states, the excluded multipliers and the characteristic polynomial.
json DigitalJson(const DigitalSummary& s);
// The whole document: the envelope, the model echo's "controller" and, with a robot file, "si".
json DigitalDocument(const ModelAndController& r, const DigitalSummary& s);
// `wip simulate --json`: the envelope, SimulateJson, and the model echo's "controller" (the
// plan's digital controller, ToJson above).
json SimulateDocument(const ModelAndController& r, const SimulationResult& result,
                      const SimulationPlan& plan);
// wip margins (CLI.md's third round): loop, open_loop_unstable_poles, gain_margins,
// phase_margins, delay_margin, sensitivity_peak, complementary_peak, nyquist, and the
// equilibrium, the plant, the transfer function, delay_margin_note and exact_delay_margin.
json MarginsJson(const LoopMargins& m);
// The whole document: the envelope (with "si" given a robot file) and the model echo's "controller".
json MarginsDocument(const ModelAndController& r, const LoopMargins& m);
// "fit" and "loss" as given (the names of the fitted parameters, the loss).
json IdentifyJson(const IdentifySummary& r, const std::string& fit, const std::string& loss);

// A list, element by element (declared last, so that it sees every overload above).
template <typename T>
json ToJson(const std::vector<T>& list) {
  json a = json::array();
  for (const T& x : list) a.push_back(ToJson(x));
  return a;
}

}  // namespace wip::front

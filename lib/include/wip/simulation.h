// One simulation on any ground (issue 26): the request names the method by name or as either
// ground's enum and carries both integrators' options; PlanSimulation chooses the integrator from
// the model's surface (Simulate off soft ground, SimulateSoft on it), takes that ground's default
// method, parses a method name against that ground's table and refuses an option that the ground
// (or the method) does not use; RunSimulation runs the plan and returns the one summary it made.
// The faces (the CLI, the Python module) bind their options into a request and print the result:
// the choice of integrator, method and defaults is made here, once.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "wip/control.h"
#include "wip/digital_controller.h"
#include "wip/model.h"
#include "wip/simulate.h"
#include "wip/soft_simulate.h"

namespace wip {

// An option of soft ground given off it is refused, not ignored: "FIELD is given but surface NAME
// does not use it: allowed only with surface soft" (field_mention.h's invalid_choice, naming FIELD);
// simulate's options here, equilibria's branch (model_choice.h).
void RequireSoftGround(const Model& model, const std::string& field);

// The sampled loop's held command at each trajectory sample, called right after the sample is
// recorded (to the options' on_sample or into the summary's trajectory), in the same order: the
// command acting over the step the sample lies in (at a landing instant, the one before it lands).
using CommandSink = std::function<void(double command)>;

// The hybrid loop (digital_controller.h's semantics) on each ground: the plant integrated under
// the held command, the integrator stopped at every sampling instant t_k = k T and every landing
// instant t_k + D (SampledLaw::Next; never stepped across), the events inside an interval located
// as in the continuous run. The held command is a flow with k1 = k2 = k3 = 0 and h0 = u
// (unsaturated: u is saturated already). The state's A is the plant's integral of alpha (the
// continuous one); the law's A_k (A_{k+1} = A_k + T alpha_k) is the law's own. With T = 0 these are
// Simulate and SimulateSoft exactly. The digital controller is validated with the gains
// (DigitalController::ValidateWith). The fixed-step methods (rk4, fixed_step; naive-sign,
// moreau-jean) step `step` inside each interval, the last step before an instant shortened to end
// there.
SimulateSummary SimulateSampled(const Model& model, const Controller& controller,
                                const DigitalController& digital, const State& initial,
                                const SimulateOptions& options, const CommandSink& on_command);
SoftSummary SimulateSoftSampled(const Model& model, const Controller& controller,
                                const DigitalController& digital, const State& initial,
                                const SoftOptions& options, const CommandSink& on_command);

// The simulate options whose use depends on the request's ground and method.
struct SimulateChoice {
  std::string method;           // as given; empty: the ground's default (dopri5, filippov)
  std::optional<double> noise;  // the kicks' amplitude, where given (soft ground only)
  // The other options given, by field: delta (soft ground, method tanh), seed (soft ground with
  // noise > 0), hysteresis, zeno_switches, zeno_window (soft ground); equations, fixed_step,
  // caught_radius, target_alpha, stop_when_caught, threshold (off soft ground).
  std::vector<std::string> given;
};
// "Option X is used only on ground Y" (CLI.md): an option given where the model's ground (or the
// request's method) does not use it is refused, naming it, not ignored. The messages name the
// fields they mention (field_mention.h): each face spells its own.
void RequireSimulateOptionsUsed(const Model& model, const SimulateChoice& request);

// A method by name (either ground's: dopri5 ... or filippov ...), as either ground's enum, or none
// (the ground's default: dopri5 off soft ground, filippov on it). A name or enum of the other
// ground is refused as a name that ground's table lacks ("method = 'rk4' is unknown on soft
// ground: allowed filippov, naive-sign, tanh, moreau-jean").
using SimulationMethod = std::variant<std::monostate, std::string, Method, SoftMethod>;

struct SimulationRequest {
  SimulationMethod method;
  // The fields both integrators have: the run's whichever ground it is on (they replace `rigid`'s
  // and `soft`'s own, whose defaults differ; a copy there changed from its default is refused by
  // PlanSimulation, naming the field, rather than lost). The defaults are Simulate's, as the CLI
  // and Python give them on every ground.
  double tau_end = 20.0;
  double rtol = 1e-10, atol = 1e-12;  // dopri5, rk78, rosenbrock4; filippov, tanh
  double step = 1e-3;                 // the fixed step (rk4, naive-sign, moreau-jean), else the first
  double fall_angle = M_PI / 2;
  bool detect_fall = true;
  std::optional<long> max_steps;      // where not set, the integrator's own budget
  // Each ground's other options (its dt_out included), kept whole; `method` decides their method.
  SimulateOptions rigid;              // off soft ground
  SoftOptions soft;                   // on soft ground
  // Off soft ground: by name, over rigid.equations where not empty (kEquationsNames); a stopping
  // threshold NAME:VALUE[:DIR] (ParseThreshold) added to rigid.thresholds where not empty.
  std::string equations;
  std::string threshold;
  // On soft ground: where given and not 0, kicks of this amplitude (soft.kicks becomes Kicks with
  // `seed`, every Kicks::interval on alpha' and beta'); 0 runs without kicks.
  std::optional<double> noise;
  std::uint64_t seed = 0;
  // The ground-bound options given, by field (SimulateChoice::given), so that one given where it has
  // no effect is refused.
  std::vector<std::string> given;
  // Where set, each trajectory sample goes here with its mode (+1 off soft ground) as it is
  // produced, and none is kept in the summary (SimulateOptions::on_sample, SoftOptions::on_sample).
  std::function<void(const Sample&, int mode)> on_sample;
  // The controller's sampling (T = 0, the default: the continuous law); validated with the gains by
  // RunSimulation. Where T > 0 and on_command is set, each sample's held command goes there (after
  // on_sample's call for it), else into SimulationResult::commands.
  DigitalController digital;
  CommandSink on_command;
};

// The run a request makes on a model's ground: the integrator's options, whole and validated.
struct SimulationPlan {
  std::variant<SimulateOptions, SoftOptions> options;
  DigitalController digital;  // the request's, validated (its gains are validated on the run)
  CommandSink on_command;
  bool soft() const { return std::holds_alternative<SoftOptions>(options); }
  std::string_view method() const;  // its method's name
};

// Chooses and validates the run of `request` on `model`'s ground (wip::invalid_argument naming the
// field): first the options the ground does not use (RequireSimulateOptionsUsed), then the method
// against the ground's table, the equations and threshold (off soft ground), then the options'
// domains (SimulateOptions::Validate, SoftOptions::Validate) and the digital controller's
// (DigitalController::Validate). Nothing is integrated.
SimulationPlan PlanSimulation(const Model& model, const SimulationRequest& request);

// The summary of one run: Simulate's off soft ground, SimulateSoft's on it.
struct SimulationResult {
  std::variant<SimulateSummary, SoftSummary> summary;
  // Under the sampled loop (T > 0) without an on_command sink: the held command at each of the
  // summary's trajectory samples, in order; empty otherwise.
  std::vector<double> commands;
  bool soft() const { return std::holds_alternative<SoftSummary>(summary); }
};

// Runs the plan from `initial` (validated) with the integrator it chose (under the plan's sampled
// loop where T > 0: SimulateSampled, SimulateSoftSampled); a plan made for another ground is
// refused (invalid_argument "surface"), a digital controller that the gains cannot run
// (ValidateWith) too.
SimulationResult RunSimulation(const Model& model, const Controller& controller,
                               const State& initial, const SimulationPlan& plan);
// PlanSimulation, then RunSimulation.
SimulationResult RunSimulation(const Model& model, const Controller& controller,
                               const State& initial, const SimulationRequest& request);

}  // namespace wip

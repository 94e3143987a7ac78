// One simulation on any ground (simulation.h): the options used by the request's ground, the
// integrator and method chosen from the model's surface, the run.
#include "wip/simulation.h"

#include <algorithm>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "wip/enum_names.h"
#include "wip/error.h"
#include "wip/field_mention.h"

namespace wip {

namespace {

bool Given(const SimulateChoice& request, const std::string& field) {
  return std::find(request.given.begin(), request.given.end(), field) != request.given.end();
}

// The method's name as given (empty where none is): what RequireSimulateOptionsUsed judges.
std::string MethodName(const SimulationMethod& method) {
  if (const auto* name = std::get_if<std::string>(&method)) return *name;
  if (const auto* m = std::get_if<Method>(&method)) return std::string(ToString(*m));
  if (const auto* m = std::get_if<SoftMethod>(&method)) return std::string(ToString(*m));
  return "";
}

// The method of the ground whose enum is E: the one given as E, else the name given parsed against
// that ground's table (a name of the other ground's is refused there), else the ground's default.
template <typename E>
E ChosenMethod(const SimulationRequest& r, E (*parse)(std::string_view), E default_method) {
  if (const auto* m = std::get_if<E>(&r.method)) return *m;
  if (std::holds_alternative<std::monostate>(r.method)) return default_method;
  return parse(MethodName(r.method));
}

// The fields both grounds' options have, set once on the request. A ground's own copy changed from
// its default would be lost without a word: it is refused, naming where to set it instead.
template <typename Options>
void SetSharedFields(const SimulationRequest& r, const char* ground, Options* o) {
  const Options defaults;
  auto take = [&](auto member, const auto& shared, const char* name) {
    if (!(o->*member == defaults.*member)) {
      throw invalid_argument(name, fmt::format("{} is set on the request's {} options: set the "
                                               "request's own {}, which every ground uses", name,
                                               ground, name));
    }
    o->*member = shared;
  };
  take(&Options::tau_end, r.tau_end, "tau_end");
  take(&Options::rtol, r.rtol, "rtol");
  take(&Options::atol, r.atol, "atol");
  take(&Options::step, r.step, "step");
  take(&Options::fall_angle, r.fall_angle, "fall_angle");
  take(&Options::detect_fall, r.detect_fall, "detect_fall");
  if (r.max_steps) take(&Options::max_steps, *r.max_steps, "max_steps");
}

// Off soft ground: the method (dopri5 where none is given), the equations and threshold, the
// fields both grounds have.
SimulateOptions RigidOptions(const SimulationRequest& r) {
  SimulateOptions o = r.rigid;
  o.method = ChosenMethod<Method>(r, ParseMethod, SimulateOptions{}.method);
  if (!r.equations.empty()) o.equations = ValueIn(kEquationsNames, "equations", r.equations);
  if (!r.threshold.empty()) o.thresholds.push_back(ParseThreshold(r.threshold));
  SetSharedFields(r, "rigid", &o);
  if (r.on_sample) o.on_sample = [f = r.on_sample](const Sample& p) { f(p, 1); };
  return o;
}

// On soft ground: the method (filippov where none is given), the kicks, the fields both grounds
// have.
SoftOptions SoftGroundOptions(const SimulationRequest& r) {
  SoftOptions o = r.soft;
  o.method = ChosenMethod<SoftMethod>(r, ParseSoftMethod, SoftOptions{}.method);
  SetSharedFields(r, "soft", &o);
  if (r.noise && *r.noise != 0.0) {  // NaN and negative amplitudes reach Validate
    Kicks k;
    k.amplitude = *r.noise;
    k.seed = r.seed;
    o.kicks = k;
  }
  if (r.on_sample) o.on_sample = r.on_sample;
  return o;
}

// The continuous run (T = 0) integrates the continuous law: a delay, a derivative filter, a
// difference derivative or an anti-windup clamp, which it would not apply, is refused rather than
// ignored.
void RequireSampledWhereDelayed(const DigitalController& d) {
  if (!d.continuous()) return;
  const std::string sampled = FieldMention("sample_period") + " > 0";
  if (d.delay && *d.delay > 0.0) {
    throw invalid_choice("delay", fmt::format("delay = {:g} is given but {} runs the continuous "
                                              "law without delay: allowed only with {}", *d.delay,
                                              NumberMention("sample_period", "0"), sampled));
  }
  if (d.derivative_filter > 0.0) {
    throw invalid_choice("derivative_filter", fmt::format(
        "derivative_filter = {:g} is given but {} runs the continuous law without a filter: "
        "allowed only with {}", d.derivative_filter, NumberMention("sample_period", "0"), sampled));
  }
  if (d.delay_fraction && *d.delay_fraction > 0.0) {
    throw invalid_choice("delay_fraction", fmt::format(
        "delay_fraction = {:g} is given but {} runs the continuous law without delay: allowed "
        "only with {}", *d.delay_fraction, NumberMention("sample_period", "0"), sampled));
  }
  if (d.derivative == DerivativeSource::kDifference) {
    throw invalid_choice("derivative", fmt::format(
        "derivative = difference is given but {} runs the continuous law on the measured alpha': "
        "allowed only with {}", NumberMention("sample_period", "0"), sampled));
  }
  if (d.anti_windup == AntiWindup::kClamp) {
    throw invalid_choice("anti_windup", fmt::format(
        "anti_windup = clamp is given but {} runs the continuous law, whose integral is not "
        "clamped: allowed only with {}", NumberMention("sample_period", "0"), sampled));
  }
}

}  // namespace

// "FIELD is given but surface = NAME does not use it: allowed only with surface = soft".
void RequireSoftGround(const Model& model, const std::string& field) {
  if (model.is_soft()) return;
  throw invalid_choice(field, fmt::format("{} is given but {} does not use it: allowed only with {}",
                                          field, FieldMention("surface", {SurfaceName(model.surface())}),
                                          FieldMention("surface", {"soft"})));
}

void RequireSimulateOptionsUsed(const Model& model, const SimulateChoice& request) {
  const std::string soft_ground = FieldMention("surface", {"soft"});
  const bool soft = model.is_soft();
  if (Given(request, "delta") && !(soft && request.method == "tanh")) {
    throw invalid_choice("delta", "delta is given but has no effect here: allowed only with " +
                                      Together({FieldMention("surface", {"soft"}),
                                                FieldMention("method", {"tanh"})}));
  }
  if (Given(request, "seed") && !(soft && request.noise.value_or(0.0) != 0.0)) {
    throw invalid_choice("seed", fmt::format("seed is given but has no effect here: allowed only "
                                             "with {} and {} > 0", soft_ground, FieldMention("noise")));
  }
  if (soft) {
    for (const char* field : {"equations", "fixed_step", "caught_radius", "target_alpha",
                              "stop_when_caught", "threshold"}) {
      if (Given(request, field)) {
        throw invalid_choice(field, fmt::format("{} is given but has no effect on soft ground: "
                                                "allowed only off {}", field, soft_ground));
      }
    }
    return;
  }
  if (request.noise) RequireSoftGround(model, "noise");
  for (const char* field : {"hysteresis", "zeno_switches", "zeno_window"}) {
    if (Given(request, field)) RequireSoftGround(model, field);
  }
}

std::string_view SimulationPlan::method() const {
  if (const auto* o = std::get_if<SoftOptions>(&options)) return ToString(o->method);
  return ToString(std::get<SimulateOptions>(options).method);
}

SimulationPlan PlanSimulation(const Model& model, const SimulationRequest& request) {
  SimulateChoice choice{MethodName(request.method), request.noise, request.given};
  // A threshold given is given, whether or not its field is listed.
  if (!request.threshold.empty() && !Given(choice, "threshold")) choice.given.push_back("threshold");
  RequireSimulateOptionsUsed(model, choice);
  request.digital.Validate();
  RequireSampledWhereDelayed(request.digital);
  if (model.is_soft()) {
    SoftOptions o = SoftGroundOptions(request);
    o.Validate();
    return {std::move(o), request.digital, request.on_command};
  }
  SimulateOptions o = RigidOptions(request);
  o.Validate();
  return {std::move(o), request.digital, request.on_command};
}

SimulationResult RunSimulation(const Model& model, const Controller& controller,
                               const State& initial, const SimulationPlan& plan) {
  if (plan.soft() != model.is_soft()) {
    throw invalid_argument("surface", fmt::format("the plan is for {} ground but surface is {}: "
                                                  "allowed a plan made for this model "
                                                  "(PlanSimulation)", plan.soft() ? "soft" : "rigid",
                                                  SurfaceName(model.surface())));
  }
  if (plan.digital.continuous()) {
    plan.digital.ValidateWith(controller.gains);
    if (const auto* o = std::get_if<SoftOptions>(&plan.options)) {
      return {SimulateSoft(model, controller, initial, *o), {}};
    }
    return {Simulate(model, controller, initial, std::get<SimulateOptions>(plan.options)), {}};
  }
  // The sampled loop: each sample's held command to the plan's sink, else into the result.
  SimulationResult result;
  const CommandSink sink = plan.on_command ? plan.on_command
                                           : [&result](double u) { result.commands.push_back(u); };
  if (const auto* o = std::get_if<SoftOptions>(&plan.options)) {
    result.summary = SimulateSoftSampled(model, controller, plan.digital, initial, *o, sink);
  } else {
    result.summary = SimulateSampled(model, controller, plan.digital, initial,
                                     std::get<SimulateOptions>(plan.options), sink);
  }
  return result;
}

SimulationResult RunSimulation(const Model& model, const Controller& controller,
                               const State& initial, const SimulationRequest& request) {
  return RunSimulation(model, controller, initial, PlanSimulation(model, request));
}

}  // namespace wip

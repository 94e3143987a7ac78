// The model options resolved into a Model and a Controller (model_choice.h).
#include "wip/model_choice.h"

#include <cmath>
#include <tuple>
#include <utility>
#include <variant>

#include <fmt/format.h>

#include "wip/enum_names.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"
#include "wip/params.h"
#include "wip/robot_file.h"
#include "wip/simulation.h"

namespace wip {
namespace {

// The ground `choice` names, refusing the parameters of other grounds.
Surface SurfaceOf(const ModelChoice& o) {
  const SurfaceKind kind = ValueIn(kSurfaceKindNames, "surface", o.surface);
  auto refuse_unless = [&](bool given, const char* field, SurfaceKind needs) {
    if (!given || kind == needs) return;
    throw invalid_choice(field, fmt::format("{} is given but {} does not use it: allowed only with {}",
                                            field, FieldMention("surface", {ToString(kind)}),
                                            FieldMention("surface", {ToString(needs)})));
  };
  refuse_unless(o.eps.has_value(), "eps", SurfaceKind::kIncline);
  refuse_unless(o.nu.has_value(), "nu", SurfaceKind::kSoft);
  refuse_unless(!o.curve.empty(), "curve", SurfaceKind::kCurve);
  switch (kind) {
    case SurfaceKind::kFlat: return Flat{};
    case SurfaceKind::kIncline: return Incline{o.eps.value_or(0.0)};
    case SurfaceKind::kSoft: return Soft{o.nu.value_or(kDefaultNu)};
    case SurfaceKind::kCurve: break;
  }
  if (o.curve.empty()) {
    throw invalid_choice("curve", "curve is missing: " + FieldMention("surface", {"curve"}) + " needs " +
                                      FieldMention("curve", {"bumps:AMP,WAVENUMBER"}));
  }
  return ParseCurve(o.curve);
}

// The gains not given from the analysis' defaults on `surface`, the limits given over `controller`'s.
Controller WithGainsAndLimits(const ModelChoice& o, const Surface& surface, GainCase gain_case,
                              Controller controller) {
  const Gains g = DefaultGains(gain_case, surface);  // the library's policy (parameter.h)
  controller.gains = {o.k1.value_or(g.k1), o.k2.value_or(g.k2), o.k3.value_or(g.k3), o.h0};
  if (o.torque_limit) controller.torque_limit = o.torque_limit;
  if (o.wheel_speed_limit) controller.wheel_speed_limit = o.wheel_speed_limit;
  controller.Validate();
  return controller;
}

// A [controller] gain in SI turned into its dimensionless gain k = value / per_k, refused (naming
// the file, line and key, and the SI range) when k leaves [-kMaxGain, kMaxGain].
double GainFromSi(const RobotFile& file, const char* key, double value, int line, double per_k,
                  const char* gain, const char* unit) {
  const double k = value / per_k;
  if (!(std::fabs(k) <= limits::kMaxGain)) {
    throw invalid_argument("params", fmt::format("{}:{}: controller.{} = {:g} gives {} = {:g}: allowed "
                                                 "controller.{} in [{:g}, {:g}] {}", file.source, line,
                                                 key, value, gain, k, key, -limits::kMaxGain * per_k,
                                                 limits::kMaxGain * per_k, unit));
  }
  return k;
}

// A robot file sets zeta = m/M and rho = r/l: a zeta or rho given beside it is refused, not ignored.
void RefuseBesideRobotFile(const ModelChoice& o) {
  for (const auto& [given, field, mass] : {std::tuple{o.zeta.has_value(), "zeta", "pendulum_mass = zeta M"},
                                           std::tuple{o.rho.has_value(), "rho", "wheel_radius = rho l"}}) {
    if (given) {
      throw invalid_choice(field, fmt::format("{0} is given but {2} sets {0} from the robot file: "
                                              "allowed one of them (an identified {0}: set the "
                                              "file's {1})", field, mass, FieldMention("params")));
    }
  }
}

// The digital controller: what `o` gives, the robot file's (its times in tau, si.h) elsewhere; a
// delay or delay fraction given replaces the file's delay, whichever of the two it gives.
DigitalChoice DigitalOver(const DigitalChoice& o, const SiController& c, const SiUnits& si) {
  const auto tau = [&](const std::optional<double>& s) {
    return s ? std::optional<double>(si.Tau(*s)) : std::nullopt;
  };
  DigitalChoice d = o;
  if (!d.sample_period) d.sample_period = tau(c.sample_period_s);
  if (!d.delay && !d.delay_fraction) {
    d.delay = tau(c.delay_s);
    d.delay_fraction = c.delay_fraction;
  }
  if (!d.derivative_filter) d.derivative_filter = tau(c.derivative_filter_s);
  if (!d.derivative) d.derivative = c.derivative;
  if (!d.anti_windup) d.anti_windup = c.anti_windup;
  return d;
}

// The motor's torque acts on the wheel and, reacting, on the body (Q_alpha = -mu, Q_beta = +mu):
// the paper's torque terms are no such pair (ERRATA.md 0.1), so a motor needs a physical preset.
void RequireMotorModel(const RobotFile& file, Preset preset) {
  if (preset != Preset::kPaper) return;
  throw invalid_argument("motor", fmt::format("{}:{}: [motor] is given with model = 'paper', whose "
                                              "torque terms are no action-reaction pair: allowed "
                                              "model physical or physical-l with a motor",
                                              file.source, file.motor_line));
}

// The file's torque limit in the file's own units, against the motor's stall torque: a limit the
// motor never delivers (its most is at rest and full voltage) contradicts the [motor] beside it.
void RequireReachableTorqueLimit(const RobotFile& file) {
  const double stall = file.motor->StallTorque();
  if (!file.robot.torque_limit || *file.robot.torque_limit <= stall) return;
  throw invalid_argument("params", fmt::format("{}:{}: robot.torque_limit = {:g} N m exceeds the "
                                               "[motor]'s stall torque G kt V_s / R = {:g} N m: "
                                               "allowed robot.torque_limit in (0, {:g}] N m with "
                                               "this motor", file.source, file.motor_line,
                                               *file.robot.torque_limit, stall, stall));
}

}  // namespace

Preset PresetOf(const ModelChoice& o) {
  if (!o.model.empty()) return ParsePreset(o.model);
  return o.params_file.empty() ? Preset::kPaper : Preset::kPhysical;
}

DigitalChoice DigitalOverRobotFile(const DigitalChoice& given, const std::string& path) {
  const RobotFile file = LoadRobotFile(path);
  return DigitalOver(given, file.controller, SiUnits(file.robot, Preset::kPhysical));  // T alone
}

Controller ResolveController(const ModelChoice& choice, const Model& model, GainCase gain_case) {
  return WithGainsAndLimits(choice, model.surface(), gain_case, Controller{});
}

ModelAndController Resolve(const ModelChoice& choice, GainCase gain_case) {
  ModelChoice o = choice;
  const Preset preset = PresetOf(o);
  Controller controller;
  std::optional<SiUnits> si;
  DigitalChoice digital = o.digital;
  if (!o.params_file.empty()) {
    const RobotFile file = LoadRobotFile(o.params_file);
    const Params p = file.robot.ToParams();
    o.zeta = p.zeta();
    o.rho = p.rho();
    controller.torque_limit = file.robot.DimensionlessTorqueLimit(TorqueScaleOf(preset));
    controller.wheel_speed_limit = file.robot.DimensionlessWheelSpeedLimit();
    si.emplace(file.robot, preset);
    // The file's SI gains where the command line gives none: k1 = Kp/U, k2 = Kd/(U T), k3 = Ki T/U.
    const SiController& c = file.controller;
    if (c.kp && !o.k1) o.k1 = GainFromSi(file, "kp", *c.kp, c.kp_line, si->Kp(1.0), "k1", "N m/rad");
    if (c.kd && !o.k2) o.k2 = GainFromSi(file, "kd", *c.kd, c.kd_line, si->Kd(1.0), "k2", "N m s/rad");
    if (c.ki && !o.k3) o.k3 = GainFromSi(file, "ki", *c.ki, c.ki_line, si->Ki(1.0), "k3", "N m/(rad s)");
    digital = DigitalOver(o.digital, c, *si);
    if (file.motor) {
      RequireMotorModel(file, preset);
      RequireReachableTorqueLimit(file);
      controller.motor = MotorOf(*file.motor, si->torque_unit(), si->time_scale());
    }
  }
  const Params params(o.zeta.value_or(kDefaultZeta), o.rho.value_or(kDefaultRho));
  Surface surface = SurfaceOf(o);
  if (controller.motor && std::holds_alternative<Soft>(surface)) {
    throw invalid_argument("motor", fmt::format("motor: {}'s [motor] is given with surface = 'soft', "
                                                "whose stick mode does not carry it: allowed "
                                                "surface flat, incline or curve with a motor",
                                                choice.params_file));
  }
  controller = WithGainsAndLimits(o, surface, gain_case, controller);
  if (!choice.params_file.empty()) RefuseBesideRobotFile(choice);  // once the rest is judged
  return {Model(params, preset, std::move(surface)), controller, si, digital};
}

void RequireEquilibriaOptionsUsed(const Model& model, int branch) {
  if (branch < -1 || branch > 1) {
    throw invalid_argument("branch", fmt::format("branch = {} is out of range: allowed -1 or +1 (0 or "
                                                 "none: both)", branch));
  }
  if (branch != 0) RequireSoftGround(model, "branch");
}

}  // namespace wip

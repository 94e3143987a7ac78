// The report's section on a robot study's robot (study_results.h): its thresholds, the gains it
// runs (the study's [controller] or tuned), their linearisation, basin and (k2, k3) map, and its
// floor. Computation only, in the dimensionless model; the renderers convert with SiUnits.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "report_internal.h"
#include "wip/equilibria.h"
#include "wip/error.h"

namespace wip::report {

namespace {

// The gains of the study's [controller] (SI through SiUnits, or dimensionless; 0 where not named).
Gains ControllerGains(const StudyController& c, const SiUnits& si) {
  Gains g;
  g.k1 = c.kp ? si.K1(*c.kp) : c.k1.value_or(0.0);
  g.k2 = c.kd ? si.K2(*c.kd) : c.k2.value_or(0.0);
  g.k3 = c.ki ? si.K3(*c.ki) : c.k3.value_or(0.0);
  return g;
}

// The robot's own limits on a controller of the given gains (dimensionless, where set).
Controller RobotController(const PhysicalRobot& robot, Preset preset, const Gains& gains) {
  Controller c = Pd(gains.k1, gains.k2, gains.k3);
  c.torque_limit = robot.DimensionlessTorqueLimit(TorqueScaleOf(preset));
  c.wheel_speed_limit = robot.DimensionlessWheelSpeedLimit();
  return c;
}

// The logs of [identify], read and converted first (a bad log is the study's error, naming the key
// and the log's own line), then the fit at the study's controller.
void IdentifyRobot(const Study& study, const SiUnits& si, const Model& model, const Gains& gains,
                   RobotSection* s) {
  namespace fs = std::filesystem;
  const StudyIdentify& id = *study.identify;
  std::vector<RunLog> logs;
  for (const std::string& name : id.data) {
    const fs::path path = fs::path(name).is_absolute()
                              ? fs::path(name)
                              : fs::path(study.source).parent_path() / name;
    try {
      logs.push_back(ToDimensionless(ReadRunLog(path.string()), &si));
    } catch (const invalid_argument& e) {
      throw invalid_argument("study", fmt::format("{}: identify.data = \"{}\": {}",
                                                  study.Where("identify.data"), name, e.what()));
    }
    s->identify_logs.push_back(name);
  }
  IdentifyOptions o;
  o.fit = ParseFitList(id.fit);
  UseRobotUnits(si, &o);
  try {
    s->identified = Identify(model, Pd(gains.k1, gains.k2, gains.k3), logs, o);
  } catch (const invalid_argument& e) {
    throw invalid_argument("study", fmt::format("{}: identify.fit = \"{}\": {}",
                                                study.Where("identify.fit"), id.fit, e.what()));
  }
}

}  // namespace

RobotSection ComputeRobot(const Study& study, int threads) {
  RobotSection s;
  s.robot = *study.robot;
  s.preset = study.RobotPreset();
  const Params params = study.params();
  s.zeta = params.zeta();
  s.rho = params.rho();
  const SiUnits si(s.robot, s.preset);
  s.time_scale = si.time_scale();
  s.torque_unit = si.torque_unit();
  const Model m(params, s.preset);
  s.k1_threshold = K1Threshold(m);
  if (study.controller) {
    const StudyController& c = *study.controller;
    s.source = c.kp || c.kd || c.ki ? GainSource::kControllerSi : GainSource::kControllerDimensionless;
    s.gains = ControllerGains(c, si);
    if (study.identify) {
      const Model floor = study.nu_N_m ? Model(params, s.preset, Soft{si.Nu(*study.nu_N_m)}) : m;
      IdentifyRobot(study, si, floor, s.gains, &s);
    }
  } else {
    // The fastest decay within the study's box; k1 from the threshold up unless the study sets it.
    s.source = GainSource::kTuned;
    s.tune_k1 = study.key_lines.count("tuning.k1_range")
                    ? study.tuning_k1
                    : std::array<double, 2>{s.k1_threshold, kRobotTuneK1Span * s.k1_threshold};
    const TuneOptions o = StudyTuneOptions(study, TuneObjective::kDecay, s.tune_k1);
    s.tuned = Tune(m, Pd(s.tune_k1[0], study.tuning_k2[0], study.tuning_k3[0]), o);
    s.gains = s.tuned->gains;
    s.gains.h0 = 0.0;
  }
  s.si = si.ToSi(s.gains);
  const Controller c = RobotController(s.robot, s.preset, s.gains);
  s.linearization = Linearize(m, Pd(s.gains.k1, s.gains.k2, s.gains.k3));
  s.conditions = PidStabilityConditions(m, s.gains);
  s.stable = s.linearization.spectral_abscissa < 0.0;
  if (s.stable) {
    BasinOptions bo;  // the default window, |alpha| and |alpha'| <= 1.5 (render_latex.cc's axes)
    bo.alpha_points = bo.alpha_dot_points = kRobotBasinPoints;
    bo.threads = threads;
    s.basin = Basin(m, c, bo);
  } else {
    s.basin.message = "the gains do not stabilise the upright: no basin";
  }
  MapOptions mo;
  mo.x = {Parameter::kK2, 0.0, std::max(study.map_k2_max, 2.0 * s.gains.k2), study.map_points};
  mo.y = {Parameter::kK3, 0.0, std::max(study.map_k3_max, 2.0 * s.gains.k3), study.map_points};
  mo.threads = threads;
  s.map = StabilityMap(m, Pd(s.gains.k1, s.gains.k2, s.gains.k3), mo);
  if (study.nu_N_m) {
    RobotSoft f;
    f.nu_N_m = *study.nu_N_m;
    f.nu = si.Nu(f.nu_N_m);
    const Model ms(params, s.preset, Soft{f.nu});
    SoftOptions so;
    so.tau_end = study.soft_tau;
    so.dt_out = kSoftPidDt;
    so.max_steps = kSoftRunMaxSteps;
    f.run = SimulateSoft(ms, c, SoftPidStart(), so);
    // The cycle where the run has one: three stick exits (AnalyseCycle's first horizon is the run's).
    long exits = 0;
    bool stuck = false;
    for (const Event& e : f.run.events) {
      if (e.kind == EventKind::kStick) stuck = true;
      if (e.kind == EventKind::kSlip && stuck) ++exits;
    }
    if (exits >= 3 && f.run.termination == Termination::kReachedEnd) {
      CycleOptions co;
      co.soft.tau_end = study.soft_tau;
      co.soft.max_steps = kSoftRunMaxSteps;
      co.threads = threads;
      f.cycle = AnalyseCycle(ms, c, SoftPidStart(), co);
    } else {
      f.cycle.message = "no periodic stick-slip cycle within soft.tau";
    }
    s.soft = f;
  }
  return s;
}

}  // namespace wip::report

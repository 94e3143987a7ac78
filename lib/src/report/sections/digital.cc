// The report's section on the digital loop (issue 27, digital.h): the controller sampled every T,
// its command delayed by D and held. For the paper's PD and PID gains (or a robot study's own, in
// milliseconds): the longest sample period T_max with no delay (R = 0) and a one-period delay
// (R = 1) and how stability is lost there, the continuous loop's exact delay margin, the largest
// delay at the study's sample period, and the (T, D) stability map of the first gain set with its
// traced boundary. Computed, written to digital.csv, digital-map.csv and digital-map-boundary.csv,
// and typeset into digital.tex. These are this toolkit's results, not the paper's: no claim.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "report/sections.h"
#include "wip/basin.h"
#include "wip/digital.h"
#include "wip/limits.h"
#include "wip/si.h"
#include "wip/simulation.h"

namespace wip::report {

namespace {

// The map's grid: coarse, for the report's build time; the boundary is traced exactly.
constexpr int kDigitalMapPoints = 60;
// A robot study's caught area against T: a coarse grid of the robot section's window, at
// kCaughtPeriods periods i / kCaughtPeriods of kCaughtReach T_max (i = 1 ...), and T = 0.
constexpr int kCaughtPoints = 40;
constexpr int kCaughtPeriods = 8;
constexpr double kCaughtReach = 1.2;
// Its run: from alpha = kRunTilt rad at rest for kRunSeconds, kRunSamples trajectory samples a
// sample period.
constexpr double kRunTilt = 0.1;
constexpr double kRunSeconds = 2.0;
constexpr int kRunSamples = 5;

DigitalCase ComputeCase(const std::string& name, const Model& m, const Gains& g,
                        const std::optional<double>& sample_period) {
  DigitalCase c;
  c.name = name;
  c.gains = g;
  const LinearPlant plant = LinearisePlant(m, ControllerWith(g));
  DigitalController d;
  d.delay_fraction = 0.0;
  c.t_max_r0 = SamplePeriodMax(plant, g, d);
  d.delay_fraction = 1.0;
  c.t_max_r1 = SamplePeriodMax(plant, g, d);
  c.margin = ContinuousDelayMargin(plant, g, DigitalController{});
  if (sample_period) {
    DigitalController at;
    at.sample_period = *sample_period;
    c.loop = DiscretiseLoop(plant, g, at);
    c.d_max = DelayMax(plant, g, at);
  }
  return c;
}

// The robot's controller as its section runs it: its gains with its torque and wheel-speed limits.
Controller RobotLaw(const RobotSection& robot) {
  Controller c = Pd(robot.gains.k1, robot.gains.k2, robot.gains.k3);
  c.torque_limit = robot.robot.DimensionlessTorqueLimit(TorqueScaleOf(robot.preset));
  c.wheel_speed_limit = robot.robot.DimensionlessWheelSpeedLimit();
  return c;
}

// The caught area of the robot section's basin window (its default BasinOptions) on the coarse
// grid, classified under the sampled loop (R = 0) at T = 0 and up to kCaughtReach T_max.
void ComputeCaught(const RobotSection& robot, const Model& m, int threads, DigitalSection* s) {
  if (!robot.stable) return;
  const DigitalCase& c = s->cases.front();
  const double t_ref = c.t_max_r0.value ? *c.t_max_r0.value : s->sample_period.value_or(0.0);
  if (!(t_ref > 0.0)) return;
  const double t_top = std::min(kCaughtReach * t_ref, limits::kMaxSamplePeriod);
  BasinOptions bo;
  bo.alpha_points = bo.alpha_dot_points = kCaughtPoints;
  bo.threads = threads;
  bo.exact = false;
  s->caught_points = kCaughtPoints;
  const Controller law = RobotLaw(robot);
  for (int i = 0; i <= kCaughtPeriods; ++i) {
    bo.digital.sample_period = t_top * i / kCaughtPeriods;
    s->caught_periods.push_back(bo.digital.sample_period);
    s->caught_areas.push_back(Basin(m, law, bo).caught_area);
  }
}

// One run from kRunTilt at rest, continuous and sampled at the section's period, both recorded
// every T / kRunSamples; the rows the two runs share (a run that falls stops).
void ComputeRun(const RobotSection& robot, const Model& m, DigitalSection* s) {
  if (!s->sample_period) return;
  SimulationRequest q;
  q.tau_end = kRunSeconds / s->time_scale;
  q.rigid.dt_out = *s->sample_period / kRunSamples;
  const Controller law = RobotLaw(robot);
  const State start{kRunTilt, 0.0, 0.0, 0.0, 0.0};
  const SimulationResult continuous = RunSimulation(m, law, start, q);
  q.digital.sample_period = *s->sample_period;
  const SimulationResult sampled = RunSimulation(m, law, start, q);
  const auto& a = std::get<SimulateSummary>(continuous.summary).trajectory;
  const auto& b = std::get<SimulateSummary>(sampled.summary).trajectory;
  for (size_t i = 0; i < std::min({a.size(), b.size(), sampled.commands.size()}); ++i) {
    s->run_tau.push_back(b[i].tau);
    s->run_alpha.push_back(a[i].state.alpha);
    s->run_alpha_sampled.push_back(b[i].state.alpha);
    s->run_command.push_back(sampled.commands[i]);
  }
}

DigitalSection ComputeDigital(const StudyResults& r, int threads) {
  const Study& st = r.study;
  DigitalSection s;
  if (r.robot) {
    const RobotSection& robot = *r.robot;
    s.preset = robot.preset;
    s.time_scale = robot.time_scale;
    s.sample_period = (st.digital_sample_period_s ? *st.digital_sample_period_s
                                                   : kDefaultRobotSamplePeriodS) / s.time_scale;
    if (st.digital_sample_period) s.sample_period = st.digital_sample_period;
    const Model m(Params(robot.zeta, robot.rho), robot.preset);
    s.cases.push_back(ComputeCase("robot", m, robot.gains, s.sample_period));
  } else {
    s.preset = st.presets.front();
    s.sample_period = st.digital_sample_period;
    const Params params = st.params();
    const Model m(params, s.preset);
    const double scale = GainScale(s.preset, params.rho());
    s.cases.push_back(ComputeCase("PD", m, {scale * st.k1, scale * st.k2, 0.0, 0.0}, s.sample_period));
    const auto& pg = st.pid_gains;
    s.cases.push_back(ComputeCase("PID", m, {scale * pg[0], scale * pg[1], scale * pg[2], 0.0},
                                  s.sample_period));
  }
  // The (T, D) map of the first case: T to 1.5 T_max(R = 0) (or 1.5 the section's period), D to
  // 1.5 times the largest of the delay margin and T_max(R = 1).
  const DigitalCase& first = s.cases.front();
  double t_ref = first.t_max_r0.value.value_or(0.0), d_ref = first.t_max_r1.value.value_or(0.0);
  if (s.sample_period) t_ref = std::max(t_ref, *s.sample_period);
  if (first.margin.value) d_ref = std::max(d_ref, *first.margin.value);
  s.map_t_hi = 1.5 * (t_ref > 0.0 ? t_ref : 1.0);
  s.map_d_hi = 1.5 * (d_ref > 0.0 ? d_ref : s.map_t_hi / 1.5);
  MapOptions mo;
  mo.x = {Parameter::kSamplePeriod, 0.0, s.map_t_hi, kDigitalMapPoints};
  mo.y = {Parameter::kDelay, 0.0, s.map_d_hi, kDigitalMapPoints};
  mo.metric = MapMetric::kSpectralRadius;
  mo.threads = threads;
  const Model m = r.robot ? Model(Params(r.robot->zeta, r.robot->rho), s.preset)
                          : Model(st.params(), s.preset);
  s.map = StabilityMap(m, ControllerWith(first.gains), mo);
  std::sort(s.map.boundary.begin(), s.map.boundary.end());
  if (r.robot) {
    ComputeCaught(*r.robot, m, threads, &s);
    ComputeRun(*r.robot, m, &s);
  }
  return s;
}

void Compute(StudyResults* r, int threads) { r->digital = ComputeDigital(*r, threads); }

// How stability is lost at a bound: "+1", "-1", "complex" (the pair's frequency), or "none".
std::string LossText(const StabilityBound& b) {
  if (!b.value) return "none";
  if (b.crossing == StabilityLoss::kComplex) return fmt::format("complex at frequency {:.6g}", b.frequency);
  return std::string(ToString(b.crossing));
}

// A time in the section's unit: ms for a robot, tau for the paper.
double InUnit(const DigitalSection& s, double tau) {
  return s.time_scale > 0.0 ? 1e3 * s.time_scale * tau : tau;
}
std::string UnitName(const DigitalSection& s) { return s.time_scale > 0.0 ? "ms" : "tau"; }
std::optional<double> Value(const DigitalSection& s, const std::optional<double>& tau) {
  return tau ? std::optional<double>(InUnit(s, *tau)) : std::nullopt;
}

// A robot study's digital-caught.csv (the caught area against T, ms) and digital-trajectory.csv
// (the run continuous and sampled, with the held command in N m).
void WriteRobotTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const DigitalSection& s = *r.digital;
  const SiUnits si(r.robot->robot, r.robot->preset);
  if (!s.caught_periods.empty()) {
    CsvTable t({"T_ms", "caught_area_rad2_per_s"},
               {Provenance(st, fmt::format("caught area of the robot's basin, {0} x {0} grid of its "
                                           "window, under the sampled loop (R = 0); T = 0: continuous",
                                           s.caught_points))});
    for (size_t i = 0; i < s.caught_periods.size(); ++i) {
      t.AddRow({InUnit(s, s.caught_periods[i]), si.RatePerSecond(s.caught_areas[i])});
    }
    out->push_back({"digital-caught.csv", t});
  }
  if (!s.run_tau.empty()) {
    CsvTable t({"t_s", "alpha_continuous_rad", "alpha_sampled_rad", "command_N_m"},
               {Provenance(st, fmt::format("the robot's run from alpha = {} rad at rest, continuous "
                                           "and sampled every {} ms (the held command)",
                                           FormatNumber(kRunTilt),
                                           FormatNumber(InUnit(s, *s.sample_period))))});
    for (size_t i = 0; i < s.run_tau.size(); ++i) {
      t.AddRow({si.Seconds(s.run_tau[i]), s.run_alpha[i], s.run_alpha_sampled[i],
                si.Torque(s.run_command[i])});
    }
    out->push_back({"digital-trajectory.csv", t});
  }
}

// digital.csv (a row a case and quantity), digital-map.csv and digital-map-boundary.csv.
void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const DigitalSection& s = *r.digital;
  const std::string unit = UnitName(s);
  CsvTable t({"case", "quantity", "value", "unit", "crossing"},
             {Provenance(st, fmt::format("digital loop, preset {}, flat ground: T_max (R = 0, 1), "
                                         "continuous delay margin, D_max at the sample period",
                                         ToString(s.preset)))});
  const auto cell = [](const std::optional<double>& v) {
    return v ? FormatNumber(*v) : std::string(kNone);
  };
  for (const DigitalCase& c : s.cases) {
    t.AddTextRow({c.name, "t_max_r0", cell(Value(s, c.t_max_r0.value)), unit, LossText(c.t_max_r0)});
    t.AddTextRow({c.name, "t_max_r1", cell(Value(s, c.t_max_r1.value)), unit, LossText(c.t_max_r1)});
    t.AddTextRow({c.name, "continuous_delay_margin", cell(Value(s, c.margin.value)), unit,
                  c.margin.value ? fmt::format("at frequency {:.6g}", c.margin.frequency) : kNone});
    if (c.loop) {
      t.AddTextRow({c.name, "sample_period", cell(Value(s, s.sample_period)), unit, ""});
      t.AddTextRow({c.name, "spectral_radius", FormatNumber(c.loop->spectral_radius), "1",
                    c.loop->radius_excess < 0.0 ? "stable" : "unstable"});
      t.AddTextRow({c.name, "d_max", cell(Value(s, c.d_max->value)), unit, LossText(*c.d_max)});
    }
  }
  out->push_back({"digital.csv", t});
  const MapSummary& ms = s.map;
  CsvTable map({"T", "D", "spectral_radius", "stable"},
               {Provenance(st, fmt::format("(T, D) stability map of the {} loop, {} x {}, in {}",
                                           s.cases.front().name, ms.xs.size(), ms.ys.size(),
                                           unit))});
  for (size_t iy = 0; iy < ms.ys.size(); ++iy) {
    for (size_t ix = 0; ix < ms.xs.size(); ++ix) {
      const size_t i = iy * ms.xs.size() + ix;
      const double radius = ms.spectral_radius[i];
      map.AddRow({InUnit(s, ms.xs[ix]), InUnit(s, ms.ys[iy]),
                  std::isfinite(radius) ? std::min(radius, 2.0) : 2.0,
                  static_cast<double>(ms.schur[i])});
    }
  }
  out->push_back({"digital-map.csv", map});
  CsvTable b({"T", "D"}, {Provenance(st, "traced boundary of the digital loop (spectral radius 1; "
                                         "at T = 0 the continuous delay margin)")});
  for (const auto& q : ms.boundary) b.AddRow({InUnit(s, q[0]), InUnit(s, q[1])});
  out->push_back({"digital-map-boundary.csv", b});
  if (r.robot) WriteRobotTables(r, out);
}

std::string Bound(const DigitalSection& s, const StabilityBound& b) {
  if (!b.value) return "none";
  const std::string v = N(InUnit(s, *b.value), 10);
  if (b.crossing == StabilityLoss::kComplex) {
    return ReportTemplate("digital", "complex", {{"value", v}, {"frequency", N(b.frequency, 6)}});
  }
  return ReportTemplate("digital", "real", {{"value", v}, {"crossing", std::string(ToString(b.crossing))}});
}

// A robot study's two figures: the caught area against T, and the run continuous and sampled.
std::string RobotLatex(const StudyResults& r) {
  const DigitalSection& s = *r.digital;
  const SiUnits si(r.robot->robot, r.robot->preset);
  std::string text;
  if (!s.caught_periods.empty()) {
    const DigitalCase& c = s.cases.front();
    const double area_hi = 1.1 * si.RatePerSecond(*std::max_element(s.caught_areas.begin(),
                                                                      s.caught_areas.end()));
    const BasinOptions window;  // the robot section's
    text += ReportTemplate(
        "digital", "caught",
        {{"points", fmt::format("{}", s.caught_points)},
         {"periods", fmt::format("{}", s.caught_periods.size() - 1)},
         {"t_hi", G(InUnit(s, s.caught_periods.back()))},
         {"area_hi", G(area_hi > 0.0 ? area_hi : 1.0)},
         {"alpha_hi", G(window.alpha_hi)},
         {"rate_hi", G(si.RatePerSecond(window.alpha_dot_hi))},
         {"t_max", c.t_max_r0.value ? ReportTemplate("digital", "caught_t_max",
                                                     {{"value", G(InUnit(s, *c.t_max_r0.value))},
                                                      {"area_hi", G(area_hi)}})
                                    : ""},
         {"area_0", N(si.RatePerSecond(s.caught_areas.front()), 6)},
         {"area_top", N(si.RatePerSecond(s.caught_areas.back()), 6)}});
  }
  if (!s.run_tau.empty()) {
    text += ReportTemplate("digital", "run",
                           {{"period", M(InUnit(s, *s.sample_period), 6)},
                            {"tilt", G(kRunTilt)},
                            {"seconds", G(si.Seconds(s.run_tau.back()))}});
  }
  return text;
}

std::string Latex(const StudyResults& r) {
  const DigitalSection& s = *r.digital;
  std::string rows;
  for (const DigitalCase& c : s.cases) {
    rows += ReportTemplate(
        "digital", "row",
        {{"case", c.name}, {"k1", N(c.gains.k1, 6)}, {"k2", N(c.gains.k2, 6)},
         {"k3", N(c.gains.k3, 6)}, {"t_max_r0", Bound(s, c.t_max_r0)},
         {"t_max_r1", Bound(s, c.t_max_r1)},
         {"margin", c.margin.value ? N(InUnit(s, *c.margin.value), 10) : std::string("none")}});
  }
  std::string at_period;
  for (const DigitalCase& c : s.cases) {
    if (!c.loop) continue;
    at_period += ReportTemplate(
        "digital", "at_period",
        {{"case", c.name}, {"radius", N(c.loop->spectral_radius, 10)},
         {"verdict", std::string(StabilityLabel(c.loop->radius_excess < 0.0))},
         {"d_max", Bound(s, *c.d_max)}});
  }
  const bool robot = s.time_scale > 0.0;
  return ReportTemplate(
      "digital", "section",
      {{"unit", robot ? ReportTemplate("digital", "unit_ms", {{"time_scale", M(s.time_scale, 6)}})
                      : ReportTemplate("digital", "unit_tau")},
       {"unit_label", robot ? "ms" : "units of $\\tau$"},
       {"rows", rows},
       {"sample_period", s.sample_period
                             ? ReportTemplate("digital", "sample_period",
                                              {{"value", M(InUnit(s, *s.sample_period), 6)},
                                               {"unit", robot ? "\\,ms" : ""},
                                               {"cases", at_period}})
                             : ""},
       {"first", s.cases.front().name},
       {"t_hi", G(InUnit(s, s.map_t_hi))},
       {"d_hi", G(InUnit(s, s.map_d_hi))},
       {"points", fmt::format("{}", kDigitalMapPoints)},
       {"boundary_points", fmt::format("{}", s.map.boundary.size())},
       {"stable_fraction", N(s.map.stable_fraction, 4)},
       {"robot", r.robot ? RobotLatex(r) : ""}});
}

// T_max of each case with R = 0 and R = 1 and the continuous delay margin (tau), where bounded.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* out) {
  for (const DigitalCase& c : r.digital->cases) {
    std::string name = c.name;
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (c.t_max_r0.value) out->push_back({"digital_" + name + "_t_max_r0", *c.t_max_r0.value});
    if (c.t_max_r1.value) out->push_back({"digital_" + name + "_t_max_r1", *c.t_max_r1.value});
    if (c.margin.value) out->push_back({"digital_" + name + "_delay_margin", *c.margin.value});
  }
  out->push_back({"digital_map_stable_fraction", r.digital->map.stable_fraction});
}

bool Included(const Study&) { return true; }

}  // namespace

const Section kDigitalSection = {"digital", Included, Compute, WriteTables, Latex, AddKeyNumbers};

}  // namespace wip::report

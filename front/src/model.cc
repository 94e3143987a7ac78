// The model echo, the envelope of every document, the SI of the model (its units, gains and
// limits) and the elements every result shares: numbers, gains, states, events.
#include "wip/front/json.h"
#include "wip/version.h"

#include <cstdio>

namespace wip::front {

void PrintJson(const json& j) { std::printf("%s\n", j.dump(2).c_str()); }

// The model echo (CLI.md "model"): what the run was computed for.
json ModelJson(const Model& m, const Controller& c) {
  json j = ToJson(m);
  j["gains"] = ToJson(c.gains);
  const json limits = ToJson(c);
  for (const char* key : {"torque_limit", "wheel_speed_limit"}) j[key] = limits[key];
  if (c.motor) j["motor"] = MotorJson(*c.motor);  // only with a motor: the ideal echo unchanged
  return j;
}

// The motor (motor.h): the dimensionless c_m, h_s, and the robot file's six keys where it came
// from one.
json MotorJson(const Motor& m) {
  json j = {{"c_m", m.damping}, {"h_s", m.stall_torque}, {"back_emf_compensation", m.compensated}};
  if (m.si) j.update(SiMotorJson(*m.si));
  return j;
}

json SiMotorJson(const SiMotor& m) {
  return {{"torque_constant_N_m_per_A", m.torque_constant},
          {"resistance_ohm", m.resistance},
          {"back_emf_V_s_per_rad", m.back_emf},
          {"gear_ratio", m.gear_ratio},
          {"supply_voltage_V", m.supply_voltage},
          {"back_emf_compensation", m.compensation},
          {"stall_torque_N_m", m.StallTorque()},
          {"no_load_speed_rad_per_s", m.NoLoadSpeed()},
          {"damping_N_m_s_per_rad", m.Damping()}};
}

// The model: its preset and parameters, the equations' coefficients, the sign convention, the curve.
json ToJson(const Model& m) {
  const Coefficients& k = m.coefficients();
  json j = {
      {"preset", ToString(m.preset())}, {"zeta", m.zeta()}, {"rho", m.rho()},
      {"surface", SurfaceName(m.surface())}, {"eps", m.eps()}, {"nu", m.nu()}, {"sigma", k.sigma},
      {"gamma", k.gamma}, {"c_a", k.c_a}, {"c_b", k.c_b}, {"p", k.p}, {"q", k.q},
      {"convention", SignConvention(m.preset())},
  };
  if (const Curve* curve = m.curve()) j["curve"] = curve->description;
  return j;
}

// The controller: the gains, and the torque and wheel-speed limits (null where there is none).
json ToJson(const Controller& c) {
  json j = ToJson(c.gains);
  j["torque_limit"] = c.torque_limit ? json(*c.torque_limit) : json(nullptr);
  j["wheel_speed_limit"] = c.wheel_speed_limit ? json(*c.wheel_speed_limit) : json(nullptr);
  return j;
}

// {"wip_version", "model"}: the head of every model-based document.
json Envelope(const Model& m, const Controller& c) {
  return {{"wip_version", LibraryVersion()}, {"model", ModelJson(m, c)}};
}

// The head of a document and the summary's fields beside it.
json Envelope(const Model& m, const Controller& c, const json& fields) {
  json j = Envelope(m, c);
  j.update(fields);
  return j;
}

// The head of a document, the summary's fields and, with a robot file, their units.
json Envelope(const ModelAndController& r, const json& fields) {
  json j = Envelope(r.model, r.controller, fields);
  if (r.si) j["si"] = SiJson(*r.si, r.model, r.controller);
  return j;
}

json SiGainsJson(const SiUnits& si, const Gains& g) {
  return {{"kp_N_m_per_rad", si.Kp(g.k1)}, {"kd_N_m_s_per_rad", si.Kd(g.k2)},
          {"ki_N_m_per_rad_s", si.Ki(g.k3)}, {"h0_N_m", si.Torque(g.h0)}};
}

json SecondsJson(const SiUnits& si, const json& tau) {
  if (tau.is_number()) return si.Seconds(tau.get<double>());
  if (!tau.is_array()) return tau;
  json a = json::array();
  for (const json& t : tau) a.push_back(SecondsJson(si, t));
  return a;
}

json SiJson(const SiUnits& si, const Model& m, const Controller& c) {
  const PhysicalRobot& robot = si.robot();
  json j = {{"physical", si.physical()},
            {"preset", ToString(si.preset())},
            {"torque_scale", TorqueScaleOf(si.preset()) == TorqueScale::kWheelRadius ? "2 M r g"
                                                                                     : "2 M l g"},
            {"time_scale_s", si.time_scale()},
            {"torque_unit_N_m", si.torque_unit()},
            {"robot", {{"pendulum_mass_kg", robot.pendulum_mass}, {"wheel_mass_kg", robot.wheel_mass},
                       {"wheel_radius_m", robot.wheel_radius},
                       {"pendulum_length_m", robot.pendulum_length},
                       {"gravity_m_per_s2", robot.gravity}}}};
  j.update(SiGainsJson(si, c.gains));
  j["torque_limit_N_m"] = c.torque_limit ? json(si.Torque(*c.torque_limit)) : json(nullptr);
  j["wheel_speed_limit_rad_per_s"] =
      c.wheel_speed_limit ? json(si.RatePerSecond(*c.wheel_speed_limit)) : json(nullptr);
  j["wheel_speed_limit_m_per_s"] =
      c.wheel_speed_limit ? json(si.GroundSpeed(*c.wheel_speed_limit)) : json(nullptr);
  if (std::holds_alternative<Soft>(m.surface())) j["nu_N_m"] = si.RollingResistance(m.nu());
  if (c.motor && c.motor->si) j["motor"] = SiMotorJson(*c.motor->si);
  return j;
}

json SiJson(const SiUnits& si, const State& s) {
  return {{"alpha_rad", s.alpha}, {"alpha_dot_rad_per_s", si.RatePerSecond(s.alpha_dot)},
          {"beta_rad", s.beta}, {"beta_dot_rad_per_s", si.RatePerSecond(s.beta_dot)},
          {"ground_speed_m_per_s", si.GroundSpeed(s.beta_dot)},
          {"distance_m", si.robot().wheel_radius * s.beta}, {"A_rad_s", si.Seconds(s.A)}};
}

// ---- elements ------------------------------------------------------------------------------

// An eigenvalue or root: {"re", "im"}.
json ToJson(const std::complex<double>& z) { return {{"re", z.real()}, {"im", z.imag()}}; }

// A proved enclosure (certify.h): [lo, hi].
json ToJson(const Enclosure& e) { return json::array({e.lo, e.hi}); }

// The gains of h = k1 alpha + k2 alpha' + k3 A + h0.
json ToJson(const Gains& g) { return {{"k1", g.k1}, {"k2", g.k2}, {"k3", g.k3}, {"h0", g.h0}}; }

// A state (alpha, alpha', beta, beta', A) by its names.
json ToJson(const State& s) {
  return {{"alpha", s.alpha}, {"alpha_dot", s.alpha_dot}, {"beta", s.beta},
          {"beta_dot", s.beta_dot}, {"A", s.A}};
}

// An event of a run: when, what, the mode after it and the state there.
json ToJson(const Event& e) {
  return {{"tau", e.tau}, {"kind", ToString(e.kind)}, {"mode_after", e.mode_after},
          {"state", ToJson(e.state)}};
}

}  // namespace wip::front

// The JSON of an identification (wip identify) and its SI.
#include "wip/front/json.h"

#include <cmath>
#include <optional>
#include <string>

namespace wip::front {

json ToJson(const IdentifySummary& r) {
  json estimates = json::object(), order = json::array();
  for (const Estimate& e : r.estimates) {
    estimates[e.name] = {{"value", e.value}, {"std", e.std ? json(*e.std) : json(nullptr)}};
    order.push_back(e.name);
  }
  json rms = json::object();
  const auto or_null = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  for (const SignalRms& s : r.residual_rms) rms[s.signal] = or_null(s.rms);
  const bool tested = r.whiteness.p_value.has_value();  // no test of residuals that are not finite
  return {{"estimates", estimates},
          {"correlation", r.correlation},
          {"correlation_names", order},  // the rows' and columns' estimates (JSON objects are unordered)
          {"residual_rms", rms},
          {"whiteness", {{"passed", tested ? json(r.whiteness.passed) : json(nullptr)},
                         {"statistic", or_null(r.whiteness.statistic)},
                         {"p_value", or_null(r.whiteness.p_value)}, {"lags", r.whiteness.lags},
                         {"worst", r.whiteness.worst}}},
          {"iterations", r.iterations},
          {"termination", ToString(r.termination)},
          {"converged", r.converged()},
          {"segments", r.segments},
          {"seconds", r.seconds},
          {"warnings", r.warnings}};
}

// Each estimate with a unit, in SI: {value, std} under the unit's name (si.h); zeta and rho also
// as the pendulum mass m = zeta M and the wheel radius r = rho l they imply for the file's wheel
// mass M and length l, the values a robot file would need to hold the identified model (M stays:
// it sets the torque unit U = 2 M r g, so that motor_gain is the motor's factor on that unit; rho
// is fitted with a robot file only under physical-l, whose unit 2 M l g does not hold r).
json SiJson(const SiUnits& si, const IdentifySummary& r) {
  json j = json::object();
  const auto put = [&j](const std::string& name, double value, const std::optional<double>& std) {
    j[name] = {{"value", value}, {"std", std ? json(*std) : json(nullptr)}};
  };
  const auto scaled = [](const std::optional<double>& std, double scale) {
    return std ? std::optional<double>(std::fabs(scale) * *std) : std::nullopt;
  };
  const double T = si.time_scale();
  const double M = si.robot().wheel_mass, l = si.robot().pendulum_length;
  // nu is in units of M g r: of the fitted r = rho l where rho is fitted (physical-l only, whose
  // torque unit 2 M l g does not hold r), else of the file's.
  double nu_unit = si.RollingResistance(1.0);
  for (const Estimate& e : r.estimates) {
    if (e.name == "rho") nu_unit = M * si.robot().gravity * e.value * l;
  }
  for (const Estimate& e : r.estimates) {
    const std::string& n = e.name;
    if (n == "zeta") put("pendulum_mass_kg", e.value * M, scaled(e.std, M));
    if (n == "rho") put("wheel_radius_m", e.value * l, scaled(e.std, l));
    if (n == "nu") put("nu_N_m", nu_unit * e.value, scaled(e.std, nu_unit));
    if (n == "k1") put("kp_N_m_per_rad", si.Kp(e.value), scaled(e.std, si.Kp(1.0)));
    if (n == "k2") put("kd_N_m_s_per_rad", si.Kd(e.value), scaled(e.std, si.Kd(1.0)));
    if (n == "k3") put("ki_N_m_per_rad_s", si.Ki(e.value), scaled(e.std, si.Ki(1.0)));
    if (n == "h0") put("h0_N_m", si.Torque(e.value), scaled(e.std, si.Torque(1.0)));
    if (n.rfind("alpha_dot0", 0) == 0) put("alpha_dot0_rad_per_s" + n.substr(10), e.value / T, scaled(e.std, 1.0 / T));
    if (n.rfind("beta_dot0", 0) == 0) put("beta_dot0_rad_per_s" + n.substr(9), e.value / T, scaled(e.std, 1.0 / T));
    if (n.rfind("A0", 0) == 0) put("integral0_rad_s" + n.substr(2), e.value * T, scaled(e.std, T));
  }
  return j;
}

json IdentifySiBlock(const SiUnits& si, const Model& fitted, const Controller& c,
                     const IdentifySummary& r) {
  json j = SiJson(si, fitted, c);
  j["estimates"] = SiJson(si, r);
  return j;
}

}  // namespace wip::front

// The DC motor between the firmware's command and the wheel (issue 27 item 2). The motor delivers
//   mu = G kt (V - G ke omega) / R,   omega = beta_dot - alpha_dot (the wheel relative to the body),
// and the firmware turns its commanded torque mu_c into the voltage V = R mu_c / (G kt) (+ G ke
// omega where it compensates the back-EMF), clamped to the supply, |V| <= V_s. Dimensionless
// (h = mu / U, tau = t / T_s with U, T_s of si.h; ' = d/dtau):
//   h = h_V - c_m (beta' - alpha'),   h_V = clamp(h_c + comp c_m (beta' - alpha'), +-h_s),
//   c_m = G^2 kt ke / (R U T_s) >= 0 (the back-EMF: a damping of the relative speed),
//   h_s = G kt V_s / (R U)          (the stall torque: the torque at omega = 0 at full voltage).
// The torque-speed line: at full voltage h = h_s - c_m omega', zero at the no-load speed
// omega'_0 = h_s / c_m (omega_0 = V_s / (G ke) in rad/s). The torque enters the equations as the
// ideal torque does, the generalised forces Q_alpha = -mu, Q_beta = +mu (ERRATA row 19), and `wip
// derive` proves them (symbolic/motor.cc). Its power mu omega = U (h_V omega - c_m omega^2): the
// back-EMF dissipates c_m omega^2 >= 0.
#pragma once

#include <optional>
#include <string_view>

namespace wip {

// The motor in SI, a robot file's [motor] (CLI.md's last section). Validate() throws
// wip::invalid_argument naming the key and its range.
struct SiMotor {
  double torque_constant = 0.0;  // kt, N m/A, positive and finite
  double resistance = 0.0;       // R, ohm, positive and finite
  double back_emf = 0.0;         // ke, V s/rad, positive and finite
  double gear_ratio = 1.0;       // G, wheel turns per motor turn^-1, [kMinGearRatio, kMaxGearRatio]
  double supply_voltage = 0.0;   // V_s, V, positive and finite
  bool compensation = false;     // the firmware adds G ke omega to the voltage
  void Validate() const;
  double StallTorque() const { return gear_ratio * torque_constant * supply_voltage / resistance; }
  double NoLoadSpeed() const { return supply_voltage / (gear_ratio * back_emf); }  // rad/s
  // G^2 kt ke / R, N m s/rad: the slope of the torque-speed line.
  double Damping() const {
    return gear_ratio * gear_ratio * torque_constant * back_emf / resistance;
  }
};
inline constexpr double kMinGearRatio = 1e-3;
inline constexpr double kMaxGearRatio = 1e4;

// The motor in the dimensionless form. Validate() throws wip::invalid_argument naming
// motor_damping ([0, inf)) or stall_torque ((0, inf)).
struct Motor {
  double damping = 0.0;       // c_m
  double stall_torque = 1.0;  // h_s
  bool compensated = false;
  // The robot file's keys it was made from (MotorOf), for the SI echo; none where given
  // dimensionless.
  std::optional<SiMotor> si = std::nullopt;
  void Validate() const;
  // The no-load speed h_s / c_m (tau units; infinite for c_m = 0).
  double NoLoadSpeed() const;
};

// The SI motor in the units U (N m) and T_s (s) of si.h: c_m = Damping / (U T_s), h_s = StallTorque / U.
// Validates `si`; throws wip::invalid_argument("motor", ...) for a non-positive unit.
Motor MotorOf(const SiMotor& si, double torque_unit, double time_scale);

// The voltage's torque h_V = clamp(h_c + comp c_m omega, +-h_s) (the firmware's command at the supply).
template <typename T, typename S>
T MotorVoltageTorque(const T& commanded, const T& omega, const S& damping, const S& stall_torque,
                     bool compensated) {
  const T wanted = compensated ? T(commanded + damping * omega) : commanded;
  if (wanted > stall_torque) return T(stall_torque);
  if (wanted < -stall_torque) return T(-stall_torque);
  return wanted;
}

// The delivered torque h = h_V - c_m omega, omega = beta' - alpha' (the header's equation).
template <typename T, typename S>
T MotorTorque(const T& commanded, const T& omega, const S& damping, const S& stall_torque,
              bool compensated) {
  return MotorVoltageTorque(commanded, omega, damping, stall_torque, compensated) - damping * omega;
}

}  // namespace wip

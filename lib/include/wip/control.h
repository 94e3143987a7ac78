// Feedback laws on the dimensionless torque h (mu = 2 M r g h or 2 M l g h, ERRATA.md 2.1):
// PD h = k1 alpha + k2 alpha', PD with constant torque h0 (incline compensation), and PID with the
// integral state A = int alpha (paper section 6). Optional saturation |h| <= torque_limit.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string_view>

#include "wip/enum_names.h"
#include "wip/motor.h"

namespace wip {

struct Gains {
  double k1 = 1.5;   // proportional gain, finite (the paper's phase-plane case, kPaperPdGains)
  double k2 = 0.05;  // derivative gain, finite
  double k3 = 0.0;   // integral gain, finite (0 = PD)
  double h0 = 0.0;   // constant torque, finite
  void Validate() const;  // throws wip::invalid_argument naming k1, k2, k3 or h0
  bool operator==(const Gains& o) const {
    return k1 == o.k1 && k2 == o.k2 && k3 == o.k3 && h0 == o.h0;
  }
};

struct Controller {
  Gains gains;
  std::optional<double> torque_limit;       // |h| max, (0, inf); saturates the control
  std::optional<double> wheel_speed_limit;  // |beta'| max, (0, inf); a run ends with motor_limit
  // The DC motor that turns the law's torque into the wheel's (motor.h); none: an ideal source.
  // The controller's, beside the limits: the hardware between the law and the plant, while the
  // Model is the mechanics every analysis varies (WithParams, WithSurface) under one actuator.
  std::optional<Motor> motor = std::nullopt;
  void Validate() const;
  bool is_pid() const { return gains.k3 != 0.0; }
};
// The gains without limits.
inline Controller ControllerWith(const Gains& gains) {
  Controller c;
  c.gains = gains;
  return c;
}

// The right-hand sides are small and called six times per Dormand-Prince step: inlining them into
// the stepper lets the compiler overlap their trigonometric calls with the stage arithmetic (a
// measured 1.6x on a whole trajectory, bench/trajectory_benchmark).
#if defined(__GNUC__)
#define WIP_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define WIP_ALWAYS_INLINE inline
#endif

// h clamped to [-limit, limit] (a NaN stays NaN); SIMD lanes have their own, found by
// argument-dependent lookup (ensemble/simd.cc).
template <typename T, typename S>
WIP_ALWAYS_INLINE T Saturate(const T& h, const S& limit) {
  if (h > limit) return T(limit);
  if (h < -limit) return T(-limit);
  return h;
}

// The control law of the paper's sections 4-6 (ERRATA row 46 for the integral term), written once:
// h = h0 + k1 alpha + k2 alpha' + k3 A, saturated to |h| <= limit where `saturated`. S is the
// scalar of the gains (double, or a GiNaC expression in the proofs), T that of the state.
template <typename T, typename S>
WIP_ALWAYS_INLINE T ControlLaw(const S& h0, const S& k1, const S& k2, const S& k3, bool saturated,
                               const S& limit, const T& alpha, const T& alpha_dot, const T& A) {
  const T h = h0 + k1 * alpha + k2 * alpha_dot + k3 * A;
  return saturated ? Saturate(h, limit) : h;
}

template <typename T>
T Torque(const Controller& c, const T& alpha, const T& alpha_dot, const T& A) {
  const Gains& g = c.gains;
  return ControlLaw(g.h0, g.k1, g.k2, g.k3, c.torque_limit.has_value(), c.torque_limit.value_or(0.0),
                    alpha, alpha_dot, A);
}

// Refuses a controller with a motor for `analysis`, which reads the reduced flow (beta'
// eliminated, and motor.h's torque reads beta') or assumes an ideal torque source:
// wip::invalid_argument("motor", ...) naming what is allowed (wip simulate, full equations).
void RequireIdealTorque(const Controller& c, std::string_view analysis);

// The digital law's options (digital.h's DigitalController; a robot file's [controller] names
// them): where its derivative comes from, and whether the integral stops while saturated.
enum class DerivativeSource { kGyro, kDifference };
inline constexpr EnumName<DerivativeSource> kDerivativeSourceNames[] = {
    {DerivativeSource::kGyro, "gyro"},
    {DerivativeSource::kDifference, "difference"},
};
std::string_view ToString(DerivativeSource source);

enum class AntiWindup { kNone, kClamp };
inline constexpr EnumName<AntiWindup> kAntiWindupNames[] = {
    {AntiWindup::kNone, "none"},
    {AntiWindup::kClamp, "clamp"},
};
std::string_view ToString(AntiWindup anti_windup);

// The digital controller's settings (digital.h's DigitalController::Of), each where given, in tau
// units: the command line's, or a robot file's [controller] converted with its time unit (si.h,
// model_choice.h's Resolve).
struct DigitalChoice {
  std::optional<double> sample_period, delay, delay_fraction, derivative_filter;
  std::optional<DerivativeSource> derivative;
  std::optional<AntiWindup> anti_windup;
};

// The paper's gains: the phase-plane case of sections 4-5 (k1, k2) = (1.5, 0.05), and the PID
// case of section 6 (k1, k2, k3) = (1.5, 0.2, 0.05); the soft-ground PD case keeps its k1, k2.
inline constexpr Gains kPaperPdGains{1.5, 0.05, 0.0, 0.0};
inline constexpr Gains kPaperPidGains{1.5, 0.2, 0.05, 0.0};
inline constexpr Gains kPaperSoftPdGains{1.5, 0.2, 0.0, 0.0};
// (k1, k2, k3) of a gain set, as the study files and the report's tables hold them.
inline constexpr std::array<double, 3> PidTriple(const Gains& g) { return {g.k1, g.k2, g.k3}; }

}  // namespace wip

// The model as data: a preset's torque coupling and slope terms, the ground, and the parameters.
// ERRATA.md section 2.3 "generic form": theta = alpha - sigma*eps, torque coefficients c_a (alpha
// equation) and c_b (beta equation) of h, p = c_b/2, q = (zeta+2) c_a/2, slope weight gamma.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <variant>

#include "wip/enclosure.h"
#include "wip/enum_names.h"
#include "wip/params.h"

namespace wip {

enum class Preset {
  kPaper,      // model P: the paper's own system, z'beta'^2 typo fixed (ERRATA row 20). Not physical.
  kPhysical,   // model A: one internal motor torque mu = 2 M r g h (ERRATA row 19).
  kPhysicalL,  // model B: the same physics with mu = 2 M l g h; gains k equal A's gains k/rho.
};
inline constexpr EnumName<Preset> kPresetNames[] = {
    {Preset::kPaper, "paper"},
    {Preset::kPhysical, "physical"},
    {Preset::kPhysicalL, "physical-l"},
};
std::string_view ToString(Preset preset);
Preset ParsePreset(std::string_view name);  // throws wip::invalid_argument("model", ...)
TorqueScale TorqueScaleOf(Preset preset);

// Coefficients of the generic reduced and full equations (ERRATA.md sections 2.2-2.3), on any
// scalar: double for numerical work, ceres::Jet where zeta or rho is a fold's free parameter,
// GiNaC expressions in the symbolic proofs.
template <typename S>
struct BasicCoefficients {
  S sigma;  // theta = alpha - sigma*z: +1 paper (cos(alpha - z) look), -1 physical (S-convention)
  S gamma;  // weight of the slope gravity term: 1 (paper), 1 + zeta (physical, physical-l)
  S c_a;    // coefficient of h in the alpha equation (enters with a minus sign)
  S c_b;    // coefficient of h in the beta equation
  S p;      // c_b / 2: f(alpha) = p cos(theta) + q
  S q;      // (zeta + 2) c_a / 2
};
using Coefficients = BasicCoefficients<double>;

// The presets' (sigma, gamma, c_a, c_b) as functions of zeta and rho, ERRATA.md section 2.3 and
// SOFT.md section 1; the one table of the library, its proofs and its reports.
template <typename S>
BasicCoefficients<S> CoefficientsOf(Preset preset, const S& zeta, const S& rho) {
  BasicCoefficients<S> k{S(1), S(1), S(1), S(1), S(0), S(0)};
  switch (preset) {
    case Preset::kPaper:  // eqForPendulumOnWheelFullWithStab: -2 rho h / zeta, +2 h / rho
      k = {S(+1), S(1), S(2) * rho / zeta, S(2) / rho, S(0), S(0)};
      break;
    case Preset::kPhysical:  // Q_alpha = -mu, Q_beta = +mu, mu = 2 M r g h
      k = {S(-1), S(1) + zeta, S(2) * rho / zeta, S(2), S(0), S(0)};
      break;
    case Preset::kPhysicalL:  // mu = 2 M l g h
      k = {S(-1), S(1) + zeta, S(2) / zeta, S(2) / rho, S(0), S(0)};
      break;
  }
  k.p = k.c_b / S(2);
  k.q = (zeta + S(2)) * k.c_a / S(2);
  return k;
}
Coefficients CoefficientsOf(Preset preset, const Params& params);

// Ground types. Flat: z = 0. Incline: z = eps, |eps| < pi/2, sign per preset (CLI.md). Soft: flat
// ground with rolling resistance of size nu (units of M g r), set-valued at beta' = 0 (SOFT.md).
// Curve: wheel-centre path of slope angle z(beta), with z'(beta) and z''(beta) (for exact Jacobians).
struct Flat {};
struct Incline {
  double eps;
};
struct Soft {
  double nu;
};
struct Curve {
  std::function<double(double)> z;
  std::function<double(double)> z_prime;
  std::function<double(double)> z_second;
  std::string description;
  double wavenumber = 0.0;  // periods per 2 pi of beta, where the curve is periodic (bumps); 0: not
  // Enclosures of z, z', z'' over an interval of beta (enclosure.h), where the curve provides them
  // (bumps does): its rest points are then certified; without them they are found, not proved.
  std::function<Enclosure(const Enclosure&)> z_enclosure, z_prime_enclosure, z_second_enclosure;
};
// z(beta) = amplitude * sin(wavenumber * beta); the `bumps:AMP,WAVENUMBER` of the command line.
Curve BumpsCurve(double amplitude, double wavenumber);
// Parses `bumps:AMP,WAVENUMBER`; throws wip::invalid_argument("curve", ...).
Curve ParseCurve(std::string_view spec);

using Surface = std::variant<Flat, Incline, Soft, Curve>;
// The grounds by kind, in the variant's order, with the command line's names.
enum class SurfaceKind { kFlat, kIncline, kSoft, kCurve };
inline constexpr EnumName<SurfaceKind> kSurfaceKindNames[] = {
    {SurfaceKind::kFlat, "flat"},
    {SurfaceKind::kIncline, "incline"},
    {SurfaceKind::kSoft, "soft"},
    {SurfaceKind::kCurve, "curve"},
};
inline std::string_view ToString(SurfaceKind kind) { return NameIn(kSurfaceKindNames, kind); }
inline SurfaceKind ParseSurfaceKind(std::string_view name) {  // throws invalid_argument("surface")
  return ValueIn(kSurfaceKindNames, "surface", name);
}
inline SurfaceKind KindOf(const Surface& surface) { return static_cast<SurfaceKind>(surface.index()); }
std::string_view SurfaceName(const Surface& surface);  // flat, incline, soft, curve
// The sign convention of eps and z(beta) in the preset, in words (CLI.md, ERRATA.md 2.3).
std::string_view SignConvention(Preset preset);

// Immutable model shared by all threads of a sweep (STYLE.md practice 6).
class Model {
 public:
  Model(Params params, Preset preset, Surface surface = Flat{});
  const Params& params() const { return params_; }
  double zeta() const { return params_.zeta(); }
  double rho() const { return params_.rho(); }
  double inv_rho() const { return inv_rho_; }
  Preset preset() const { return preset_; }
  const Surface& surface() const { return surface_; }
  const Coefficients& coefficients() const { return coefficients_; }
  // The constant slope angle of a straight path: eps on an incline, 0 on flat and soft ground.
  double eps() const { return eps_; }
  double sin_eps() const { return sin_eps_; }
  // Rolling-resistance size nu on soft ground, 0 elsewhere.
  double nu() const { return nu_; }
  bool is_straight() const { return curve_ == nullptr; }
  bool is_soft() const { return std::holds_alternative<Soft>(surface_); }
  const Curve* curve() const { return curve_; }
  Model WithParams(const Params& params) const { return Model(params, preset_, surface_); }
  Model WithSurface(Surface surface) const { return Model(params_, preset_, std::move(surface)); }

  Model(const Model& other);
  Model& operator=(const Model& other);

 private:
  void Cache();
  Params params_;
  Preset preset_;
  Surface surface_;
  Coefficients coefficients_;
  double eps_ = 0.0;
  double sin_eps_ = 0.0;
  double inv_rho_ = 1.0;
  double nu_ = 0.0;
  const Curve* curve_ = nullptr;
};

}  // namespace wip

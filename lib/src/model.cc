#include "wip/model.h"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "interval.h"
#include "wip/error.h"
#include "wip/limits.h"
#include "wip/parse.h"

namespace wip {

std::string_view ToString(Preset preset) { return NameIn(kPresetNames, preset); }

Preset ParsePreset(std::string_view name) {
  return ValueIn(kPresetNames, "model", name);
}

std::string_view SignConvention(Preset preset) {
  return preset == Preset::kPaper
             ? "paper: theta = alpha - eps (the paper's own sign of eps and z)"
             : "physical: theta = alpha + eps; eps > 0 and z > 0 mean the path rises as beta grows";
}

TorqueScale TorqueScaleOf(Preset preset) {
  return preset == Preset::kPhysicalL ? TorqueScale::kPendulumLength : TorqueScale::kWheelRadius;
}

Coefficients CoefficientsOf(Preset preset, const Params& params) {
  return CoefficientsOf<double>(preset, params.zeta(), params.rho());
}

Curve BumpsCurve(double amplitude, double wavenumber) {
  RequireInRange("curve amplitude", amplitude, -M_PI / 2, M_PI / 2, false, false);
  RequireMagnitude("curve wavenumber", wavenumber, limits::kMaxWavenumber);
  Curve c;
  c.z = [=](double b) { return amplitude * std::sin(wavenumber * b); };
  c.z_prime = [=](double b) { return amplitude * wavenumber * std::cos(wavenumber * b); };
  c.z_second = [=](double b) {
    return -amplitude * wavenumber * wavenumber * std::sin(wavenumber * b);
  };
  c.description = fmt::format("bumps:{:g},{:g}", amplitude, wavenumber);
  c.wavenumber = wavenumber;
  const Interval a(amplitude), w(wavenumber);
  c.z_enclosure = [=](const Enclosure& b) { return ToEnclosure(a * sin(w * ToInterval(b))); };
  c.z_prime_enclosure = [=](const Enclosure& b) {
    return ToEnclosure(a * w * cos(w * ToInterval(b)));
  };
  c.z_second_enclosure = [=](const Enclosure& b) {
    return ToEnclosure(-(a * w * w) * sin(w * ToInterval(b)));
  };
  return c;
}

Curve ParseCurve(std::string_view spec) {
  const std::string s(spec);
  const std::string prefix = "bumps:";
  if (s.rfind(prefix, 0) == 0) {
    const std::string rest = s.substr(prefix.size());
    const auto comma = rest.find(',');
    if (comma != std::string::npos) {
      const std::string a = rest.substr(0, comma), w = rest.substr(comma + 1);
      double amp = 0.0, wave = 0.0;
      bool parsed = true;
      try {
        amp = ParseReal("curve amplitude", a);
        wave = ParseReal("curve wavenumber", w);
      } catch (const invalid_argument&) {
        parsed = false;
      }
      if (parsed) return BumpsCurve(amp, wave);
    }
  }
  throw invalid_argument("curve", fmt::format("curve = '{}' is malformed: allowed bumps:AMP,"
                                              "WAVENUMBER with |AMP| < pi/2 and |WAVENUMBER| <= {:g}", s,
                                              limits::kMaxWavenumber));
}

std::string_view SurfaceName(const Surface& surface) {
  return NameIn(kSurfaceKindNames, KindOf(surface));
}

Model::Model(Params params, Preset preset, Surface surface)
    : params_(params), preset_(preset), surface_(std::move(surface)) {
  if (const auto* inc = std::get_if<Incline>(&surface_)) {
    RequireInRange("eps", inc->eps, -M_PI / 2, M_PI / 2, false, false);
  }
  if (const auto* soft = std::get_if<Soft>(&surface_)) RequireInRange("nu", soft->nu, 0.0, limits::kMaxNu, true, true);
  if (const auto* curve = std::get_if<Curve>(&surface_)) {
    if (!curve->z || !curve->z_prime || !curve->z_second) {
      throw invalid_argument("curve", "curve needs z, z_prime and z_second");
    }
  }
  Cache();
}

Model::Model(const Model& other)
    : params_(other.params_), preset_(other.preset_), surface_(other.surface_) {
  Cache();
}

Model& Model::operator=(const Model& other) {
  params_ = other.params_;
  preset_ = other.preset_;
  surface_ = other.surface_;
  Cache();
  return *this;
}

void Model::Cache() {
  coefficients_ = CoefficientsOf(preset_, params_);
  eps_ = 0.0;
  nu_ = 0.0;
  curve_ = nullptr;
  if (const auto* inc = std::get_if<Incline>(&surface_)) eps_ = inc->eps;
  sin_eps_ = std::sin(eps_);
  inv_rho_ = 1.0 / params_.rho();
  if (const auto* soft = std::get_if<Soft>(&surface_)) nu_ = soft->nu;
  if (const auto* curve = std::get_if<Curve>(&surface_)) curve_ = curve;
}

}  // namespace wip

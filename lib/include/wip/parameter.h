// The scalar parameters of a model and its controller, one type for everything that varies one:
// sweeps, stability maps, folds and tuning bounds. Get and Apply are the one place a parameter is
// read from or written into a Model and a Controller.
#pragma once

#include <string>
#include <string_view>

#include "wip/control.h"
#include "wip/enum_names.h"
#include "wip/model.h"

namespace wip {

// The last three are the digital controller's (digital.h): its sample period T, its delay D and
// its delay as a fraction R of T (D = R T), in tau units; they live in a DigitalController, not
// in the Model or the Controller.
enum class Parameter {
  kK1, kK2, kK3, kH0, kEps, kZeta, kRho, kNu, kSamplePeriod, kDelay, kDelayFraction
};
inline constexpr EnumName<Parameter> kParameterNames[] = {
    {Parameter::kK1, "k1"},   {Parameter::kK2, "k2"},     {Parameter::kK3, "k3"},
    {Parameter::kH0, "h0"},   {Parameter::kEps, "eps"},   {Parameter::kZeta, "zeta"},
    {Parameter::kRho, "rho"}, {Parameter::kNu, "nu"},
    {Parameter::kSamplePeriod, "sample_period"}, {Parameter::kDelay, "delay"},
    {Parameter::kDelayFraction, "delay_fraction"},
};
// The model's and the continuous law's: all but the digital controller's (what a continuation
// may vary).
inline constexpr EnumName<Parameter> kModelParameterNames[] = {
    {Parameter::kK1, "k1"},   {Parameter::kK2, "k2"},     {Parameter::kK3, "k3"},
    {Parameter::kH0, "h0"},   {Parameter::kEps, "eps"},   {Parameter::kZeta, "zeta"},
    {Parameter::kRho, "rho"}, {Parameter::kNu, "nu"},
};
// The digital controller's parameters.
inline constexpr EnumName<Parameter> kDigitalParameterNames[] = {
    {Parameter::kSamplePeriod, "sample_period"}, {Parameter::kDelay, "delay"},
    {Parameter::kDelayFraction, "delay_fraction"}};
// What a stability map may vary: the smooth model's parameters and the digital controller's.
inline constexpr EnumName<Parameter> kMapParameterNames[] = {
    {Parameter::kK1, "k1"},   {Parameter::kK2, "k2"},     {Parameter::kK3, "k3"},
    {Parameter::kH0, "h0"},   {Parameter::kEps, "eps"},   {Parameter::kZeta, "zeta"},
    {Parameter::kRho, "rho"}, {Parameter::kSamplePeriod, "sample_period"},
    {Parameter::kDelay, "delay"}, {Parameter::kDelayFraction, "delay_fraction"},
};
// The smooth model's parameters: all but nu, which only the soft ground's stick-slip has (what a
// sweep or a stability map may vary).
inline constexpr EnumName<Parameter> kSmoothParameterNames[] = {
    {Parameter::kK1, "k1"},   {Parameter::kK2, "k2"},     {Parameter::kK3, "k3"},
    {Parameter::kH0, "h0"},   {Parameter::kEps, "eps"},   {Parameter::kZeta, "zeta"},
    {Parameter::kRho, "rho"},
};
// The gains: what a tuning bound may name.
inline constexpr EnumName<Parameter> kGainNames[] = {
    {Parameter::kK1, "k1"}, {Parameter::kK2, "k2"}, {Parameter::kK3, "k3"}, {Parameter::kH0, "h0"}};
// The parameters of the stationary function G (ERRATA.md 2.4), along which folds exist: k2 moves
// no equilibrium and k3 only the integral state.
inline constexpr EnumName<Parameter> kFoldParameterNames[] = {
    {Parameter::kK1, "k1"}, {Parameter::kH0, "h0"}, {Parameter::kEps, "eps"},
    {Parameter::kZeta, "zeta"}, {Parameter::kRho, "rho"}};

std::string_view ToString(Parameter p);
// Throws invalid_argument(field) naming the allowed parameters.
Parameter ParseParameter(std::string_view field, std::string_view name);
bool IsGain(Parameter p);
bool EntersStationaryFunction(Parameter p);  // a fold parameter: k1, h0, eps, zeta, rho
bool IsDigital(Parameter p);                 // sample_period, delay, delay_fraction

// A gain's value in, or written into, a gain set; throws invalid_argument("parameter") for a
// parameter that is not a gain.
double GainOf(Parameter gain, const Gains& gains);
void SetGain(Parameter gain, double value, Gains* gains);

// Throws invalid_argument(field) for nu, naming the smooth parameters.
void RequireSmoothParameter(const std::string& field, Parameter p);
// Throws invalid_argument(field) for a digital parameter, naming the model's parameters
// (kModelParameterNames) as allowed: "param = delay is a setting of the digital loop, which WHAT
// does not vary: allowed k1, ...".
void RequireModelParameter(const std::string& field, Parameter p, const std::string& what);

// The value of p in the model and controller (eps: the slope angle of a straight path; nu: the
// rolling resistance of soft ground, 0 elsewhere). A digital parameter is the continuous law's, 0
// (T = 0, no delay).
double Get(Parameter p, const Model& model, const Controller& controller);
// The model and controller with p set to `value` (eps makes the ground an incline, nu soft).
// Throws invalid_argument("parameter") for a digital parameter, which needs digital_parameter.h's
// overload with a DigitalController.
void Apply(Parameter p, double value, Model* model, Controller* controller);
// Throws wip::invalid_argument(field) unless `value` lies in the domain of p (limits.h):
// |k| <= kMaxGain, |eps| < pi/2, zeta and rho in [kMinRatio, kMaxRatio], nu in [0, kMaxNu],
// sample_period 0 or [kMinSamplePeriod, kMaxSamplePeriod], delay [0, kMaxDelay], delay_fraction
// [0, kMaxDelaySamples] (a delay's bound of kMaxDelaySamples T is the controller's, digital.h).
void RequireParameterValue(Parameter p, const std::string& field, double value);

// The gains an analysis starts from where the user gives none (CLI.md): the paper's phase-plane
// case (kPaperPdGains) for the phase-plane analyses, its PID case (kPaperPidGains) for the PID
// ones, and on soft ground always the PID case, the paper's soft-ground controller (section 6).
enum class GainCase { kPhasePlane, kPid };
inline constexpr EnumName<GainCase> kGainCaseNames[] = {
    {GainCase::kPhasePlane, "phase_plane"},
    {GainCase::kPid, "pid"},
};
inline std::string_view ToString(GainCase c) { return NameIn(kGainCaseNames, c); }
Gains DefaultGains(GainCase gain_case, const Surface& surface);

}  // namespace wip

// The scalar parameters (parameter.h): names, domains, and reading and writing them.
#include "wip/parameter.h"

#include <cmath>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"
#include "wip/model.h"

namespace wip {

std::string_view ToString(Parameter p) { return NameIn(kParameterNames, p); }

Parameter ParseParameter(std::string_view field, std::string_view name) {
  return ValueIn(kParameterNames, field, name);
}

bool IsGain(Parameter p) { return NameIn(kGainNames, p) != "?"; }

bool EntersStationaryFunction(Parameter p) { return NameIn(kFoldParameterNames, p) != "?"; }

bool IsDigital(Parameter p) { return NameIn(kDigitalParameterNames, p) != "?"; }

namespace {
void RequireGain(Parameter p) {
  if (!IsGain(p)) {
    throw invalid_argument("parameter", "parameter = " + std::string(ToString(p)) +
                                            " is not a gain: allowed " + AllowedNames(kGainNames));
  }
}
}  // namespace

double GainOf(Parameter gain, const Gains& g) {
  RequireGain(gain);
  return gain == Parameter::kK1 ? g.k1 : gain == Parameter::kK2 ? g.k2
                                       : gain == Parameter::kK3 ? g.k3 : g.h0;
}

void SetGain(Parameter gain, double value, Gains* g) {
  RequireGain(gain);
  (gain == Parameter::kK1 ? g->k1 : gain == Parameter::kK2 ? g->k2
                                  : gain == Parameter::kK3 ? g->k3 : g->h0) = value;
}

double Get(Parameter p, const Model& model, const Controller& controller) {
  switch (p) {
    case Parameter::kK1:
    case Parameter::kK2:
    case Parameter::kK3:
    case Parameter::kH0: return GainOf(p, controller.gains);
    case Parameter::kEps: return model.eps();
    case Parameter::kZeta: return model.zeta();
    case Parameter::kRho: return model.rho();
    case Parameter::kNu: return model.nu();
    case Parameter::kSamplePeriod:
    case Parameter::kDelay:
    case Parameter::kDelayFraction: return 0.0;  // the continuous law
  }
  return 0.0;
}

void Apply(Parameter p, double value, Model* model, Controller* controller) {
  switch (p) {
    case Parameter::kK1:
    case Parameter::kK2:
    case Parameter::kK3:
    case Parameter::kH0: SetGain(p, value, &controller->gains); break;
    case Parameter::kEps: *model = model->WithSurface(Incline{value}); break;
    case Parameter::kZeta: *model = model->WithParams(Params(value, model->rho())); break;
    case Parameter::kRho: *model = model->WithParams(Params(model->zeta(), value)); break;
    case Parameter::kNu: *model = model->WithSurface(Soft{value}); break;
    case Parameter::kSamplePeriod:
    case Parameter::kDelay:
    case Parameter::kDelayFraction:
      throw invalid_argument("parameter", "parameter = " + std::string(ToString(p)) +
                                              " is a setting of the digital controller: it is "
                                              "applied with one (digital.h)");
  }
}

void RequireParameterValue(Parameter p, const std::string& field, double value) {
  switch (p) {
    case Parameter::kK1:
    case Parameter::kK2:
    case Parameter::kK3:
    case Parameter::kH0: RequireMagnitude(field, value, limits::kMaxGain); break;
    case Parameter::kEps: RequireInRange(field, value, -M_PI / 2, M_PI / 2, false, false); break;
    case Parameter::kZeta:
    case Parameter::kRho:
      RequireInRange(field, value, limits::kMinRatio, limits::kMaxRatio, true, true);
      break;
    case Parameter::kNu: RequireInRange(field, value, 0.0, limits::kMaxNu, true, true); break;
    case Parameter::kSamplePeriod:
      RequireFinite(field, value);
      if (value != 0.0 && !(value >= limits::kMinSamplePeriod && value <= limits::kMaxSamplePeriod)) {
        throw invalid_argument(field, fmt::format("{} = {:g} is out of range: allowed sample_period "
                                                  "0 (continuous) or [{:g}, {:g}]", field, value,
                                                  limits::kMinSamplePeriod,
                                                  limits::kMaxSamplePeriod));
      }
      break;
    case Parameter::kDelay: RequireInRange(field, value, 0.0, limits::kMaxDelay, true, true); break;
    case Parameter::kDelayFraction:
      RequireInRange(field, value, 0.0, limits::kMaxDelaySamples, true, true);
      break;
  }
}

void RequireModelParameter(const std::string& field, Parameter p, const std::string& what) {
  if (IsDigital(p)) {
    throw invalid_choice(field, fmt::format("{} = {} is a setting of the digital loop, which {} "
                                            "does not vary: allowed {}", field, ToString(p), what,
                                            AllowedNames(kModelParameterNames)));
  }
}

void RequireSmoothParameter(const std::string& field, Parameter p) {
  if (p == Parameter::kNu) {
    throw invalid_choice(field, field + " = nu enters only the soft ground's stick-slip (a "
                                "continuation with " + FieldMention("start", {"stick-slip"}) + "): "
                                "allowed " + AllowedNames(kSmoothParameterNames));
  }
}

Gains DefaultGains(GainCase gain_case, const Surface& surface) {
  if (std::holds_alternative<Soft>(surface) || gain_case == GainCase::kPid) return kPaperPidGains;
  return kPaperPdGains;
}

}  // namespace wip

// `wip digital`: the exact linear stability of the sampled, delayed loop, its longest sample
// period and largest delay, and the continuous loop's delay margin (CLI.md's third round).
#include <complex>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/digital.h"
#include "wip/enum_names.h"
#include "wip/front/json.h"
#include "wip/io.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

// The controller options land in model.digital, each where given: Resolve puts them over a robot
// file's [controller] (model_choice.h).
struct DigitalArgs {
  ModelOptions model;
};

std::string Bound(const StabilityBound& b, const char* unit_name) {
  if (!b.value) return "none (" + b.note + ")";
  std::string s = fmt::format("{} = {:.12g}", unit_name, *b.value);
  if (b.crossing == StabilityLoss::kComplex && b.argument > 0.0) {
    s += fmt::format(", a complex pair crosses (argument {:.8g}, frequency {:.8g})", b.argument,
                     b.frequency);
  } else if (b.crossing == StabilityLoss::kComplex) {  // the continuous loop's roots at +-i w
    s += fmt::format(", a pair of roots crosses the imaginary axis at frequency {:.8g}",
                     b.frequency);
  } else if (b.crossing != StabilityLoss::kNone) {
    s += fmt::format(", a multiplier crosses {}", ToString(b.crossing));
  }
  if (!b.note.empty()) s += " (" + b.note + ")";
  return s;
}

void PrintText(const Resolved& r, const DigitalSummary& s) {
  const DigitalController& c = s.controller;
  const Gains& g = r.controller.gains;
  std::printf("wip digital: model %s, %s ground, k1 %g, k2 %g, k3 %g; T %g, D %g, derivative %s, "
              "filter %g, anti-windup %s\n", std::string(ToString(r.model.preset())).c_str(),
              std::string(SurfaceName(r.model.surface())).c_str(), g.k1, g.k2, g.k3,
              c.sample_period, c.Delay(), std::string(ToString(c.derivative)).c_str(),
              c.derivative_filter, std::string(ToString(c.anti_windup)).c_str());
  PrintSi(r);
  const LinearPlant& p = s.plant;
  std::printf("  open loop at alpha = %.10g: alpha'' = %.10g alpha %+.10g alpha' %+.10g u\n",
              p.alpha, p.a21, p.a22, p.b);
  if (s.loop) {
    std::printf("  multipliers:");
    for (const auto& z : s.loop->multipliers) std::printf(" %.10g%+.10gi", z.real(), z.imag());
    std::printf("\n");
    for (const std::string& state : s.loop->excluded_states) {
      std::printf("  excluded: %s (not fed back, multiplier 1, decides nothing)\n", state.c_str());
    }
    std::printf("  spectral radius %.12g (max|mu| - 1 = %.6g): %s\n", s.loop->spectral_radius,
                s.loop->radius_excess, s.stable ? "stable" : "unstable");
    std::printf("  Jury: %d root(s) outside the unit circle%s%s\n", s.jury->outside_unit_circle,
                s.jury->singular ? "; singular: " : "", s.jury->note.c_str());
    if (!s.jury_agrees) {
      std::printf("  the Jury verdict disagrees with the multipliers' (a multiplier within rounding "
                  "of 1 in M): the multipliers decide\n");
    }
  } else {
    std::printf("  continuous loop (T = 0): %s\n", s.stable ? "stable" : "unstable");
  }
  std::printf("  longest sample period (%s): %s\n",
              c.delay_fraction ? fmt::format("delay fraction R = {:g}", *c.delay_fraction).c_str()
                               : fmt::format("delay D = {:g}", c.delay.value_or(0.0)).c_str(),
              Bound(s.sample_period_max, "T_max").c_str());
  std::printf("  largest delay at T = %g: %s\n", c.sample_period,
              Bound(s.delay_max, "D_max").c_str());
  if (s.saturated_at_equilibrium) std::printf("  warning: %s\n", s.message.c_str());
  const DelayMargin& m = s.continuous_delay_margin;
  if (!m.stable_without_delay) {
    std::printf("  continuous delay margin 0 (%s)\n", m.note.c_str());
  } else if (m.value) {
    std::printf("  continuous delay margin %.12g at frequency %.10g\n", *m.value, m.frequency);
  } else {
    std::printf("  continuous delay margin: none (%s)\n", m.note.c_str());
  }
  if (r.si) {
    const SiUnits& si = *r.si;
    const auto ms = [&](const std::optional<double>& tau) {
      return tau ? fmt::format("{:.6g} ms", 1e3 * si.Seconds(*tau)) : std::string("none");
    };
    std::printf("  SI: T_max %s, D_max %s, continuous delay margin %s\n",
                ms(s.sample_period_max.value).c_str(), ms(s.delay_max.value).c_str(),
                ms(m.value).c_str());
  }
}

// --out: the multipliers, the deciding ones (largest modulus first) then the excluded ones.
void WriteMultipliers(const Resolved& r, const DigitalSummary& s, const std::string& path) {
  CsvTable t({"re", "im", "modulus", "deciding"},
             {CommandProvenance(r, "digital") +
              fmt::format(", sample period {:g}, delay {:g}", s.controller.sample_period,
                          s.controller.Delay())});
  if (s.loop) {
    for (const auto& z : s.loop->multipliers) t.AddRow({z.real(), z.imag(), std::abs(z), 1.0});
    for (const auto& z : s.loop->excluded_multipliers) {
      t.AddRow({z.real(), z.imag(), std::abs(z), 0.0});
    }
  }
  t.Write(path);
}

int RunDigital(DigitalArgs a) {
  const Resolved r = Resolve(a.model, GainCase::kPid);
  const DigitalController controller = DigitalController::Of(r.digital);
  controller.Validate();  // the command line's beside the file's (a --delay over its T)
  if (!a.model.out.empty() && controller.continuous()) {  // no multipliers to write
    throw invalid_choice("out", fmt::format(
        "out = {} writes the sampled loop's multipliers, but the loop is continuous: allowed with "
        "{} > 0", a.model.out, FieldMention("sample_period")));
  }
  const DigitalSummary s = AnalyseDigital(r.model, r.controller, controller);
  if (!a.model.out.empty()) WriteMultipliers(r, s, a.model.out);
  if (a.model.json) {
    PrintJson(DigitalDocument(r, s));
    return 0;
  }
  PrintText(r, s);
  return 0;
}

}  // namespace

void RegisterDigital(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<DigitalArgs>();
  CLI::App* sub = AddModelCommand(app, "digital",
                                 "the sampled, delayed loop: multipliers, Jury, T_max, D_max, "
                                 "delay margin", &args->model);
  AddControllerOptions(sub, &args->model);
  sub->callback([runner, args] {
    *runner = {[args] { return RunDigital(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli

// `wip margins`: the gain, phase and delay margins of the loop broken at the torque, continuous or
// sampled, its sensitivity peaks and the Nyquist count (CLI.md's third round; margins.h).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/digital.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/margins.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct MarginsArgs {
  ModelOptions model;
};

std::string Frequency(double w) {
  return std::isfinite(w) ? fmt::format("{:.10g}", w) : std::string("infinity");
}

void PrintText(const Resolved& r, const LoopMargins& m) {
  const DigitalController& c = m.controller;
  const Gains& g = r.controller.gains;
  std::printf("wip margins: model %s, %s ground, k1 %g, k2 %g, k3 %g; %s loop", 
              std::string(ToString(r.model.preset())).c_str(),
              std::string(SurfaceName(r.model.surface())).c_str(), g.k1, g.k2, g.k3,
              m.loop.digital ? "digital" : "continuous");
  if (m.loop.digital) {
    std::printf(" (T %g, D %g, derivative %s, filter %g)", c.sample_period, c.Delay(),
                std::string(ToString(c.derivative)).c_str(), c.derivative_filter);
  }
  std::printf("\n");
  PrintSi(r);
  const LinearPlant& p = m.plant;
  std::printf("  open loop at alpha = %.10g: alpha'' = %.10g alpha %+.10g alpha' %+.10g u; "
              "L = -C P, %d open-loop unstable pole(s)\n",
              p.alpha, p.a21, p.a22, p.b, m.open_loop_unstable_poles);
  std::printf("  gain margins (every phase crossover, Im L = 0, Re L < 0):\n");
  std::printf("    %-9s %18s %14s %18s\n", "direction", "factor", "dB", "frequency");
  bool lower = false, upper = false;
  for (const GainMargin& gm : m.gain_margins) {
    std::printf("    %-9s %18.12g %14.8g %18.12g\n", gm.lower ? "lower" : "upper", gm.factor,
                gm.db, gm.frequency);
    (gm.lower ? lower : upper) = true;
  }
  if (!lower) std::printf("    lower: none (the gains may shrink to 0)\n");
  if (!upper) std::printf("    upper: none (infinite: the gains may grow without bound)\n");
  std::printf("  phase margins (every gain crossover, |L| = 1):\n");
  std::printf("    %18s %18s %18s\n", "degrees", "frequency", "delay margin");
  for (const PhaseMargin& pm : m.phase_margins) {
    std::printf("    %18.12g %18.12g %18.12g\n", pm.degrees, pm.frequency, pm.delay_margin);
  }
  if (m.phase_margins.empty()) std::printf("    none\n");
  std::printf("  delay margin: %s%s%s\n",
              m.delay_margin ? fmt::format("{:.12g}", *m.delay_margin).c_str() : "none",
              m.delay_margin_note.empty() ? "" : " -- ", m.delay_margin_note.c_str());
  if (m.exact_delay_margin) {
    std::printf("  exact delay margin (D_max - D): %.12g\n", *m.exact_delay_margin);
  }
  std::printf("  sensitivity peak Ms = %.12g at %s; complementary peak Mt = %.12g at %s\n",
              m.sensitivity.value, Frequency(m.sensitivity.frequency).c_str(),
              m.complementary.value, Frequency(m.complementary.frequency).c_str());
  const NyquistCount& n = m.nyquist;
  std::printf("  Nyquist: N = %d clockwise encirclement(s) of -1, P = %d, Z = N + P = %d; the "
              "closed loop's roots: %d unstable: %s%s%s\n",
              n.encirclements, n.open_loop_unstable, n.closed_loop_unstable,
              n.closed_loop_unstable_roots, n.consistent ? "consistent" : "INCONSISTENT",
              n.note.empty() ? "" : " -- ", n.note.c_str());
}

// --out: the frequency response for Bode and Nyquist plots, the phase unwrapped.
void WriteResponse(const Resolved& r, const LoopMargins& m, const std::string& path) {
  CsvTable t({"omega", "magnitude", "magnitude_db", "phase_deg", "re", "im"},
             {CommandProvenance(r, "margins") +
              fmt::format(", {} loop, sample period {:g}, delay {:g}",
                          m.loop.digital ? "digital" : "continuous", m.controller.sample_period,
                          m.controller.Delay())});
  for (const ResponsePoint& q : FrequencyResponse(m)) {
    t.AddRow({q.omega, q.magnitude, q.magnitude_db, q.phase_deg, q.re, q.im});
  }
  t.Write(path);
}

int RunMargins(MarginsArgs a) {
  const Resolved r = Resolve(a.model, GainCase::kPid);
  const DigitalController controller = DigitalController::Of(r.digital);
  controller.Validate();
  const LoopMargins m = AnalyseMargins(r.model, r.controller, controller);
  if (!a.model.out.empty()) WriteResponse(r, m, a.model.out);
  if (a.model.json) {
    PrintJson(MarginsDocument(r, m));
    return 0;
  }
  PrintText(r, m);
  return 0;
}

}  // namespace

void RegisterMargins(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<MarginsArgs>();
  CLI::App* sub = AddModelCommand(app, "margins",
                                 "gain, phase and delay margins of the loop broken at the torque, "
                                 "Ms, Mt, the Nyquist count", &args->model);
  AddControllerOptions(sub, &args->model);
  sub->callback([runner, args] {
    *runner = {[args] { return RunMargins(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli

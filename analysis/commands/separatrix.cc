// `wip separatrix`: the curves that bound the caught region (CLI.md, paper section 4).
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/separatrix.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct SeparatrixArgs {
  ModelOptions model;
  SeparatrixOptions options;  // the library's defaults; --rtol and --atol bind into its fields
};

// The bounding curve of the k2 = 0 flow: the --out table of its points, the JSON document (the
// summary and a note that k2 is ignored) or the text summary with every loop.
int RunSeparatrix(const SeparatrixArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  RequireIdealTorque(r.controller, "separatrix");  // the reduced flow: no motor
  const SeparatrixSummary s = TraceSeparatrix(r.model, r.controller.gains, a.options);
  if (!a.model.out.empty()) {
    CsvTable t({"alpha", "alpha_dot"}, {CommandProvenance(r, "separatrix") + " (k2 = 0 flow)"});
    for (const auto& p : s.curve) t.AddRow({p[0], p[1]});
    t.Write(a.model.out);
  }
  if (a.model.json) {
    json j = Envelope(r, SeparatrixJson(s));
    if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, s);
    PrintJson(j);
    return 0;
  }
  std::printf("wip separatrix: model %s, %s ground, eps %g, k1 %g (k2 = 0 flow)\n",
              std::string(ToString(r.model.preset())).c_str(),
              std::string(SurfaceName(r.model.surface())).c_str(), r.model.eps(),
              r.controller.gains.k1);
  PrintSi(r);
  if (!s.found()) {
    std::printf("  %s\n", s.message.c_str());
    return 0;
  }
  std::printf("  %s\n  level %.12g, area %.12g (trajectory %.12g), max |alpha'| %.12g\n",
              std::string(ToString(s.kind)).c_str(), s.level, s.area, s.area_trajectory,
              s.alpha_dot_max);
  std::printf("  alpha range [%.12f, %.12f], agreement %.2e\n", s.alpha_range[0], s.alpha_range[1],
              s.agreement);
  for (const SeparatrixLoop& l : s.loops) {
    std::printf("  loop of saddle %+.10f: level %.10g, %s, area %.10g%s\n", l.saddle, l.level,
                l.closes ? fmt::format("turning point {:+.10f}", l.turning_point).c_str()
                         : "does not close",
                l.area, l.bounds_region ? "  <- bounds the stability region" : "");
  }
  return 0;
}

}  // namespace

void RegisterSeparatrix(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<SeparatrixArgs>();
  CLI::App* sub = AddModelCommand(app, "separatrix",
                                 "the curves that bound the caught region", &args->model);
  sub->add_option("--rtol", args->options.rtol, "tolerance of the manifold tracing")->capture_default_str();
  sub->add_option("--atol", args->options.atol)->capture_default_str();
  sub->callback([runner, args] {
    *runner = {[args] { return RunSeparatrix(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli

// `wip uneven`: where the stabilised pendulum can be held on a curved path (CLI.md).
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/uneven.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct UnevenArgs {
  ModelOptions model;
  UnevenOptions options;  // the library's defaults; --tau binds into its field
  std::string beta = fmt::format("{:g}:{:g}", options.beta_lo, options.beta_hi);
};

// Rest points on the curve: the --out table (one row a rest point), the JSON document (the
// summary) or the text summary.
int RunUneven(const UnevenArgs& a) {
  ModelOptions mo = a.model;
  if (mo.surface == "flat" && !mo.curve.empty()) mo.surface = "curve";
  const Resolved r = Resolve(mo, GainCase::kPhasePlane);
  UnevenOptions o = a.options;
  std::tie(o.beta_lo, o.beta_hi) = ParseRange("beta", a.beta);
  const UnevenSummary s = AnalyseUnevenGround(r.model, r.controller, o);
  if (!a.model.out.empty()) {
    CsvTable t({"beta", "z", "stable", "max_re", "simulated_deviation", "simulation_confirms"},
               {CommandProvenance(r, "uneven") + " curve " + r.model.curve()->description});
    for (const RestPoint& p : s.rest_points) {
      double max_re = -1e300;
      for (const auto& l : p.eigenvalues) max_re = std::max(max_re, l.real());
      t.AddRow({p.beta, p.z, p.stable ? 1.0 : 0.0, max_re, p.simulated_deviation,
                p.simulation_confirms ? 1.0 : 0.0});
    }
    t.Write(a.model.out);
  }
  if (a.model.json) {
    json j = Envelope(r, ToJson(s));
    if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, s);
    PrintJson(j);
    return 0;
  }
  std::printf("wip uneven: %s\n", s.message.c_str());
  PrintSi(r);
  for (const RestPoint& p : s.rest_points) {
    std::printf("  rest at beta = %+.8f (z = %+.3g): %s, simulation %s%s\n", p.beta, p.z,
                p.stable ? "stable" : "unstable", p.simulation_confirms ? "agrees" : "DISAGREES",
                p.certified ? "" : " (found by a scan, not certified)");
  }
  return 0;
}

}  // namespace

void RegisterUneven(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<UnevenArgs>();
  CLI::App* sub = AddModelCommand(app, "uneven",
                                 "where the stabilised pendulum can be held on a curved path "
                                 "(--curve bumps:AMP,WAVENUMBER)", &args->model);
  sub->add_option("--beta", args->beta, "wheel positions LO:HI")->capture_default_str();
  sub->add_option("--tau", args->options.tau, "shortest confirming simulation")->capture_default_str();
  sub->callback([runner, args] {
    *runner = {[args] { return RunUneven(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli

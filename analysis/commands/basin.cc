// `wip basin`: the fate of a grid of initial states (CLI.md, paper section 5).
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/basin.h"
#include "wip/ensemble.h"
#include "wip/field_mention.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/limits.h"
#include "wip/parse.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct BasinArgs {
  ModelOptions model;
  BasinOptions options;  // the library's defaults; --tau, --rtol, ... bind into its fields
  std::string grid = fmt::format("{}x{}", options.alpha_points, options.alpha_dot_points);
  std::string alpha = fmt::format("{:g}:{:g}", options.alpha_lo, options.alpha_hi);
  std::string alpha_dot = fmt::format("{:g}:{:g}", options.alpha_dot_lo, options.alpha_dot_hi);
  std::string engine{ToString(options.engine)};
};

// The fates of the grid: the --out table (one row a state), the JSON document (the summary) or
// the text summary.
int RunBasin(const BasinArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  BasinOptions o = a.options;
  std::tie(o.alpha_points, o.alpha_dot_points) = ParseGrid("grid", a.grid, limits::kMaxAxisPoints);
  std::tie(o.alpha_lo, o.alpha_hi) = ParseRange("alpha", a.alpha);
  std::tie(o.alpha_dot_lo, o.alpha_dot_hi) = ParseRange("alpha_dot", a.alpha_dot);
  o.engine = ValueIn(kEngineNames, "engine", a.engine);
  o.digital = DigitalController::Of(r.digital);  // the options over a robot file's [controller]
  BasinSummary s;
  {
    ProgressBar bar("basin");
    s = Basin(r.model, r.controller, o, bar.callback());
  }
  s.exact_message = SpelledText(s.exact_message, MentionText);  // the fields it names, as options
  if (!IsOutputRank()) return 0;  // under MPI, rank 0 alone writes
  if (!a.model.out.empty()) {
    CsvTable t({"alpha", "alpha_dot", "fate"},
               {CommandProvenance(r, "basin") + fmt::format(", grid {}, tau {:g}, rtol {:g}, atol {:g}",
                                                     a.grid, o.fate.tau_end, o.fate.rtol,
                                                     o.fate.atol) +
                    SampledProvenance(o.digital)});
    for (size_t row = 0; row < s.alpha_dots.size(); ++row) {
      for (size_t col = 0; col < s.alphas.size(); ++col) {
        t.AddTextRow({FormatNumber(s.alphas[col]), FormatNumber(s.alpha_dots[row]),
                      std::string(ToString(s.at(static_cast<int>(row), static_cast<int>(col))))});
      }
    }
    t.Write(a.model.out);
  }
  if (a.model.json) {
    json j = Envelope(r, ToJson(s));
    j["model"]["controller"] = ToJson(o.digital);
    if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, s, o);
    PrintJson(j);
    return 0;
  }
  std::printf("wip basin: %s\n  caught fraction %.6f, caught area %.6f, separatrix area %.6f, "
              "%ld rhs evaluations\n", s.message.c_str(), s.caught_fraction, s.caught_area,
              s.separatrix_area, s.rhs_evaluations);
  if (!o.digital.continuous()) {
    std::printf("  sampled loop: T %g, D %g, derivative %s, filter %g, anti-windup %s (tau units)\n",
                o.digital.sample_period, o.digital.Delay(),
                std::string(ToString(o.digital.derivative)).c_str(), o.digital.derivative_filter,
                std::string(ToString(o.digital.anti_windup)).c_str());
  }
  PrintSi(r);
  if (r.si) {
    std::printf("  SI window: alpha in [%.6g, %.6g] rad, alpha' in [%.6g, %.6g] rad/s, %.6g s per "
                "state; caught area %.6g rad^2/s\n", o.alpha_lo, o.alpha_hi,
                r.si->RatePerSecond(o.alpha_dot_lo), r.si->RatePerSecond(o.alpha_dot_hi),
                r.si->Seconds(o.fate.tau_end), r.si->RatePerSecond(s.caught_area));
  }
  if (s.exact) {
    std::printf("  exact basin area %s (grid differs by %.6f; bound L h = %.6f, boundary length "
                "L %.6f in the window)\n", s.exact_area_text.c_str(), s.caught_area - s.exact_area,
                s.grid_error_bound, s.boundary_length);
  } else {
    std::printf("  no exact basin area: %s\n", s.exact_message.c_str());
  }
  return 0;
}

}  // namespace

void RegisterBasin(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<BasinArgs>();
  CLI::App* sub = AddModelCommand(app, "basin", "classify a grid of initial states", &args->model);
  AddControllerOptions(sub, &args->model);
  sub->add_option("--grid", args->grid, "NxM: alpha points x alpha-dot points")->capture_default_str();
  sub->add_option("--alpha", args->alpha, "LO:HI")->capture_default_str();
  sub->add_option("--alpha-dot", args->alpha_dot, "LO:HI")->capture_default_str();
  FateOptions& fate = args->options.fate;
  sub->add_option("--tau", fate.tau_end, "integration time per state")->capture_default_str();
  sub->add_option("--rtol", fate.rtol)->capture_default_str();
  sub->add_option("--atol", fate.atol)->capture_default_str();
  sub->add_option("--caught-radius", fate.caught_radius)->capture_default_str();
  sub->add_option("--fall-angle", fate.fall_angle)->capture_default_str();
  sub->add_option("--threads", args->options.threads, "0 = all cores")->capture_default_str();
  sub->add_option("--engine", args->engine,
                  "ensemble or simd (one trajectory per SIMD lane) | scalar (the reference, on libm)")
      ->capture_default_str();
  sub->callback([runner, args] {
    *runner = {[args] { return RunBasin(*args); }, /*distributed=*/true};
  });
}

}  // namespace wip::cli

// `wip continue`: a branch of equilibria in one parameter, or a fold or Hopf curve in two, with
// its special points (CLI.md, "Added in the second round"; continuation.h).
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/continuation.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/io.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct ContinueArgs {
  ModelOptions model;
  ContinuationOptions options;  // the library's defaults; --alpha and --max-step bind into it
  std::string param, param2, start{ToString(options.start)};
  std::optional<double> from, to, from2, to2;
};

double Required(const std::optional<double>& value, const std::string& field,
                const std::string& what) {
  if (!value) throw invalid_argument(field, fmt::format("{} is missing: allowed {}", field, what));
  return *value;
}

ContinuationOptions OptionsOf(const ContinueArgs& a) {
  ContinuationOptions o = a.options;
  o.start = ValueIn(kContinuationStartNames, "start", a.start);
  if (a.param.empty()) {
    throw invalid_argument("param", "param is missing: allowed one of " +
                                        AllowedNames(kModelParameterNames));
  }
  o.parameter = ParseParameter("param", a.param);
  // The continuation follows the continuous law's equilibria and cycles: T, D and R are the
  // digital loop's (wip map, wip sweep --quantity spectral_radius, wip digital).
  RequireModelParameter("param", o.parameter, "wip continue (the continuous law's branches)");
  o.from = Required(a.from, "from", "--from X, the value the branch starts at");
  o.to = Required(a.to, "to", "--to Y, the value the branch heads for");
  if (!a.param2.empty()) {
    o.parameter2 = ParseParameter("param2", a.param2);
    RequireModelParameter("param2", *o.parameter2, "wip continue (the continuous law's branches)");
    o.from2 = Required(a.from2, "from2", "--from2 X2, param2's value on the starting branch");
    o.to2 = Required(a.to2, "to2", "--to2 Y2, the other end of param2's range");
  } else if (a.from2 || a.to2) {
    throw invalid_argument(a.from2 ? "from2" : "to2", "from2 and to2 are given without --param2: "
                                                      "allowed only with --param2 NAME2");
  }
  o.Validate();
  return o;
}

int Run(const ContinueArgs& a, const CLI::App* sub) {
  const ContinuationOptions o = OptionsOf(a);
  RequireUsed(sub, {"--torque-limit", "--wheel-speed-limit"}, false,
              "in simulations (continuation follows the unsaturated control law)");
  const Resolved r = Resolve(a.model, GainCase::kPid);
  RequireIdealTorque(r.controller, "continue");  // the reduced flow: no motor
  const Branch b = Continue(r.model, r.controller.gains, o);
  if (!a.model.out.empty()) {
    BranchTable(b, {CommandProvenance(r, "continue") + fmt::format(", curve {}", ToString(b.curve))})
        .Write(a.model.out);
  }
  if (a.model.json) {
    json j = Envelope(r, ToJson(b));
    if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, b);
    PrintJson(j);
    return 0;
  }
  std::printf("wip continue: %s curve, %zu points (%s)\n", std::string(ToString(b.curve)).c_str(),
              b.points.size(), b.message.c_str());
  PrintSi(r);
  for (const SpecialPoint& s : b.special_points) {
    std::string where = fmt::format("{} = {:.12g}", ToString(b.parameter), s.point.parameter);
    if (b.parameter2) where += fmt::format(", {} = {:.12g}", ToString(*b.parameter2), *s.point.parameter2);
    std::printf("  %-16s %s, alpha = %.12g, A = %.12g", std::string(ToString(s.kind)).c_str(),
                where.c_str(), s.point.alpha, s.point.A);
    if (s.lyapunov_coefficient) std::printf(", l1 = %.10g", *s.lyapunov_coefficient);
    if (s.point.period) std::printf(", period = %.10g", *s.point.period);
    if (s.point.dwell) std::printf(", dwell = %.10g", *s.point.dwell);
    std::printf("\n    %s\n", s.note.c_str());
  }
  if (b.rejected_neutral_saddles > 0) {
    std::printf("  %d neutral saddle(s) (a real pair +-lambda) not reported as Hopf points\n",
                b.rejected_neutral_saddles);
  }
  return 0;
}

}  // namespace

void RegisterContinue(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<ContinueArgs>();
  CLI::App* sub = app.add_subcommand("continue", "pseudo-arclength continuation of equilibria, "
                                                 "folds, Hopf points and cycles");
  AddModelOptions(sub, &args->model);
  sub->add_option("--param", args->param, AllowedNames(kModelParameterNames, " | "));
  sub->add_option("--from", args->from, "the parameter's value where the branch starts");
  sub->add_option("--to", args->to, "the value it heads for (the other end of the range)");
  sub->add_option("--param2", args->param2, "second parameter (start fold | hopf)");
  sub->add_option("--from2", args->from2, "param2's value on the starting branch");
  sub->add_option("--to2", args->to2, "the other end of param2's range");
  sub->add_option("--start", args->start,
                  AllowedNames(kContinuationStartNames, " | ") +
                      "; the default gains are the PID case, "
                      "--k3 0 gives the PD flow")
      ->capture_default_str();
  sub->add_option("--alpha", args->options.alpha, "guess of the starting equilibrium's alpha, [-pi, pi]")
      ->capture_default_str();
  sub->add_option("--max-step", args->options.max_step, "largest arclength step, (0, 1]")
      ->capture_default_str();
  sub->add_option("--rtol", args->options.rtol, "cycles: integration tolerance, [1e-13, 1e-6]")
      ->capture_default_str();
  sub->callback([runner, args, sub] {
    *runner = {[args, sub] { return Run(*args, sub); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli

// `wip equilibria`: all equilibria, their types and folds; on soft ground the slip branches,
// the blocked wheel and the inclusion check (CLI.md, paper section 3).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "common.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/folds.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/model_choice.h"
#include "wip/parse.h"
#include "wip/soft_equilibria.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct EquilibriaArgs {
  ModelOptions model;
  std::vector<double> range;
  int branch = 0;
};

// alpha to the decimals its enclosure proves, 12 at most (issue 30 item 3): beside a fold the
// proved enclosure is 6e-10 wide and an undecided cell 2e-7, so their trailing digits are noise.
std::string AlphaText(const Equilibrium& e) {
  const double error = std::max({e.alpha - e.enclosure.lo, e.enclosure.hi - e.alpha, 5e-13});
  return (std::signbit(e.alpha) ? "" : "+") + FormatWithError(e.alpha, error);
}

// Soft ground: the equilibria of the slip branch sgn beta' = branch, which of them are virtual,
// the blocked-wheel equilibria and whether the branch fixed point is an equilibrium of the
// inclusion (SOFT.md sections 2, D2-D4, D13).
int RunSoftEquilibria(const EquilibriaArgs& a, const Resolved& r) {
  const SoftEquilibriaSummary s = SoftEquilibria(r.model, r.controller, a.branch);
  json j = Envelope(r, SoftEquilibriaJson(s, r.controller.is_pid(), K1Threshold(r.model)));
  if (r.si) j["si"] = EquilibriaSiBlock(*r.si, r.model, r.controller, K1Threshold(r.model), nullptr);
  if (a.model.json) {
    PrintJson(j);
    return 0;
  }
  std::printf("wip equilibria: soft ground, nu = %g, model %s\n", r.model.nu(),
              std::string(ToString(r.model.preset())).c_str());
  PrintSi(r);
  for (const auto& [b, e] : s.branches) {
    std::printf("  branch %+d: alpha = %+.12f  %-15s beta'' %+.6g%s%s\n", b, e.equilibrium.alpha,
                std::string(ToString(e.equilibrium.type)).c_str(), e.equilibrium.beta_ddot,
                e.is_virtual ? "  (virtual)" : "",
                e.equilibrium.certified ? "" : "  (undecided: not proved)");
  }
  for (const BlockedEquilibrium& e : s.blocked_wheel) {
    std::printf("  blocked wheel: alpha = %+.10f, needs friction %.6g (%s)%s\n", e.alpha,
                e.required_friction, e.sticks ? "sticks" : "slips",
                e.certified ? "" : "  (undecided: not proved)");
  }
  const InclusionCheck& ic = s.branch_fixed_point;
  std::printf("  branch fixed point A+ = %.10g: slip beta'' = %.6g, stick alpha'' = %.6g -> %s\n",
              ic.A_branch, ic.slip_beta_ddot, ic.stick_alpha_ddot,
              ic.equilibrium_of_inclusion ? "an equilibrium of the inclusion"
                                          : "not an equilibrium of the inclusion");
  return 0;
}

// Off soft ground: the --out table of the equilibria, the JSON document (the summary, the
// threshold k1*, the folds and the range searched) or the text summary.
int RunEquilibria(const EquilibriaArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  RequireEquilibriaOptionsUsed(r.model, a.branch);
  EquilibriaOptions o;
  if (!a.range.empty()) {
    o.lo = a.range[0];
    o.hi = a.range[1];
  }
  if (r.model.is_soft()) return RunSoftEquilibria(a, r);
  const EquilibriaSummary s = FindEquilibria(r.model, r.controller, o);
  const double k1_star = K1Threshold(r.model);
  const ThresholdFolds thresholds = FindThresholdFolds(r.model, r.controller.gains);
  if (!a.model.out.empty()) {
    CsvTable t({"alpha", "type", "re1", "im1", "re2", "im2", "energy", "beta_ddot", "tangent",
                "enclosure_lo", "enclosure_hi", "certified"},
               {CommandProvenance(r, "equilibria")});
    for (const Equilibrium& e : s.equilibria) {
      std::vector<std::string> cells = {FormatNumber(e.alpha), std::string(ToString(e.type))};
      for (int i = 0; i < 2; ++i) {
        const auto v = i < static_cast<int>(e.eigenvalues.size()) ? e.eigenvalues[i]
                                                                  : std::complex<double>(NAN, NAN);
        cells.push_back(FormatNumber(v.real()));
        cells.push_back(FormatNumber(v.imag()));
      }
      cells.push_back(FormatNumber(e.energy));
      cells.push_back(FormatNumber(e.beta_ddot));
      cells.push_back(e.tangent ? "1" : "0");
      cells.push_back(FormatNumber(e.enclosure.lo));
      cells.push_back(FormatNumber(e.enclosure.hi));
      cells.push_back(e.certified ? "1" : "0");
      t.AddTextRow(cells);
    }
    t.Write(a.model.out);
  }
  if (a.model.json) {
    json j = Envelope(r, EquilibriaJson(s, r.controller.is_pid(), k1_star, thresholds, o));
    if (r.si) j["si"] = EquilibriaSiBlock(*r.si, r.model, r.controller, k1_star, &thresholds);
    PrintJson(j);
    return 0;
  }
  std::printf("wip equilibria: model %s, %s ground, eps %g, k1 %g, k2 %g\n",
              std::string(ToString(r.model.preset())).c_str(),
              std::string(SurfaceName(r.model.surface())).c_str(), r.model.eps(),
              r.controller.gains.k1, r.controller.gains.k2);
  PrintSi(r);
  std::printf("  %s\n  flat-ground threshold k1* = %.10g\n", s.message.c_str(), k1_star);
  if (r.si) std::printf("  SI threshold: Kp* = U k1* = %.6g N·m/rad\n", r.si->Kp(k1_star));
  for (const Equilibrium& e : s.equilibria) {
    std::printf("  alpha = %-15s  %-15s energy %.10g  beta'' %+.6g%s\n", AlphaText(e).c_str(),
                std::string(ToString(e.type)).c_str(), e.energy, e.beta_ddot,
                e.tangent ? "  (tangent: undecided cell, not proved)" : "");
  }
  for (const auto& [name, list] : {std::pair{"k1", &thresholds.k1}, std::pair{"eps", &thresholds.eps}}) {
    for (const Fold& f : *list) {
      std::printf("  fold in %s at %.10f (alpha = %.10f)\n", name, f.parameter, f.alpha);
    }
  }
  return 0;
}

}  // namespace

void RegisterEquilibria(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<EquilibriaArgs>();
  CLI::App* sub = AddModelCommand(app, "equilibria",
                                 "all equilibria, their types and folds", &args->model);
  sub->add_option("--range", args->range, "search interval LO HI for alpha (default -pi pi)")
      ->expected(2);
  sub->add_option("--branch", args->branch, "soft ground: slip branch +1 or -1 (default both)");
  sub->callback([runner, args] {
    *runner = {[args] { return RunEquilibria(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli

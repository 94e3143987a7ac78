// `wip rh`: the linearization and the Routh-Hurwitz test (CLI.md).
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/linearize.h"
#include "wip/routh_hurwitz.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct RhArgs {
  ModelOptions model;
};

// The linearization about the equilibrium near upright: the --out Routh array, the JSON document
// (linearization, Routh-Hurwitz, closed-form conditions and whether they apply) or the text.
int RunRh(const RhArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPid);
  const Linearization l = Linearize(r.model, r.controller);
  if (!l.found) throw invalid_argument("k1", "no equilibrium to linearise about: " + l.message);
  const RouthResult routh = RouthHurwitz(l.coefficients);
  const PidConditions pc = PidStabilityConditions(r.model, r.controller.gains);
  const bool closed_form_applies = r.model.eps() == 0.0 && r.controller.is_pid() &&
                                   !r.controller.torque_limit;
  if (!a.model.out.empty()) {
    CsvTable t({"row", "c0", "c1", "c2"}, {CommandProvenance(r, "rh")});
    for (size_t i = 0; i < routh.array.size(); ++i) {
      std::vector<double> row = {static_cast<double>(routh.array.size() - 1 - i)};
      for (size_t j = 0; j < 3; ++j) row.push_back(j < routh.array[i].size() ? routh.array[i][j] : 0.0);
      t.AddRow(row);
    }
    t.Write(a.model.out);
  }
  if (a.model.json) {
    json j = Envelope(r, RhJson(l, routh, pc, closed_form_applies));
    if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, l, pc);
    PrintJson(j);
    return 0;
  }
  std::printf("wip rh: model %s, %s ground, k1 %g, k2 %g, k3 %g\n",
              std::string(ToString(r.model.preset())).c_str(),
              std::string(SurfaceName(r.model.surface())).c_str(), r.controller.gains.k1,
              r.controller.gains.k2, r.controller.gains.k3);
  PrintSi(r);
  std::printf("  characteristic polynomial:");
  for (double c : l.coefficients) std::printf(" %.10g", c);
  std::printf("\n  roots:");
  for (const auto& z : l.roots) std::printf(" %.10g%+.10gi", z.real(), z.imag());
  std::printf("\n  Routh-Hurwitz: %s (%d sign changes)%s%s\n", routh.hurwitz ? "stable" : "unstable",
              routh.sign_changes, routh.note.empty() ? "" : "; ", routh.note.c_str());
  std::printf("  exact: k1 > k1_min = %.10g, 0 < k3 < k3_max = %.10g\n", pc.k1_min, pc.k3_max);
  if (r.si) {
    std::printf("  SI: Kp > %.6g N·m/rad, 0 < Ki < %.6g N·m/(rad·s); spectral abscissa %.6g 1/s\n",
                r.si->Kp(pc.k1_min), r.si->Ki(pc.k3_max), r.si->RatePerSecond(l.spectral_abscissa));
  }
  std::printf("  paper: 0 < k3 < k2 s = %.10g -> %s, %s the exact verdict\n", pc.paper_k3_max,
              pc.paper_condition ? "holds" : "fails", pc.paper_agrees ? "agrees with" : "DISAGREES with");
  return 0;
}

}  // namespace

void RegisterRh(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<RhArgs>();
  CLI::App* sub = AddModelCommand(app, "rh",
                                 "linearisation and the Routh-Hurwitz test", &args->model);
  sub->callback([runner, args] {
    *runner = {[args] { return RunRh(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli

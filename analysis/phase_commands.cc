// `wip equilibria`, `wip separatrix`, `wip basin`, `wip sweep`: the phase-plane analyses of the
// paper's sections 3-5 (CLI.md). Wiring and output only.
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/limits.h"
#include "wip/basin.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/io.h"
#include "wip/separatrix.h"
#include "wip/soft.h"
#include "wip/sweep.h"
#include "wip/uneven.h"

namespace wip::cli {
namespace {


json EquilibriumJson(const Equilibrium& e, bool pid) {
  json j = {{"alpha", e.alpha},
            {"type", ToString(e.type)},
            {"eigenvalues", ComplexListJson(e.eigenvalues)},
            {"energy", e.energy},
            {"beta_ddot", e.beta_ddot},
            {"stationary_slope", e.stationary_slope},
            {"enclosure", EnclosureJson(e.enclosure)},
            {"certified", e.certified},
            {"tangent", e.tangent}};
  if (pid) j["A"] = e.A;
  return j;
}

json FoldJson(const Fold& f, std::string_view parameter) {
  return {{"parameter", parameter}, {"value", f.parameter}, {"alpha", f.alpha}};
}

// ---- equilibria ---------------------------------------------------------------------------
struct EquilibriaArgs {
  ModelOptions model;
  std::vector<double> range;
  int branch = 0;
};

// Soft ground: the equilibria of the slip branch sgn beta' = branch, which of them are virtual,
// the blocked-wheel equilibria and whether the branch fixed point is an equilibrium of the
// inclusion (SOFT.md sections 2, D2-D4, D13).
int RunSoftEquilibria(const EquilibriaArgs& a, const Resolved& r) {
  const std::vector<int> branches = a.branch != 0 ? std::vector<int>{a.branch} : std::vector<int>{1, -1};
  const bool pid = r.controller.is_pid();
  json j = Envelope(r.model, r.controller);
  j["equilibria"] = json::array();
  bool certified = true;
  std::vector<std::pair<int, BranchEquilibrium>> branch_equilibria;
  for (int b : branches) {
    for (const BranchEquilibrium& e : BranchEquilibria(r.model, r.controller, b)) {
      certified = certified && e.equilibrium.certified;
      json q = EquilibriumJson(e.equilibrium, pid);
      q["branch"] = b;
      q["virtual"] = e.is_virtual;
      j["equilibria"].push_back(q);
      branch_equilibria.emplace_back(b, e);
    }
  }
  j["blocked_wheel"] = json::array();
  const std::vector<BlockedEquilibrium> blocked = BlockedWheelEquilibria(r.model, r.controller);
  for (const BlockedEquilibrium& e : blocked) {
    certified = certified && e.certified;
    j["blocked_wheel"].push_back({{"alpha", e.alpha}, {"enclosure", EnclosureJson(e.enclosure)},
                                  {"certified", e.certified},
                                  {"required_friction", e.required_friction},
                                  {"sticks", e.sticks}, {"eigenvalues", ComplexListJson(e.eigenvalues)}});
  }
  const InclusionCheck ic = CheckBranchFixedPoint(r.model, r.controller);
  j["branch_fixed_point"] = {{"A_plus", ic.A_branch}, {"slip_beta_ddot", ic.slip_beta_ddot},
                             {"stick_alpha_ddot", ic.stick_alpha_ddot}, {"f_over_nu", ic.f_over_nu},
                             {"equilibrium_of_inclusion", ic.equilibrium_of_inclusion},
                             {"stick_roots", ComplexListJson(ic.stick_roots)}};
  j["k1_threshold"] = K1Threshold(r.model);
  j["folds"] = json::array();
  j["certified"] = certified;  // every branch and blocked-wheel root proved (undecided ones are listed)
  if (a.model.json) {
    PrintJson(j);
    return 0;
  }
  std::printf("wip equilibria: soft ground, nu = %g, model %s\n", r.model.nu(),
              std::string(ToString(r.model.preset())).c_str());
  for (const auto& [b, e] : branch_equilibria) {
    std::printf("  branch %+d: alpha = %+.12f  %-15s beta'' %+.6g%s%s\n", b, e.equilibrium.alpha,
                std::string(ToString(e.equilibrium.type)).c_str(), e.equilibrium.beta_ddot,
                e.is_virtual ? "  (virtual)" : "",
                e.equilibrium.certified ? "" : "  (undecided: not proved)");
  }
  for (const BlockedEquilibrium& e : blocked) {
    std::printf("  blocked wheel: alpha = %+.10f, needs friction %.6g (%s)%s\n", e.alpha,
                e.required_friction, e.sticks ? "sticks" : "slips",
                e.certified ? "" : "  (undecided: not proved)");
  }
  std::printf("  branch fixed point A+ = %.10g: slip beta'' = %.6g, stick alpha'' = %.6g -> %s\n",
              ic.A_branch, ic.slip_beta_ddot, ic.stick_alpha_ddot,
              ic.equilibrium_of_inclusion ? "an equilibrium of the inclusion"
                                          : "not an equilibrium of the inclusion");
  return 0;
}

int RunEquilibria(const EquilibriaArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  if (a.branch < -1 || a.branch > 1) {
    throw invalid_argument("branch", fmt::format("branch = {} is out of range: allowed -1 or +1 (0 or "
                                                 "none: both)", a.branch));
  }
  EquilibriaOptions o;
  if (!a.range.empty()) {
    o.lo = a.range[0];
    o.hi = a.range[1];
  }
  if (r.model.is_soft()) return RunSoftEquilibria(a, r);
  if (a.branch != 0) {
    throw invalid_argument("branch", fmt::format("branch is given but --surface {} does not use it: "
                                                 "allowed only with --surface soft", a.model.surface));
  }
  const EquilibriaSummary s = FindEquilibria(r.model, r.controller, o);
  const double k1_star = K1Threshold(r.model);
  std::vector<json> folds;
  const ThresholdFolds thresholds = FindThresholdFolds(r.model, r.controller.gains);
  for (const Fold& f : thresholds.k1) folds.push_back(FoldJson(f, "k1"));
  for (const Fold& f : thresholds.eps) folds.push_back(FoldJson(f, "eps"));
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
    json j = Envelope(r.model, r.controller);
    j["equilibria"] = json::array();
    for (const Equilibrium& e : s.equilibria) {
      j["equilibria"].push_back(EquilibriumJson(e, r.controller.is_pid()));
    }
    j["k1_threshold"] = k1_star;
    j["folds"] = folds;
    j["certified"] = s.certified;
    j["undecided"] = EnclosureListJson(s.undecided);
    j["cells"] = s.cells;
    j["root_free_cells"] = s.root_free_cells;
    j["range"] = {o.lo, o.hi};
    PrintJson(j);
    return 0;
  }
  std::printf("wip equilibria: model %s, %s ground, eps %g, k1 %g, k2 %g\n",
              std::string(ToString(r.model.preset())).c_str(),
              std::string(SurfaceName(r.model.surface())).c_str(), r.model.eps(),
              r.controller.gains.k1, r.controller.gains.k2);
  std::printf("  %s\n  flat-ground threshold k1* = %.10g\n", s.message.c_str(), k1_star);
  for (const Equilibrium& e : s.equilibria) {
    std::printf("  alpha = %+.12f  %-15s energy %.10g  beta'' %+.6g%s\n", e.alpha,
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

// ---- separatrix ---------------------------------------------------------------------------
struct SeparatrixArgs {
  ModelOptions model;
  double rtol = 1e-12, atol = 1e-14;
};

int RunSeparatrix(const SeparatrixArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  SeparatrixOptions o;
  o.rtol = a.rtol;
  o.atol = a.atol;
  const SeparatrixSummary s = TraceSeparatrix(r.model, r.controller.gains, o);
  if (!a.model.out.empty()) {
    CsvTable t({"alpha", "alpha_dot"}, {CommandProvenance(r, "separatrix") + " (k2 = 0 flow)"});
    for (const auto& p : s.curve) t.AddRow({p[0], p[1]});
    t.Write(a.model.out);
  }
  if (a.model.json) {
    json j = Envelope(r.model, r.controller);
    j["kind"] = ToString(s.kind);
    j["saddles"] = s.saddles;
    j["center"] = s.center;
    j["level"] = s.level;
    j["area"] = s.area;
    j["area_trajectory"] = s.area_trajectory;
    j["alpha_dot_max"] = s.alpha_dot_max;
    j["alpha_range"] = s.alpha_range;
    j["agreement"] = s.agreement;
    j["level_drift"] = s.level_drift;
    j["loops"] = json::array();
    for (const SeparatrixLoop& l : s.loops) {
      j["loops"].push_back({{"saddle", l.saddle},
                            {"level", l.level},
                            {"closes", l.closes},
                            {"turning_point", l.turning_point},
                            {"area", l.area},
                            {"alpha_dot_max", l.alpha_dot_max},
                            {"closes_in_range", l.closes_in_range},
                            {"bounds_region", l.bounds_region}});
    }
    j["note"] = "separatrices of the conservative flow (k2 = 0); k2 is ignored";
    j["message"] = s.message;
    PrintJson(j);
    return 0;
  }
  std::printf("wip separatrix: model %s, %s ground, eps %g, k1 %g (k2 = 0 flow)\n",
              std::string(ToString(r.model.preset())).c_str(),
              std::string(SurfaceName(r.model.surface())).c_str(), r.model.eps(),
              r.controller.gains.k1);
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

// ---- basin --------------------------------------------------------------------------------
struct BasinArgs {
  ModelOptions model;
  BasinOptions options;  // the library's defaults; --tau, --rtol, ... bind into its fields
  std::string grid = fmt::format("{}x{}", options.alpha_points, options.alpha_dot_points);
  std::string alpha = fmt::format("{:g}:{:g}", options.alpha_lo, options.alpha_hi);
  std::string alpha_dot = fmt::format("{:g}:{:g}", options.alpha_dot_lo, options.alpha_dot_hi);
};

int RunBasin(const BasinArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  BasinOptions o = a.options;
  std::tie(o.alpha_points, o.alpha_dot_points) = ParseGrid("grid", a.grid, limits::kMaxAxisPoints);
  std::tie(o.alpha_lo, o.alpha_hi) = ParseRange("alpha", a.alpha);
  std::tie(o.alpha_dot_lo, o.alpha_dot_hi) = ParseRange("alpha_dot", a.alpha_dot);
  BasinSummary s;
  {
    ProgressBar bar("basin");
    s = Basin(r.model, r.controller, o, bar.enabled() ? ProgressCallback(std::ref(bar))
                                                      : ProgressCallback());
  }
  if (!a.model.out.empty()) {
    CsvTable t({"alpha", "alpha_dot", "fate"},
               {CommandProvenance(r, "basin") + fmt::format(", grid {}, tau {:g}, rtol {:g}, atol {:g}",
                                                     a.grid, o.fate.tau_end, o.fate.rtol,
                                                     o.fate.atol)});
    for (size_t row = 0; row < s.alpha_dots.size(); ++row) {
      for (size_t col = 0; col < s.alphas.size(); ++col) {
        t.AddTextRow({FormatNumber(s.alphas[col]), FormatNumber(s.alpha_dots[row]),
                      std::string(ToString(s.at(static_cast<int>(row), static_cast<int>(col))))});
      }
    }
    t.Write(a.model.out);
  }
  if (a.model.json) {
    json j = Envelope(r.model, r.controller);
    j["trajectories"] = s.fates.size();
    j["caught"] = s.caught;
    j["fell"] = s.fell;
    j["undecided"] = s.undecided;
    j["caught_fraction"] = s.caught_fraction;
    j["caught_area"] = s.caught_area;
    j["separatrix_area"] = s.separatrix_area;
    j["target_alpha"] = s.target_alpha;
    j["rhs_evaluations"] = s.rhs_evaluations;
    PrintJson(j);
    return 0;
  }
  std::printf("wip basin: %s\n  caught fraction %.6f, caught area %.6f, separatrix area %.6f, "
              "%ld rhs evaluations\n", s.message.c_str(), s.caught_fraction, s.caught_area,
              s.separatrix_area, s.rhs_evaluations);
  return 0;
}

// ---- sweep --------------------------------------------------------------------------------
struct SweepArgs {
  ModelOptions model;
  SweepOptions options;  // the library's defaults; --from, --to, --steps, --threads bind into it
  std::string param{ToString(options.parameter)}, quantity{ToString(options.quantity)};
};

int RunSweep(const SweepArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  SweepOptions o = a.options;
  o.parameter = ParseParameter("param", a.param);
  o.quantity = ParseSweepQuantity(a.quantity);
  SweepSummary s;
  {
    ProgressBar bar("sweep");
    s = Sweep(r.model, r.controller, o, bar.enabled() ? ProgressCallback(std::ref(bar))
                                                      : ProgressCallback());
  }
  json rows = json::array();
  const std::string p(ToString(o.parameter));
  std::vector<std::string> columns;
  if (o.quantity == SweepQuantity::kEquilibria) columns = {p, "alpha", "type", "energy", "beta_ddot"};
  if (o.quantity == SweepQuantity::kArea) columns = {p, "kind", "area", "level", "alpha_dot_max", "n_equilibria"};
  if (o.quantity == SweepQuantity::kThreshold) columns = {p, "k1_threshold", "k1_fold", "eps_max"};
  CsvTable t(columns, {CommandProvenance(r, "sweep") + fmt::format(", param {}, quantity {}", p, a.quantity)});
  for (const SweepRow& row : s.rows) {
    json j = {{"value", row.value}};
    if (o.quantity == SweepQuantity::kEquilibria) {
      j["equilibria"] = json::array();
      for (const Equilibrium& e : row.equilibria) {
        j["equilibria"].push_back({{"alpha", e.alpha}, {"type", ToString(e.type)},
                                   {"energy", e.energy}, {"beta_ddot", e.beta_ddot},
                                   {"tangent", e.tangent}});
        t.AddTextRow({FormatNumber(row.value), FormatNumber(e.alpha),
                      std::string(ToString(e.type)), FormatNumber(e.energy),
                      FormatNumber(e.beta_ddot)});
      }
    } else if (o.quantity == SweepQuantity::kArea) {
      // No bounding separatrix: no area, level or speed (null in JSON, none in CSV), not zeros.
      const bool found = row.kind != SeparatrixKind::kNone;
      auto value = [&](double v) { return found ? json(v) : json(nullptr); };
      auto cell = [&](double v) { return found ? FormatNumber(v) : std::string(kNone); };
      j["kind"] = ToString(row.kind);
      j["area"] = value(row.area);
      j["level"] = value(row.level);
      j["alpha_dot_max"] = value(row.alpha_dot_max);
      j["n_equilibria"] = row.equilibria.size();
      t.AddTextRow({FormatNumber(row.value), std::string(ToString(row.kind)), cell(row.area),
                    cell(row.level), cell(row.alpha_dot_max), std::to_string(row.equilibria.size())});
    } else {
      j["k1_threshold"] = row.k1_threshold;
      j["k1_fold"] = row.has_k1_fold ? json(row.k1_fold) : json(nullptr);
      j["eps_max"] = row.has_eps_max ? json(row.eps_max) : json(nullptr);
      t.AddTextRow({FormatNumber(row.value), FormatNumber(row.k1_threshold),
                    row.has_k1_fold ? FormatNumber(row.k1_fold) : kNone,
                    row.has_eps_max ? FormatNumber(row.eps_max) : kNone});
    }
    rows.push_back(j);
  }
  if (!a.model.out.empty()) t.Write(a.model.out);
  json folds = json::array();
  for (const Fold& f : s.folds) folds.push_back({{"value", f.parameter}, {"alpha", f.alpha}});
  if (a.model.json) {
    json j = Envelope(r.model, r.controller);
    j["param"] = p;
    j["quantity"] = a.quantity;
    j["rows"] = rows;
    j["folds"] = folds;
    PrintJson(j);
    return 0;
  }
  std::printf("wip sweep: %s\n", s.message.c_str());
  for (const Fold& f : s.folds) {
    std::printf("  fold at %s = %.10f, alpha = %.10f\n", p.c_str(), f.parameter, f.alpha);
  }
  if (!a.model.out.empty()) std::printf("  table: %s\n", a.model.out.c_str());
  return 0;
}

// ---- uneven -------------------------------------------------------------------------------
struct UnevenArgs {
  ModelOptions model;
  std::string beta = "-20:20";
  double tau = 200.0;
};

int RunUneven(const UnevenArgs& a) {
  ModelOptions mo = a.model;
  if (mo.surface == "flat" && !mo.curve.empty()) mo.surface = "curve";
  const Resolved r = Resolve(mo, GainCase::kPhasePlane);
  UnevenOptions o;
  std::tie(o.beta_lo, o.beta_hi) = ParseRange("beta", a.beta);
  o.tau = a.tau;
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
    json j = Envelope(r.model, r.controller);
    j["tilts"] = s.tilts;
    j["tilt_enclosures"] = EnclosureListJson(s.tilt_enclosures);
    j["certified"] = s.certified;
    j["undecided"] = EnclosureListJson(s.undecided);
    j["alpha_s"] = s.alpha_s;
    j["holding_torque"] = s.holding_torque;
    j["rest_points"] = json::array();
    for (const RestPoint& p : s.rest_points) {
      j["rest_points"].push_back({{"beta", p.beta},
                                  {"enclosure", p.certified ? EnclosureJson(p.enclosure) : json(nullptr)},
                                  {"certified", p.certified},
                                  {"z", p.z},
                                  {"eigenvalues", ComplexListJson(p.eigenvalues)},
                                  {"stable", p.stable},
                                  {"simulated_deviation", p.simulated_deviation},
                                  {"simulation_confirms", p.simulation_confirms}});
    }
    j["rolling_condition"] = {{"max_abs", s.moving_condition_max},
                              {"holds", s.moving_condition_holds}};
    j["message"] = s.message;
    PrintJson(j);
    return 0;
  }
  std::printf("wip uneven: %s\n", s.message.c_str());
  for (const RestPoint& p : s.rest_points) {
    std::printf("  rest at beta = %+.8f (z = %+.3g): %s, simulation %s%s\n", p.beta, p.z,
                p.stable ? "stable" : "unstable", p.simulation_confirms ? "agrees" : "DISAGREES",
                p.certified ? "" : " (found by a scan, not certified)");
  }
  return 0;
}

}  // namespace

void RegisterPhaseCommands(CLI::App& app, Runner* runner) {
  {
    auto args = std::make_shared<UnevenArgs>();
    CLI::App* sub = app.add_subcommand("uneven", "where the stabilised pendulum can be held on a "
                                                 "curved path (--curve bumps:AMP,WAVENUMBER)");
    AddModelOptions(sub, &args->model);
    sub->add_option("--beta", args->beta, "wheel positions LO:HI")->capture_default_str();
    sub->add_option("--tau", args->tau, "shortest confirming simulation")->capture_default_str();
    sub->callback([runner, args] { *runner = [args] { return RunUneven(*args); }; });
  }
  {
    auto args = std::make_shared<EquilibriaArgs>();
    CLI::App* sub = app.add_subcommand("equilibria", "all equilibria, their types and folds");
    AddModelOptions(sub, &args->model);
    sub->add_option("--range", args->range, "search interval LO HI for alpha (default -pi pi)")
        ->expected(2);
    sub->add_option("--branch", args->branch, "soft ground: slip branch +1 or -1 (default both)");
    sub->callback([runner, args] { *runner = [args] { return RunEquilibria(*args); }; });
  }
  {
    auto args = std::make_shared<SeparatrixArgs>();
    CLI::App* sub = app.add_subcommand("separatrix", "the curves that bound the caught region");
    AddModelOptions(sub, &args->model);
    sub->add_option("--rtol", args->rtol, "tolerance of the manifold tracing")->capture_default_str();
    sub->add_option("--atol", args->atol)->capture_default_str();
    sub->callback([runner, args] { *runner = [args] { return RunSeparatrix(*args); }; });
  }
  {
    auto args = std::make_shared<BasinArgs>();
    CLI::App* sub = app.add_subcommand("basin", "classify a grid of initial states");
    AddModelOptions(sub, &args->model);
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
    sub->callback([runner, args] { *runner = [args] { return RunBasin(*args); }; });
  }
  {
    auto args = std::make_shared<SweepArgs>();
    CLI::App* sub = app.add_subcommand("sweep", "one-parameter continuation (bifurcation diagram)");
    AddModelOptions(sub, &args->model);
    sub->add_option("--param", args->param, AllowedNames(kParameterNames, " | "))->capture_default_str();
    sub->add_option("--from", args->options.from)->capture_default_str();
    sub->add_option("--to", args->options.to)->capture_default_str();
    sub->add_option("--steps", args->options.steps, "number of values, >= 2")->capture_default_str();
    sub->add_option("--quantity", args->quantity, AllowedNames(kSweepQuantityNames, " | "))
        ->capture_default_str();
    sub->add_option("--threads", args->options.threads, "0 = all cores")->capture_default_str();
    sub->callback([runner, args] { *runner = [args] { return RunSweep(*args); }; });
  }
}

}  // namespace wip::cli

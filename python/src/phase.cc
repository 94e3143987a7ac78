// equilibria (FindEquilibria, and the slip branches and blocked wheel on soft ground), separatrix
// (TraceSeparatrix), basin (Basin) and sweep (Sweep): the CLI's JSON fields, grids as NumPy arrays.
#include <cmath>
#include <fmt/format.h>

#include "bindings.h"
#include "wip/basin.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/separatrix.h"
#include "wip/model_choice.h"
#include "wip/soft.h"
#include "wip/soft_equilibria.h"
#include "wip/sweep.h"

namespace wip::python {
namespace {

py::dict EquilibriumDict(const Equilibrium& e, bool pid) {
  py::dict d;
  d["alpha"] = e.alpha;
  d["type"] = std::string(ToString(e.type));
  d["eigenvalues"] = ComplexList(e.eigenvalues);
  d["energy"] = e.energy;
  d["beta_ddot"] = e.beta_ddot;
  d["stationary_slope"] = e.stationary_slope;
  d["enclosure"] = EnclosurePair(e.enclosure);
  d["certified"] = e.certified;
  d["tangent"] = e.tangent;
  if (pid) d["A"] = e.A;
  return d;
}

py::list FoldList(const ThresholdFolds& folds) {
  py::list out;
  for (const auto& [name, list] : {std::pair{"k1", &folds.k1}, std::pair{"eps", &folds.eps}}) {
    for (const Fold& f : *list) {
      out.append(py::dict(py::arg("parameter") = name, py::arg("value") = f.parameter,
                          py::arg("alpha") = f.alpha));
    }
  }
  return out;
}

// Soft ground: the slip branches' equilibria (both, or `branch`), the blocked wheel and whether the
// branch fixed point is an equilibrium of the inclusion (the library's SoftEquilibria), as `wip
// equilibria --surface soft`.
py::dict SoftEquilibriaDict(const Model& model, const Controller& controller, int branch) {
  const bool pid = controller.is_pid();
  SoftEquilibriaSummary s;
  Released([&] {
    s = SoftEquilibria(model, controller, branch);
    return 0;
  });
  py::dict d;
  py::list equilibria, wheel;
  for (const auto& [b, e] : s.branches) {
    py::dict q = EquilibriumDict(e.equilibrium, pid);
    q["branch"] = b;
    q["virtual"] = e.is_virtual;
    equilibria.append(q);
  }
  for (const BlockedEquilibrium& e : s.blocked_wheel) {
    py::dict q;
    q["alpha"] = e.alpha;
    q["enclosure"] = EnclosurePair(e.enclosure);
    q["certified"] = e.certified;
    q["required_friction"] = e.required_friction;
    q["sticks"] = e.sticks;
    q["eigenvalues"] = ComplexList(e.eigenvalues);
    wheel.append(q);
  }
  d["equilibria"] = equilibria;
  d["blocked_wheel"] = wheel;
  const InclusionCheck& ic = s.branch_fixed_point;
  py::dict f;
  f["A_plus"] = ic.A_branch;
  f["slip_beta_ddot"] = ic.slip_beta_ddot;
  f["stick_alpha_ddot"] = ic.stick_alpha_ddot;
  f["f_over_nu"] = ic.f_over_nu;
  f["equilibrium_of_inclusion"] = ic.equilibrium_of_inclusion;
  f["stick_roots"] = ComplexList(ic.stick_roots);
  d["branch_fixed_point"] = f;
  d["k1_threshold"] = K1Threshold(model);
  d["folds"] = py::list();
  d["certified"] = s.certified;
  return d;
}

py::dict RunEquilibria(const Model& model, const Controller& controller,
                       const EquilibriaOptions& o, int branch,
    const std::optional<SiUnits>& si) {
  RequireEquilibriaOptionsUsed(model, branch);
  if (model.is_soft()) {
    py::dict d = SoftEquilibriaDict(model, controller, branch);
    if (si) d["si"] = JsonObject(front::EquilibriaSiBlock(*si, model, controller, K1Threshold(model), nullptr));
    return d;
  }
  EquilibriaSummary s;
  ThresholdFolds folds;
  Released([&] {
    s = FindEquilibria(model, controller, o);
    folds = FindThresholdFolds(model, controller.gains);
    return 0;
  });
  py::dict d;
  py::list equilibria;
  for (const Equilibrium& e : s.equilibria) equilibria.append(EquilibriumDict(e, controller.is_pid()));
  d["equilibria"] = equilibria;
  d["k1_threshold"] = K1Threshold(model);
  d["folds"] = FoldList(folds);
  d["certified"] = s.certified;
  d["undecided"] = EnclosureList(s.undecided);
  d["cells"] = s.cells;
  d["root_free_cells"] = s.root_free_cells;
  d["range"] = py::make_tuple(o.lo, o.hi);
  d["function_evaluations"] = s.function_evaluations;
  d["message"] = s.message;
  if (si) d["si"] = JsonObject(front::EquilibriaSiBlock(*si, model, controller, K1Threshold(model), &folds));
  return d;
}

py::dict RunSeparatrix(const Model& model, const Controller& controller, const SeparatrixOptions& o,
    const std::optional<SiUnits>& si) {
  const SeparatrixSummary s = Released([&] { return TraceSeparatrix(model, controller.gains, o); });
  py::dict d;
  d["kind"] = std::string(ToString(s.kind));
  d["saddles"] = s.saddles;
  d["center"] = s.center;
  d["level"] = s.level;
  d["area"] = s.area;
  d["area_trajectory"] = s.area_trajectory;
  d["alpha_dot_max"] = s.alpha_dot_max;
  d["alpha_range"] = py::make_tuple(s.alpha_range[0], s.alpha_range[1]);
  d["agreement"] = s.agreement;
  d["level_drift"] = s.level_drift;
  py::list loops;
  for (const SeparatrixLoop& l : s.loops) {
    py::dict q;
    q["saddle"] = l.saddle;
    q["level"] = l.level;
    q["closes"] = l.closes;
    q["turning_point"] = l.turning_point;
    q["area"] = l.area;
    q["alpha_dot_max"] = l.alpha_dot_max;
    q["closes_in_range"] = l.closes_in_range;
    q["bounds_region"] = l.bounds_region;
    loops.append(q);
  }
  d["loops"] = loops;
  d["note"] = "separatrices of the conservative flow (k2 = 0); k2 is ignored";
  d["message"] = s.message;
  d["curve"] = Points(s.curve);
  d["trajectory"] = Points(s.trajectory);
  if (si) d["si"] = JsonObject(front::SiBlock(*si, model, controller, s));
  return d;
}

py::dict RunBasin(const Model& model, const Controller& controller, const BasinOptions& o,
                  const py::object& progress,
    const std::optional<SiUnits>& si) {
  const BasinSummary s = Compute(progress, [&](const ProgressCallback& p) {
    return Basin(model, controller, o, p);
  });
  py::dict d;
  d["trajectories"] = s.fates.size();
  d["caught"] = s.caught;
  d["fell"] = s.fell;
  d["undecided"] = s.undecided;
  d["caught_fraction"] = s.caught_fraction;
  d["caught_area"] = s.caught_area;
  d["separatrix_area"] = s.separatrix_area;
  // The exact basin (None, the CLI's null, where it does not apply; exact_message says why).
  auto exact = [&](double v) { return s.exact ? py::object(py::float_(v)) : py::none(); };
  d["exact"] = s.exact;
  d["exact_area"] = exact(s.exact_area);
  d["exact_area_error"] = exact(s.exact_area_error);
  d["boundary_length"] = exact(s.boundary_length);
  d["grid_error_bound"] = exact(s.grid_error_bound);
  d["exact_message"] = s.exact_message;
  d["target_alpha"] = s.target_alpha;
  d["rhs_evaluations"] = s.rhs_evaluations;
  d["engine"] = std::string(ToString(s.engine));
  d["simd_target"] = s.engine == Engine::kSimd ? py::object(py::str(s.simd_target)) : py::none();
  d["lanes"] = s.lanes;
  d["message"] = s.message;
  d["alphas"] = Array(s.alphas);
  d["alpha_dots"] = Array(s.alpha_dots);
  // fates[row, column]: row = alpha' index, column = alpha index; values wip.Fate's (caught 0,
  // fell 1, undecided 2).
  d["fates"] = Grid<std::int8_t>(s.fates, s.alpha_dots.size(), s.alphas.size());
  if (si) d["si"] = JsonObject(front::SiBlock(*si, model, controller, s, o));
  return d;
}

py::dict SweepRowDict(const SweepRow& row, SweepQuantity q) {
  py::dict d;
  d["value"] = row.value;
  if (q == SweepQuantity::kEquilibria) {
    py::list list;
    for (const Equilibrium& e : row.equilibria) {
      list.append(py::dict(py::arg("alpha") = e.alpha, py::arg("type") = std::string(ToString(e.type)),
                           py::arg("energy") = e.energy, py::arg("beta_ddot") = e.beta_ddot,
                           py::arg("tangent") = e.tangent));
    }
    d["equilibria"] = list;
  } else if (q == SweepQuantity::kArea) {
    const bool found = row.kind != SeparatrixKind::kNone;  // no separatrix: None, not zeros
    auto value = [&](double v) { return found ? py::object(py::float_(v)) : py::none(); };
    d["kind"] = std::string(ToString(row.kind));
    d["area"] = value(row.area);
    d["level"] = value(row.level);
    d["alpha_dot_max"] = value(row.alpha_dot_max);
    d["n_equilibria"] = row.equilibria.size();
  } else {
    d["k1_threshold"] = row.k1_threshold;
    d["k1_fold"] = row.has_k1_fold ? py::object(py::float_(row.k1_fold)) : py::none();
    d["eps_max"] = row.has_eps_max ? py::object(py::float_(row.eps_max)) : py::none();
  }
  return d;
}

py::dict RunSweep(const Model& model, const Controller& controller, const SweepOptions& o,
                  const py::object& progress,
    const std::optional<SiUnits>& si) {
  const SweepSummary s = Compute(progress, [&](const ProgressCallback& p) {
    return Sweep(model, controller, o, p);
  });
  py::dict d;
  d["param"] = std::string(ToString(o.parameter));
  d["quantity"] = std::string(ToString(o.quantity));
  py::list rows, folds;
  std::vector<double> values;
  for (const SweepRow& row : s.rows) {
    rows.append(SweepRowDict(row, o.quantity));
    values.push_back(row.value);
  }
  for (const Fold& f : s.folds) folds.append(py::dict(py::arg("value") = f.parameter, py::arg("alpha") = f.alpha));
  d["rows"] = rows;
  d["folds"] = folds;
  d["values"] = Array(values);
  d["message"] = s.message;
  if (si) d["si"] = JsonObject(front::SiBlock(*si, model, controller, s, o.parameter, o.quantity));
  return d;
}

}  // namespace

void BindPhase(py::module_& m) {
  py::class_<EquilibriaOptions>(m, "EquilibriaOptions", "wip::EquilibriaOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("lo", &EquilibriaOptions::lo)
      .def_readwrite("hi", &EquilibriaOptions::hi)
      // The embedded CertifyOptions' fields, under the keywords they always had.
      .def_property(
          "initial_grid", [](const EquilibriaOptions& o) { return o.certify.initial_grid; },
          [](EquilibriaOptions& o, int v) { o.certify.initial_grid = v; })
      .def_property(
          "min_cell", [](const EquilibriaOptions& o) { return o.certify.min_cell; },
          [](EquilibriaOptions& o, double v) { o.certify.min_cell = v; })
      .def_property(
          "max_cells", [](const EquilibriaOptions& o) { return o.certify.max_cells; },
          [](EquilibriaOptions& o, long v) { o.certify.max_cells = v; })
      .def_readwrite("phi", &EquilibriaOptions::phi);
  py::class_<SeparatrixOptions>(m, "SeparatrixOptions", "wip::SeparatrixOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("lo", &SeparatrixOptions::lo)
      .def_readwrite("hi", &SeparatrixOptions::hi)
      .def_readwrite("search_limit", &SeparatrixOptions::search_limit)
      .def_readwrite("curve_points", &SeparatrixOptions::curve_points)
      .def_readwrite("manifold_offset", &SeparatrixOptions::manifold_offset)
      .def_readwrite("rtol", &SeparatrixOptions::rtol)
      .def_readwrite("atol", &SeparatrixOptions::atol)
      .def_readwrite("sample_spacing", &SeparatrixOptions::sample_spacing);
  py::class_<FateOptions>(m, "FateOptions", "wip::FateOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("tau_end", &FateOptions::tau_end)
      .def_readwrite("rtol", &FateOptions::rtol)
      .def_readwrite("atol", &FateOptions::atol)
      .def_readwrite("fall_angle", &FateOptions::fall_angle)
      .def_readwrite("caught_radius", &FateOptions::caught_radius)
      .def_readwrite("target_alpha", &FateOptions::target_alpha);
  py::class_<BasinOptions>(m, "BasinOptions", "wip::BasinOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("alpha_points", &BasinOptions::alpha_points)
      .def_readwrite("alpha_dot_points", &BasinOptions::alpha_dot_points)
      .def_readwrite("alpha_lo", &BasinOptions::alpha_lo)
      .def_readwrite("alpha_hi", &BasinOptions::alpha_hi)
      .def_readwrite("alpha_dot_lo", &BasinOptions::alpha_dot_lo)
      .def_readwrite("alpha_dot_hi", &BasinOptions::alpha_dot_hi)
      .def_readwrite("fate", &BasinOptions::fate)
      .def_readwrite("threads", &BasinOptions::threads)
      .def_readwrite("exact", &BasinOptions::exact)
      .def_readwrite("engine", &BasinOptions::engine);
  py::class_<SweepOptions>(m, "SweepOptions", "wip::SweepOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("parameter", &SweepOptions::parameter)
      .def_readwrite("from_", &SweepOptions::from)
      .def_readwrite("to", &SweepOptions::to)
      .def_readwrite("steps", &SweepOptions::steps)
      .def_readwrite("quantity", &SweepOptions::quantity)
      .def_readwrite("threads", &SweepOptions::threads);
  m.def("equilibria", &RunEquilibria, py::arg("model"), py::arg("controller"), py::arg("options"),
        py::arg("branch"), py::arg("si") = py::none());
  m.def("separatrix", &RunSeparatrix, py::arg("model"), py::arg("controller"), py::arg("options"), py::arg("si") = py::none());
  m.def("basin", &RunBasin, py::arg("model"), py::arg("controller"), py::arg("options"),
        py::arg("progress"), py::arg("si") = py::none());
  m.def("sweep", &RunSweep, py::arg("model"), py::arg("controller"), py::arg("options"),
        py::arg("progress"), py::arg("si") = py::none());
}

}  // namespace wip::python

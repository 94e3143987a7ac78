// rh (Linearize, RouthHurwitz, PidStabilityConditions: what `wip rh` reports), stability_map
// (StabilityMap) and tune (Tune): the CLI's JSON fields, the map's grids as NumPy arrays.
#include "bindings.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/linearize.h"
#include "wip/parse.h"
#include "wip/routh_hurwitz.h"
#include "wip/stability_map.h"
#include "wip/tuning.h"

namespace wip::python {
namespace {

py::dict GainsDict(const Gains& g) {
  return py::dict(py::arg("k1") = g.k1, py::arg("k2") = g.k2, py::arg("k3") = g.k3,
                  py::arg("h0") = g.h0);
}

py::dict RunRh(const Model& model, const Controller& controller,
    const std::optional<SiUnits>& si) {
  Linearization l;
  RouthResult routh;
  PidConditions pc;
  Released([&] {
    l = Linearize(model, controller);
    if (!l.found) return 0;
    routh = RouthHurwitz(l.coefficients);
    pc = PidStabilityConditions(model, controller.gains);
    return 0;
  });
  if (!l.found) throw invalid_argument("k1", "no equilibrium to linearise about: " + l.message);
  const bool closed_form_applies = model.eps() == 0.0 && controller.is_pid() &&
                                   !controller.torque_limit;
  py::dict d;
  d["s"] = pc.s;
  d["equilibrium"] = py::dict(py::arg("alpha") = l.alpha, py::arg("A") = l.A,
                              py::arg("beta_ddot") = l.beta_ddot);
  d["coefficients"] = Array(l.coefficients);
  d["roots"] = ComplexList(l.roots);
  d["spectral_abscissa"] = l.spectral_abscissa;
  d["damping_ratio"] = l.damping_ratio;
  d["jacobian"] = l.jacobian;
  d["hurwitz"] = routh.hurwitz;
  d["routh_array"] = routh.array;
  d["sign_changes"] = routh.sign_changes;
  d["exceptional"] = py::dict(py::arg("zero_first_element") = routh.zero_first_element,
                              py::arg("zero_row") = routh.zero_row, py::arg("note") = routh.note);
  py::dict c;
  c["k2_positive"] = pc.k2_positive;
  c["k1_above_min"] = pc.k1_above_min;
  c["k3_positive"] = pc.k3_positive;
  c["k3_below_max"] = pc.k3_below_max;
  c["closed_form_applies"] = closed_form_applies;
  c["closed_form_hurwitz"] = pc.hurwitz;
  d["conditions"] = c;
  d["k1_min"] = pc.k1_min;
  d["k3_max"] = pc.k3_max;
  d["paper_condition"] = py::dict(py::arg("holds") = pc.paper_condition,
                                  py::arg("k3_max") = pc.paper_k3_max,
                                  py::arg("agrees_with_exact") = pc.paper_agrees,
                                  py::arg("statement") = "s k1 > zeta/2 + 1 and 0 < k3 < k2 s");
  d["wheel_holding"] = py::dict(py::arg("torque") = l.holding_torque,
                                py::arg("alpha") = l.holding_alpha, py::arg("h0") = l.holding_h0);
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, l, pc));
  return d;
}

py::dict AxisDict(const MapAxis& a) {
  return py::dict(py::arg("param") = std::string(ToString(a.parameter)), py::arg("lo") = a.lo,
                  py::arg("hi") = a.hi, py::arg("n") = a.points);
}

py::dict RunMap(const Model& model, const Controller& controller, const MapOptions& o,
                const py::object& progress,
    const std::optional<SiUnits>& si) {
  const MapSummary s = Compute(progress, [&](const ProgressCallback& p) {
    return StabilityMap(model, controller, o, p);
  });
  const size_t nx = s.xs.size(), ny = s.ys.size();
  py::dict d;
  d["points"] = s.spectral_abscissa.size();
  d["stable_fraction"] = s.stable_fraction;
  d["rhs_evaluations"] = s.rhs_evaluations;
  d["basin_exact_points"] = s.basin_exact_points;
  d["x"] = AxisDict(o.x);
  d["y"] = AxisDict(o.y);
  d["metric"] = std::string(ToString(o.metric));
  d["boundary"] = Points(s.boundary);
  d["message"] = s.message;
  d["xs"] = Array(s.xs);
  d["ys"] = Array(s.ys);
  // Grids indexed [iy, ix]: y down the rows, x along them (matplotlib's pcolormesh(xs, ys, grid)).
  d["spectral_abscissa"] = Grid<double>(s.spectral_abscissa, ny, nx);
  d["hurwitz"] = Grid<bool>(s.hurwitz, ny, nx);
  d["basin_area"] = s.basin_area.empty() ? py::object(py::none())
                                         : py::object(Grid<double>(s.basin_area, ny, nx));
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, s, o));
  return d;
}

py::dict RunTune(const Model& model, const Controller& controller, const TuneOptions& o,
                 const py::object& progress,
    const std::optional<SiUnits>& si) {
  const TuneSummary s = Compute(progress, [&](const ProgressCallback& p) {
    return Tune(model, controller, o, p);
  });
  py::dict d;
  d["objective_name"] = std::string(ToString(o.objective));
  d["gains"] = GainsDict(s.gains);
  d["objective"] = s.objective;
  d["paper_objective"] = s.paper_objective;
  d["paper_feasible"] = s.paper_feasible;
  d["feasible"] = s.feasible;
  d["status"] = std::string(ToString(s.status));
  d["evaluations"] = s.evaluations;
  d["termination"] = std::string(ToString(s.termination));
  d["seed"] = o.seed;
  if (o.objective == TuneObjective::kBasin) d["basin_caught_area"] = s.basin_caught_area;
  d["message"] = s.message;
  py::list history;
  for (const TuneEvaluation& e : s.history) {
    py::dict h;
    h["index"] = e.index;
    h["phase"] = std::string(ToString(e.phase));
    h["gains"] = GainsDict(e.gains);
    h["objective"] = e.objective;
    h["constraint"] = e.constraint;
    h["feasible"] = e.feasible;
    h["failed"] = e.failed;
    h["note"] = e.note;
    history.append(h);
  }
  d["history"] = history;
  if (si) d["si"] = JsonTree(front::TuneSiBlock(*si, model, controller, s));
  return d;
}

}  // namespace

void BindPid(py::module_& m) {
  py::class_<MapAxis>(m, "MapAxis", "one axis of a stability map: NAME:LO:HI:N")
      .def(py::init([](Parameter p, double lo, double hi, int points) { return MapAxis{p, lo, hi, points}; }),
           py::arg("parameter"), py::arg("lo"), py::arg("hi"), py::arg("points"))
      .def_static("parse", &ParseMapAxis, py::arg("field"), py::arg("spec"))
      .def_readwrite("parameter", &MapAxis::parameter)
      .def_readwrite("lo", &MapAxis::lo)
      .def_readwrite("hi", &MapAxis::hi)
      .def_readwrite("points", &MapAxis::points);
  py::class_<MapOptions>(m, "MapOptions", "wip::MapOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("x", &MapOptions::x)
      .def_readwrite("y", &MapOptions::y)
      .def_readwrite("metric", &MapOptions::metric)
      .def_readwrite("threads", &MapOptions::threads)
      .def_readwrite("basin", &MapOptions::basin)
      .def_readwrite("trace_boundary", &MapOptions::trace_boundary);
  py::class_<GainBound>(m, "GainBound", "a tuning bound: NAME:LO:HI")
      .def(py::init([](Parameter g, double lo, double hi) { return GainBound{g, lo, hi}; }),
           py::arg("gain"), py::arg("lo"), py::arg("hi"))
      .def_static("parse", &ParseGainBound, py::arg("spec"))
      .def_readwrite("gain", &GainBound::gain)
      .def_readwrite("lo", &GainBound::lo)
      .def_readwrite("hi", &GainBound::hi);
  py::class_<TuneOptions>(m, "TuneOptions", "wip::TuneOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("objective", &TuneOptions::objective)
      .def_readwrite("bounds", &TuneOptions::bounds)
      .def_readwrite("seed", &TuneOptions::seed)
      .def_readwrite("global_evaluations", &TuneOptions::global_evaluations)
      .def_readwrite("local_evaluations", &TuneOptions::local_evaluations)
      .def_readwrite("damping_floor", &TuneOptions::damping_floor)
      .def_readwrite("hurwitz_margin", &TuneOptions::hurwitz_margin)
      .def_readwrite("initial_tilts", &TuneOptions::initial_tilts)
      .def_readwrite("ise_tau", &TuneOptions::ise_tau)
      .def_readwrite("zeta_spread", &TuneOptions::zeta_spread)
      .def_readwrite("rho_spread", &TuneOptions::rho_spread)
      .def_readwrite("eps_max", &TuneOptions::eps_max)
      .def_readwrite("robust_ise", &TuneOptions::robust_ise);
  m.def("rh", &RunRh, py::arg("model"), py::arg("controller"), py::arg("si") = py::none());
  m.def("stability_map", &RunMap, py::arg("model"), py::arg("controller"), py::arg("options"),
        py::arg("progress"), py::arg("si") = py::none());
  m.def("tune", &RunTune, py::arg("model"), py::arg("controller"), py::arg("options"),
        py::arg("progress"), py::arg("si") = py::none());
  m.def("parse_parameter", &ParseParameter, py::arg("field"), py::arg("name"));
  m.def("parse_range", &ParseRange, py::arg("field"), py::arg("text"));
  m.def("parse_grid", &ParseGrid, py::arg("field"), py::arg("text"), py::arg("max_side"));
}

}  // namespace wip::python

// rh (Linearize, RouthHurwitz, PidStabilityConditions: what `wip rh` reports), stability_map
// (StabilityMap) and tune (Tune): front's documents walked into dicts, the map's grids as NumPy
// arrays.
#include <cmath>

#include "bindings.h"
#include "wip/digital.h"
#include "wip/model_choice.h"
#include "wip/enum_names.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/linearize.h"
#include "wip/margins.h"
#include "wip/parse.h"
#include "wip/routh_hurwitz.h"
#include "wip/stability_map.h"
#include "wip/tuning.h"

namespace wip::python {

DigitalController DigitalFromKeywords(std::optional<double> sample_period, std::optional<double> delay,
                                      std::optional<double> delay_fraction,
                                      std::optional<std::string> derivative,
                                      std::optional<double> derivative_filter,
                                      std::optional<std::string> anti_windup,
                                      const std::optional<std::string>& params) {
  DigitalChoice given;
  given.sample_period = sample_period;
  given.delay = delay;
  given.delay_fraction = delay_fraction;
  if (derivative) given.derivative = ValueIn(kDerivativeSourceNames, "derivative", *derivative);
  given.derivative_filter = derivative_filter;
  if (anti_windup) given.anti_windup = ValueIn(kAntiWindupNames, "anti_windup", *anti_windup);
  DigitalController::Of(given).Validate();  // a bad keyword is named before the file's values
  const DigitalController digital =
      DigitalController::Of(params ? DigitalOverRobotFile(given, *params) : given);
  digital.Validate();
  return digital;
}

namespace {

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
  py::dict d = JsonDict(front::RhJson(l, routh, pc, closed_form_applies));
  d["coefficients"] = Array(l.coefficients);  // as a NumPy array
  d["damping_ratio"] = l.damping_ratio;
  d["jacobian"] = l.jacobian;
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, l, pc));
  return d;
}

// digital (AnalyseDigital: what `wip digital` reports), the controller options by name as the CLI's.
py::dict RunDigital(const Model& model, const Controller& controller,
                    std::optional<double> sample_period, std::optional<double> delay,
                    std::optional<double> delay_fraction, std::optional<std::string> derivative,
                    std::optional<double> derivative_filter, std::optional<std::string> anti_windup,
                    std::optional<std::string> params, const std::optional<SiUnits>& si) {
  const DigitalController digital = DigitalFromKeywords(
      sample_period, delay, delay_fraction, derivative, derivative_filter, anti_windup, params);
  const DigitalSummary s = Released([&] { return AnalyseDigital(model, controller, digital); });
  py::dict d = JsonDict(front::DigitalJson(s));
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, s));
  return d;
}

// margins (AnalyseMargins: what `wip margins` reports), the controller keywords as digital's, and
// the frequency response (the CLI's --out) as NumPy arrays under "response".
py::dict RunMargins(const Model& model, const Controller& controller,
                    std::optional<double> sample_period, std::optional<double> delay,
                    std::optional<double> delay_fraction, std::optional<std::string> derivative,
                    std::optional<double> derivative_filter, std::optional<std::string> anti_windup,
                    std::optional<std::string> params, const std::optional<SiUnits>& si) {
  const DigitalController digital = DigitalFromKeywords(
      sample_period, delay, delay_fraction, derivative, derivative_filter, anti_windup, params);
  std::vector<ResponsePoint> response;
  const LoopMargins m = Released([&] {
    LoopMargins r = AnalyseMargins(model, controller, digital);
    response = FrequencyResponse(r);  // the CLI's --out rows
    return r;
  });
  py::dict d = JsonDict(front::MarginsJson(m));
  std::vector<double> cols[6];
  for (const ResponsePoint& q : response) {
    const double row[6] = {q.omega, q.magnitude, q.magnitude_db, q.phase_deg, q.re, q.im};
    for (int i = 0; i < 6; ++i) cols[i].push_back(row[i]);
  }
  py::dict r;
  const char* names[6] = {"omega", "magnitude", "magnitude_db", "phase_deg", "re", "im"};
  for (int i = 0; i < 6; ++i) r[names[i]] = Array(cols[i]);
  d["response"] = r;
  if (si) d["si"] = JsonTree(front::SiJson(*si, model, controller));
  return d;
}

// map, the controller keywords as digital's; where no metric is given, a digital loop's map has
// the spectral radius (the CLI's rule).
py::dict RunMap(const Model& model, const Controller& controller, MapOptions o,
                const py::object& progress, bool metric_given, std::optional<double> sample_period,
                std::optional<double> delay, std::optional<double> delay_fraction,
                std::optional<std::string> derivative, std::optional<double> derivative_filter,
                std::optional<std::string> anti_windup, std::optional<std::string> params,
                const std::optional<SiUnits>& si) {
  o.digital = DigitalFromKeywords(sample_period, delay, delay_fraction, derivative,
                                  derivative_filter, anti_windup, params);
  if (!metric_given && o.Digital()) o.metric = MapMetric::kSpectralRadius;
  const MapSummary s = Compute(progress, [&](const ProgressCallback& p) {
    return StabilityMap(model, controller, o, p);
  });
  const size_t nx = s.xs.size(), ny = s.ys.size();
  py::dict d = JsonDict(front::MapJson(s, o));
  d["boundary"] = Points(s.boundary);  // as a NumPy array
  d["message"] = s.message;
  d["xs"] = Array(s.xs);
  d["ys"] = Array(s.ys);
  // Grids indexed [iy, ix]: y down the rows, x along them (matplotlib's pcolormesh(xs, ys, grid)).
  if (s.digital) {  // the digital loop's grids; the continuous ones are empty then
    d["spectral_radius"] = Grid<double>(s.spectral_radius, ny, nx);
    d["radius_excess"] = Grid<double>(s.radius_excess, ny, nx);
    d["growth_rate"] = Grid<double>(s.growth_rate, ny, nx);
    d["schur"] = Grid<bool>(s.schur, ny, nx);
    d["spectral_abscissa"] = py::none();
    d["hurwitz"] = py::none();
  } else {
    d["spectral_abscissa"] = Grid<double>(s.spectral_abscissa, ny, nx);
    d["hurwitz"] = Grid<bool>(s.hurwitz, ny, nx);
  }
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
  py::dict d = JsonDict(front::TuneJson(s, o));
  d["message"] = s.message;
  py::list history;  // every evaluation (the CLI writes them to --history's CSV)
  for (const TuneEvaluation& e : s.history) history.append(JsonTree(front::ToJson(e)));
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
  m.def("digital", &RunDigital, py::arg("model"), py::arg("controller"), py::arg("sample_period"),
        py::arg("delay"), py::arg("delay_fraction"), py::arg("derivative"),
        py::arg("derivative_filter"), py::arg("anti_windup"), py::arg("params") = py::none(),
        py::arg("si") = py::none());
  m.def("margins", &RunMargins, py::arg("model"), py::arg("controller"), py::arg("sample_period"),
        py::arg("delay"), py::arg("delay_fraction"), py::arg("derivative"),
        py::arg("derivative_filter"), py::arg("anti_windup"), py::arg("params") = py::none(),
        py::arg("si") = py::none());
  m.def("stability_map", &RunMap, py::arg("model"), py::arg("controller"), py::arg("options"),
        py::arg("progress"), py::arg("metric_given") = true, py::arg("sample_period") = py::none(), py::arg("delay") = py::none(),
        py::arg("delay_fraction") = py::none(), py::arg("derivative") = py::none(),
        py::arg("derivative_filter") = py::none(), py::arg("anti_windup") = py::none(),
        py::arg("params") = py::none(), py::arg("si") = py::none());
  m.def("tune", &RunTune, py::arg("model"), py::arg("controller"), py::arg("options"),
        py::arg("progress"), py::arg("si") = py::none());
  m.def("parse_parameter", &ParseParameter, py::arg("field"), py::arg("name"));
  m.def("parse_range", &ParseRange, py::arg("field"), py::arg("text"));
  m.def("parse_grid", &ParseGrid, py::arg("field"), py::arg("text"), py::arg("max_side"));
}

}  // namespace wip::python

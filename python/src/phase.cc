// equilibria (FindEquilibria, and the slip branches and blocked wheel on soft ground), separatrix
// (TraceSeparatrix), basin (Basin) and sweep (Sweep): front's documents walked into dicts, grids as
// NumPy arrays.
#include <cmath>
#include <fmt/format.h>

#include "bindings.h"
#include "wip/basin.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/front/json.h"
#include "wip/separatrix.h"
#include "wip/model_choice.h"
#include "wip/soft_equilibria.h"
#include "wip/sweep.h"

namespace wip::python {
namespace {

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
  return JsonDict(front::SoftEquilibriaJson(s, pid, K1Threshold(model)));
}

py::dict RunEquilibria(const Model& model, const Controller& controller,
                       const EquilibriaOptions& o, int branch,
    const std::optional<SiUnits>& si) {
  RequireEquilibriaOptionsUsed(model, branch);
  if (model.is_soft()) {
    py::dict d = SoftEquilibriaDict(model, controller, branch);
    if (si) d["si"] = JsonTree(front::EquilibriaSiBlock(*si, model, controller, K1Threshold(model), nullptr));
    return d;
  }
  EquilibriaSummary s;
  ThresholdFolds folds;
  Released([&] {
    s = FindEquilibria(model, controller, o);
    folds = FindThresholdFolds(model, controller.gains);
    return 0;
  });
  py::dict d = JsonDict(front::EquilibriaJson(s, controller.is_pid(), K1Threshold(model), folds, o));
  d["function_evaluations"] = s.function_evaluations;
  d["message"] = s.message;
  if (si) d["si"] = JsonTree(front::EquilibriaSiBlock(*si, model, controller, K1Threshold(model), &folds));
  return d;
}

py::dict RunSeparatrix(const Model& model, const Controller& controller, const SeparatrixOptions& o,
    const std::optional<SiUnits>& si) {
  RequireIdealTorque(controller, "separatrix");  // as the CLI: no motor here
  const SeparatrixSummary s = Released([&] { return TraceSeparatrix(model, controller.gains, o); });
  py::dict d = JsonDict(front::SeparatrixJson(s));
  d["curve"] = Points(s.curve);
  d["trajectory"] = Points(s.trajectory);
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, s));
  return d;
}

py::dict RunBasin(const Model& model, const Controller& controller, BasinOptions o,
                  const py::object& progress, std::optional<double> sample_period,
                  std::optional<double> delay, std::optional<double> delay_fraction,
                  std::optional<std::string> derivative, std::optional<double> derivative_filter,
                  std::optional<std::string> anti_windup, std::optional<std::string> params,
                  const std::optional<SiUnits>& si) {
  o.digital = DigitalFromKeywords(sample_period, delay, delay_fraction, derivative,
                                  derivative_filter, anti_windup, params);
  const BasinSummary s = Compute(progress, [&](const ProgressCallback& p) {
    return Basin(model, controller, o, p);
  });
  py::dict d = JsonDict(front::ToJson(s));
  d["controller"] = JsonTree(front::ToJson(o.digital));  // the CLI's model echo's "controller"
  d["message"] = s.message;
  d["exact_message"] = SpelledText(s.exact_message, MentionText);  // the fields it names, as keywords
  d["alphas"] = Array(s.alphas);
  d["alpha_dots"] = Array(s.alpha_dots);
  // fates[row, column]: row = alpha' index, column = alpha index; values wip.Fate's (caught 0,
  // fell 1, undecided 2).
  d["fates"] = Grid<std::int8_t>(s.fates, s.alpha_dots.size(), s.alphas.size());
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, s, o));
  return d;
}

py::dict RunSweep(const Model& model, const Controller& controller, SweepOptions o,
                  const py::object& progress, std::optional<double> sample_period,
                  std::optional<double> delay, std::optional<double> delay_fraction,
                  std::optional<std::string> derivative, std::optional<double> derivative_filter,
                  std::optional<std::string> anti_windup, std::optional<std::string> params,
                  const std::optional<SiUnits>& si) {
  o.digital = DigitalFromKeywords(sample_period, delay, delay_fraction, derivative,
                                  derivative_filter, anti_windup, params);
  const SweepSummary s = Compute(progress, [&](const ProgressCallback& p) {
    return Sweep(model, controller, o, p);
  });
  py::dict d = JsonDict(front::SweepJson(s, o));
  std::vector<double> values;  // the swept values as a NumPy array
  for (const SweepRow& row : s.rows) values.push_back(row.value);
  d["values"] = Array(values);
  d["message"] = s.message;
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, s, o.parameter, o.quantity));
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
        py::arg("progress"), py::arg("sample_period") = py::none(), py::arg("delay") = py::none(),
        py::arg("delay_fraction") = py::none(), py::arg("derivative") = py::none(),
        py::arg("derivative_filter") = py::none(), py::arg("anti_windup") = py::none(),
        py::arg("params") = py::none(), py::arg("si") = py::none());
  m.def("sweep", &RunSweep, py::arg("model"), py::arg("controller"), py::arg("options"),
        py::arg("progress"), py::arg("sample_period") = py::none(), py::arg("delay") = py::none(),
        py::arg("delay_fraction") = py::none(), py::arg("derivative") = py::none(),
        py::arg("derivative_filter") = py::none(), py::arg("anti_windup") = py::none(),
        py::arg("params") = py::none(), py::arg("si") = py::none());
}

}  // namespace wip::python

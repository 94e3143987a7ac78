// continue_branch (Continue, continuation.h): a branch of equilibria, a fold or Hopf curve, or a
// branch of cycles, with its special points: front's document of it (`wip continue --json`) walked
// into a dict, the branch's columns also as NumPy arrays.
#include <string>

#include "bindings.h"
#include "wip/continuation.h"
#include "wip/front/json.h"
#include "wip/parameter.h"

namespace wip::python {
namespace {

py::dict RunContinue(const Model& model, const Controller& controller,
                     const ContinuationOptions& options,
    const std::optional<SiUnits>& si) {
  RequireIdealTorque(controller, "continue_branch");  // as the CLI: no motor here
  const Branch b = Released([&] { return Continue(model, controller.gains, options); });
  py::dict d = JsonDict(front::ToJson(b));
  std::vector<double> parameter, parameter2, alpha;
  for (const ContinuationPoint& p : b.points) {
    parameter.push_back(p.parameter);
    if (p.parameter2) parameter2.push_back(*p.parameter2);
    alpha.push_back(p.alpha);
  }
  // The columns for plotting (not in the CLI's JSON): the parameter(s) and alpha along the branch.
  d["parameter_values"] = Array(parameter);
  if (b.parameter2) d["parameter2_values"] = Array(parameter2);
  d["alpha_values"] = Array(alpha);
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, b));
  return d;
}

}  // namespace

void BindContinuation(py::module_& m) {
  py::class_<ContinuationOptions>(m, "ContinuationOptions")
      .def(py::init<>())
      .def_readwrite("parameter", &ContinuationOptions::parameter)
      .def_readwrite("from_", &ContinuationOptions::from)
      .def_readwrite("to", &ContinuationOptions::to)
      .def_readwrite("parameter2", &ContinuationOptions::parameter2)
      .def_readwrite("from2", &ContinuationOptions::from2)
      .def_readwrite("to2", &ContinuationOptions::to2)
      .def_readwrite("start", &ContinuationOptions::start)
      .def_readwrite("alpha", &ContinuationOptions::alpha)
      .def_readwrite("max_step", &ContinuationOptions::max_step)
      .def_readwrite("min_step", &ContinuationOptions::min_step)
      .def_readwrite("max_points", &ContinuationOptions::max_points)
      .def_readwrite("rtol", &ContinuationOptions::rtol);
  m.def("continue_branch", &RunContinue, py::arg("model"), py::arg("controller"),
        py::arg("options"), py::arg("si") = py::none());
}

}  // namespace wip::python

// continue_branch (Continue, continuation.h): a branch of equilibria, a fold or Hopf curve, or a
// branch of cycles, with its special points, as `wip continue --json` prints them; the branch's columns also as NumPy arrays.
#include <string>

#include "bindings.h"
#include "wip/continuation.h"
#include "wip/front/json.h"
#include "wip/parameter.h"

namespace wip::python {
namespace {

// One point as the CLI's JSON writes it: the parameter(s) under their names, alpha, A, type,
// eigenvalues, and the first Lyapunov coefficient where there is one.
py::dict PointDict(const Branch& b, const ContinuationPoint& p) {
  py::dict d;
  d[py::str(std::string(ToString(b.parameter)))] = p.parameter;
  if (b.parameter2) d[py::str(std::string(ToString(*b.parameter2)))] = *p.parameter2;
  d["alpha"] = p.alpha;
  d["A"] = p.A;
  d["type"] = std::string(PointType(b, p));
  d["eigenvalues"] = ComplexList(p.eigenvalues);
  if (p.lyapunov_coefficient) d["lyapunov_coefficient"] = *p.lyapunov_coefficient;
  if (p.period) d["period"] = *p.period;
  if (p.dwell) d["dwell"] = *p.dwell;
  if (p.amplitude) {
    py::dict a;
    a["alpha"] = p.amplitude->alpha;
    a["beta_dot"] = p.amplitude->beta_dot;
    d["amplitude"] = a;
  }
  if (b.curve == CurveKind::kCycles || b.curve == CurveKind::kStickSlip) {
    d["multipliers"] = ComplexList(p.multipliers);
    d["stable"] = p.stable;
  }
  return d;
}

py::dict SpecialDict(const Branch& b, const SpecialPoint& s) {
  py::dict d = PointDict(b, s.point);
  if (d.contains("lyapunov_coefficient")) PyDict_DelItemString(d.ptr(), "lyapunov_coefficient");
  d["kind"] = std::string(ToString(s.kind));
  if (s.lyapunov_coefficient) d["lyapunov_coefficient"] = *s.lyapunov_coefficient;
  if (s.frequency) d["frequency"] = *s.frequency;
  d["note"] = s.note;
  return d;
}

py::dict RunContinue(const Model& model, const Controller& controller,
                     const ContinuationOptions& options,
    const std::optional<SiUnits>& si) {
  const Branch b = Released([&] { return Continue(model, controller.gains, options); });
  py::dict d;
  d["curve"] = std::string(ToString(b.curve));
  py::list branch, special;
  std::vector<double> parameter, parameter2, alpha;
  for (const ContinuationPoint& p : b.points) {
    branch.append(PointDict(b, p));
    parameter.push_back(p.parameter);
    if (p.parameter2) parameter2.push_back(*p.parameter2);
    alpha.push_back(p.alpha);
  }
  for (const SpecialPoint& s : b.special_points) special.append(SpecialDict(b, s));
  d["branch"] = branch;
  d["special_points"] = special;
  d["lyapunov_normalisation"] = std::string(kLyapunovNormalisation);
  d["rejected_neutral_saddles"] = b.rejected_neutral_saddles;
  d["message"] = b.message;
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

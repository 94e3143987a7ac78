// The wip Python module's C++ side (_wip): shared helpers of the binding files, one per topic
// (module.cc: errors and enums; model.cc: Model, Controller and the CLI's model options;
// simulate.cc; phase.cc: equilibria, separatrix, basin, sweep; pid.cc: rh, map, tune;
// continuation.cc: continue_branch).
// A result is front's document of it (the CLI's `--json`, less the model echo) walked into a dict
// (JsonDict), plus what is Python's alone: NumPy arrays for the grids and trajectories, the
// message; python/wip/__init__.py wraps the dicts in summary objects.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json_fwd.hpp>

#include "wip/digital.h"
#include "wip/parallel.h"
#include "wip/si.h"

#include "wip/field_mention.h"

namespace wip::python {

namespace py = pybind11;

void BindEnums(py::module_& m);
void BindModel(py::module_& m);
void BindSimulate(py::module_& m);
void BindPhase(py::module_& m);
void BindPid(py::module_& m);
void BindContinuation(py::module_& m);
void BindIdentify(py::module_& m);

// A JSON document of front/ (wip/front/json.h) walked into Python objects, not through text:
// object -> dict (its keys in the document's order, alphabetical), array -> list, integer -> int,
// number -> float, bool, string -> str, and null -> None, as are NaN and the infinities, which
// the CLI's JSON writes null.
// A mention in a library message (field_mention.h) spelled for Python: a field as its keyword
// assigned its value ("surface='flat' or 'incline'", from_=X), an analysis as the module's call
// ("wip.cycle()"; one the module lacks as the CLI's subcommand).
std::string MentionText(const Mention& mention);

// The digital controller the keywords give (None: not given), over the robot file's at `params`
// as the command line's options are over it (model_choice.h); validated.
DigitalController DigitalFromKeywords(std::optional<double> sample_period, std::optional<double> delay,
                                      std::optional<double> delay_fraction,
                                      std::optional<std::string> derivative,
                                      std::optional<double> derivative_filter,
                                      std::optional<std::string> anti_windup,
                                      const std::optional<std::string>& params);

py::object JsonTree(const nlohmann::json& j);
// The walk of a document that is an object: a result's dict, to which a binding adds its extras.
py::dict JsonDict(const nlohmann::json& j);
// NumPy copies: a vector as shape (n,), (x, y) points as shape (n, 2), a row-major grid as (rows, cols).
py::array_t<double> Array(const std::vector<double>& v);
py::array_t<double> Points(const std::vector<std::array<double, 2>>& points);
template <typename T, typename U = T>
py::array_t<T> Grid(const std::vector<U>& values, size_t rows, size_t cols) {
  py::array_t<T> a({rows, cols});
  auto r = a.template mutable_unchecked<2>();
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < cols; ++j) r(i, j) = static_cast<T>(values[i * cols + j]);
  }
  return a;
}

// Runs work(progress) with the GIL released. `progress` is called by the library on this thread
// (about ten times a second): it takes the GIL, runs Python's signal handlers (Ctrl-C raises
// KeyboardInterrupt there) and the Python callback (done, total) when there is one. A Python
// exception from either requests a cancellation (parallel.h): the computation stops, and the
// exception is raised here once its threads have stopped.
template <typename F>
auto Compute(const py::object& callback, F&& work) -> decltype(work(ProgressCallback())) {
  std::unique_ptr<py::error_already_set> error;
  const ProgressCallback progress = [&](size_t done, size_t total) {
    py::gil_scoped_acquire gil;
    if (error) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!callback.is_none()) callback(done, total);
    } catch (py::error_already_set& e) {
      error = std::make_unique<py::error_already_set>(std::move(e));
      RequestCancel();
    }
  };
  using Result = decltype(work(progress));
  std::optional<Result> result;
  try {
    py::gil_scoped_release release;
    result.emplace(work(progress));
  } catch (const cancelled&) {
    ClearCancel();
    if (error) throw py::error_already_set(*error);
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  ClearCancel();
  if (error) throw py::error_already_set(*error);  // raised at the last report, after the work
  return std::move(*result);
}

// Work without progress reports (a trajectory, a root search): only the GIL is released.
template <typename F>
auto Released(F&& work) -> decltype(work()) {
  py::gil_scoped_release release;
  return work();
}

}  // namespace wip::python

// PYBIND11_MODULE(_wip): the error channel (wip::invalid_argument -> wip.InvalidArgument, a
// ValueError with the field), the library's enums from their names tables, and the shared helpers.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "bindings.h"
#include "wip/classify.h"
#include "wip/continuation.h"
#include "wip/enum_names.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/model.h"
#include "wip/parameter.h"
#include "wip/separatrix.h"
#include "wip/simulate.h"
#include "wip/soft_simulate.h"
#include "wip/stability_map.h"
#include "wip/sweep.h"
#include "wip/tuning.h"
#include "wip/version.h"

namespace wip::python {

std::string MentionText(const Mention& mention) {
  if (mention.kind == Mention::Kind::kAnalysis) {
    // The module's functions: the subcommands' names, map and continue spelled otherwise.
    static const std::pair<std::string_view, std::string_view> kCalls[] = {
        {"simulate", "simulate"}, {"equilibria", "equilibria"}, {"separatrix", "separatrix"},
        {"basin", "basin"},       {"sweep", "sweep"},           {"rh", "rh"},
        {"map", "stability_map"}, {"tune", "tune"},             {"cycle", "cycle"},
        {"continue", "continue_branch"}, {"identify", "identify"}};
    for (const auto& [command, function] : kCalls) {
      if (mention.name == command) return "wip." + std::string(function) + "()";
    }
    return "the CLI's wip " + mention.name;
  }
  if (mention.kind == Mention::Kind::kJoin) return ", ";  // keywords of one call
  // The library's fields whose keyword is spelled otherwise (from, a Python keyword; cycle's runs).
  std::string keyword = mention.name;
  if (keyword == "from") keyword = "from_";
  if (keyword == "noise_runs") keyword = "runs";
  return AsKeywordText(keyword, mention);
}

// nlohmann's value types one by one; a number that is not finite is null, as json::dump writes it.
py::object JsonTree(const nlohmann::json& j) {
  using Type = nlohmann::json::value_t;
  switch (j.type()) {
    case Type::object: {
      py::dict d;
      for (const auto& [key, value] : j.items()) d[py::str(key)] = JsonTree(value);
      return d;
    }
    case Type::array: {
      py::list l(j.size());
      for (size_t i = 0; i < j.size(); ++i) l[i] = JsonTree(j[i]);
      return l;
    }
    case Type::string: return py::str(j.get_ref<const std::string&>());
    case Type::boolean: return py::bool_(j.get<bool>());
    case Type::number_integer: return py::int_(j.get<std::int64_t>());
    case Type::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case Type::number_float: {
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());
    }
    default: return py::none();  // null, and the binary and discarded values front never writes
  }
}

py::dict JsonDict(const nlohmann::json& j) { return JsonTree(j).cast<py::dict>(); }

py::array_t<double> Array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<double> Points(const std::vector<std::array<double, 2>>& points) {
  py::array_t<double> a({points.size(), size_t{2}});
  auto r = a.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i) {
    r(i, 0) = points[i][0];
    r(i, 1) = points[i][1];
  }
  return a;
}

namespace {

// One Python enum per library enum, its members the table's names ('-' spelled '_'), with the
// CLI's spelling as `cli_name` and `from_name(name)`, which refuses an unknown name as the library
// does (ValueError naming `field` and the allowed names).
template <typename E, std::size_t N>
void BindEnum(py::module_& m, const char* name, const EnumName<E> (&table)[N], const char* field,
              const char* doc) {
  py::enum_<E> e(m, name, doc);
  for (const EnumName<E>& v : table) {
    std::string id(v.name);
    for (char& ch : id) {
      if (ch == '-') ch = '_';
    }
    e.value(id.c_str(), v.value);
  }
  e.def_property_readonly("cli_name", [&table](E v) { return std::string(NameIn(table, v)); },
                          "the name as the command line spells it");
  e.def_static("from_name", [&table, field](const std::string& s) { return ValueIn(table, field, s); },
               py::arg("name"), "the member the command line names `name`; ValueError otherwise");
  e.def_static("names", [&table]() {
    std::vector<std::string> names;
    for (const EnumName<E>& v : table) names.emplace_back(v.name);
    return names;
  }, "the command line's names, in order");
}

}  // namespace

void BindEnums(py::module_& m) {
  BindEnum(m, "Preset", kPresetNames, "model", "the model presets (--model)");
  BindEnum(m, "Method", kMethodNames, "method", "integration methods of simulate (--method)");
  BindEnum(m, "SoftMethod", kSoftMethodNames, "method", "integration methods on soft ground");
  BindEnum(m, "Equations", kEquationsNames, "equations", "full (2-DOF) or reduced equations");
  BindEnum(m, "EventKind", kEventKindNames, "kind", "kinds of simulation events");
  BindEnum(m, "Termination", kTerminationNames, "termination", "why a simulation ended");
  BindEnum(m, "Fate", kFateNames, "fate", "the fate of one initial state of a basin grid");
  BindEnum(m, "Engine", kEngineNames, "engine", "the ensemble engine: SIMD lanes or the scalar reference");
  BindEnum(m, "EquilibriumType", kEquilibriumTypeNames, "type", "types of equilibria");
  BindEnum(m, "SeparatrixKind", kSeparatrixKindNames, "kind", "kinds of bounding separatrix");
  BindEnum(m, "SweepQuantity", kSweepQuantityNames, "quantity", "what a sweep computes (--quantity)");
  BindEnum(m, "MapMetric", kMapMetricNames, "metric", "what a stability map computes (--metric)");
  BindEnum(m, "TuneObjective", kTuneObjectiveNames, "objective", "tuning objectives (--objective)");
  BindEnum(m, "Parameter", kParameterNames, "param", "the scalar parameters of sweeps, maps, tuning");
  BindEnum(m, "SurfaceKind", kSurfaceKindNames, "surface", "the grounds (--surface)");
  BindEnum(m, "ContinuationStart", kContinuationStartNames, "start",
           "what a continuation starts from (--start)");
}

}  // namespace wip::python

PYBIND11_MODULE(_wip, m) {
  namespace py = pybind11;
  m.doc() = "C++ core of the wip package (import wip, not _wip)";
  m.attr("__version__") = wip::LibraryVersion();
  // wip.InvalidArgument: a ValueError whose message is the library's one line and whose `field`
  // names the offending option (the CLI's name with '-' spelled '_').
  static py::exception<wip::invalid_argument> invalid(m, "InvalidArgument", PyExc_ValueError);
  invalid.attr("__doc__") = "A bad value (a ValueError): the library's one-line message; `field` names the option";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const wip::invalid_argument& e) {
      // The mentions the message holds spelled as keywords (from_), an instance to carry `field`.
      py::object error = py::handle(invalid.ptr())(wip::SpelledMessage(e, wip::python::MentionText));
      error.attr("field") = e.field();
      PyErr_SetObject(invalid.ptr(), error.ptr());
    }
  });
  wip::python::BindEnums(m);
  wip::python::BindModel(m);
  wip::python::BindSimulate(m);
  wip::python::BindPhase(m);
  wip::python::BindPid(m);
  wip::python::BindContinuation(m);
  wip::python::BindIdentify(m);
}

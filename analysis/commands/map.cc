// `wip map`: the stability map over two parameters (CLI.md).
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <utility>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/digital.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/stability_map.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

// An axis as --x and --y spell it: NAME:LO:HI:N.
std::string AxisSpec(const MapAxis& axis) {
  return fmt::format("{}:{:g}:{:g}:{}", ToString(axis.parameter), axis.lo, axis.hi, axis.points);
}

struct MapArgs {
  ModelOptions model;
  MapOptions options;  // the library's defaults (the axes, the basin per point); --threads binds here
  std::string x = AxisSpec(options.x), y = AxisSpec(options.y);
  std::optional<std::string> metric;  // default: spectral_abscissa, or the digital loop's
                                      // spectral_radius
  std::string boundary_out;
};

// A controller option that an axis varies is refused (the axis gives its values).
void RequireNotVaried(const CLI::App* sub, const MapOptions& o) {
  const auto varied = [&](Parameter p) { return o.x.parameter == p || o.y.parameter == p; };
  const bool delay = varied(Parameter::kDelay) || varied(Parameter::kDelayFraction);
  const std::pair<const char*, bool> options[] = {
      {"sample_period", varied(Parameter::kSamplePeriod)}, {"delay", delay},
      {"delay_fraction", delay}};
  for (const auto& [field, by_axis] : options) {
    if (by_axis && sub->count(OptionName(field)) > 0) {
      throw invalid_argument(field, fmt::format("{} is given but an axis varies it (the delay is "
                                                "one setting, D = R T): allowed only the digital "
                                                "settings no axis varies", field));
    }
  }
}

// The digital loop's --out grid: each point's spectral radius, its excess over 1, the growth rate
// whose sign is the verdict, and the verdict.
void WriteDigitalCsv(const Resolved& r, const MapArgs& a, const MapSummary& s, const MapOptions& o,
                     std::vector<std::pair<std::string, std::string>>* outputs) {
  CsvTable t({std::string(ToString(o.x.parameter)), std::string(ToString(o.y.parameter)),
              "spectral_radius", "radius_excess", "growth_rate", "stable"},
             {CommandProvenance(r, "map") +
              fmt::format(", x {}, y {}, metric spectral_radius, T {:g}, D {:g}, derivative {}, "
                          "filter {:g}", a.x, a.y, o.digital.sample_period, o.digital.Delay(),
                          ToString(o.digital.derivative), o.digital.derivative_filter)});
  for (size_t iy = 0; iy < s.ys.size(); ++iy) {
    for (size_t ix = 0; ix < s.xs.size(); ++ix) {
      const size_t k = iy * s.xs.size() + ix;
      t.AddRow({s.xs[ix], s.ys[iy], s.spectral_radius[k], s.radius_excess[k], s.growth_rate[k],
                static_cast<double>(s.schur[k])});
    }
  }
  outputs->emplace_back(a.model.out, t.ToString());
}

// The map: the --out grid and the --boundary-out curve (written together), the JSON document (the
// summary, the axes and the metric) or the text summary.
int RunMap(const MapArgs& a, const CLI::App* sub) {
  const Resolved r = Resolve(a.model, GainCase::kPid);
  MapOptions o = a.options;
  o.x = ParseMapAxis("x", a.x);
  o.y = ParseMapAxis("y", a.y);
  RequireNotVaried(sub, o);
  o.digital = DigitalController::Of(r.digital);
  o.metric = a.metric ? ParseMapMetric(*a.metric)
                      : o.Digital() ? MapMetric::kSpectralRadius : o.metric;
  if (!a.boundary_out.empty()) RequireWritableFile("boundary_out", a.boundary_out);
  RequireDistinctOutputs({{"out", a.model.out}, {"boundary_out", a.boundary_out}});
  MapSummary s;
  {
    ProgressBar bar("map");
    s = StabilityMap(r.model, r.controller, o, bar.callback());
  }
  if (!IsOutputRank()) return 0;  // under MPI, rank 0 alone writes
  const std::string xn(ToString(o.x.parameter)), yn(ToString(o.y.parameter));
  std::vector<std::pair<std::string, std::string>> outputs;  // written together: all or none
  if (!a.model.out.empty() && s.digital) {
    WriteDigitalCsv(r, a, s, o, &outputs);
  } else if (!a.model.out.empty()) {
    std::vector<std::string> cols = {xn, yn, "spectral_abscissa", "hurwitz"};
    if (o.metric == MapMetric::kBasinArea) cols.push_back("basin_area");
    CsvTable t(cols, {CommandProvenance(r, "map") + fmt::format(", x {}, y {}, metric {}", a.x, a.y,
                                                           ToString(o.metric))});
    for (size_t iy = 0; iy < s.ys.size(); ++iy) {
      for (size_t ix = 0; ix < s.xs.size(); ++ix) {
        const size_t k = iy * s.xs.size() + ix;
        std::vector<double> row = {s.xs[ix], s.ys[iy], s.spectral_abscissa[k],
                                   static_cast<double>(s.hurwitz[k])};
        if (o.metric == MapMetric::kBasinArea) row.push_back(s.basin_area[k]);
        t.AddRow(row);
      }
    }
    outputs.emplace_back(a.model.out, t.ToString());
  }
  if (!a.boundary_out.empty()) {
    CsvTable t({xn, yn}, {CommandProvenance(r, "map") +
                          (s.digital ? ": points where the digital loop's spectral radius is 1"
                                     : ": points where the spectral abscissa is 0")});
    for (const auto& p : s.boundary) t.AddRow({p[0], p[1]});
    outputs.emplace_back(a.boundary_out, t.ToString());
  }
  WriteFilesAtomically(outputs);
  if (a.model.json) {
    json j = Envelope(r, MapJson(s, o));
    if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, s, o);
    PrintJson(j);
    return 0;
  }
  std::printf("wip map: %s\n", s.message.c_str());
  PrintSi(r);
  if (r.si) {  // the axes in SI where they have a unit
    const json m = SiJson(*r.si, s, o)["map"];
    for (const char* axis : {"x", "y"}) {
      const json& a = m[axis];
      if (a["param"].is_null()) continue;
      std::printf("  SI %s: %s from %.6g to %.6g\n", axis, a["param"].get<std::string>().c_str(),
                  a["lo"].get<double>(), a["hi"].get<double>());
    }
  }
  return 0;
}

}  // namespace

void RegisterMap(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* sub = AddModelCommand(app, "map", "stability map over two parameters", &args->model);
  sub->add_option("--x", args->x, "NAME:LO:HI:N")->capture_default_str();
  sub->add_option("--y", args->y, "NAME:LO:HI:N")->capture_default_str();
  sub->add_option("--metric", args->metric,
                  AllowedNames(kMapMetricNames, " | ") +
                      " (default spectral_abscissa; spectral_radius under the digital loop)");
  sub->add_option("--threads", args->options.threads, "0 = all cores")->capture_default_str();
  sub->add_option("--boundary-out", args->boundary_out, "CSV of the traced stability boundary");
  AddControllerOptions(sub, &args->model);
  sub->callback([runner, args, sub] {
    *runner = {[args, sub] { return RunMap(*args, sub); }, /*distributed=*/true};
  });
}

}  // namespace wip::cli

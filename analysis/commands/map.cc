// `wip map`: the stability map over two parameters (CLI.md).
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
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
  std::string x = AxisSpec(options.x), y = AxisSpec(options.y), metric{ToString(options.metric)};
  std::string boundary_out;
};

// The map: the --out grid and the --boundary-out curve (written together), the JSON document (the
// summary, the axes and the metric) or the text summary.
int RunMap(const MapArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPid);
  MapOptions o = a.options;
  o.x = ParseMapAxis("x", a.x);
  o.y = ParseMapAxis("y", a.y);
  o.metric = ParseMapMetric(a.metric);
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
  if (!a.model.out.empty()) {
    std::vector<std::string> cols = {xn, yn, "spectral_abscissa", "hurwitz"};
    if (o.metric == MapMetric::kBasinArea) cols.push_back("basin_area");
    CsvTable t(cols, {CommandProvenance(r, "map") + fmt::format(", x {}, y {}, metric {}", a.x, a.y,
                                                           a.metric)});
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
    CsvTable t({xn, yn}, {CommandProvenance(r, "map") + ": points where the spectral abscissa is 0"});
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
  sub->add_option("--metric", args->metric, AllowedNames(kMapMetricNames, " | "))
      ->capture_default_str();
  sub->add_option("--threads", args->options.threads, "0 = all cores")->capture_default_str();
  sub->add_option("--boundary-out", args->boundary_out, "CSV of the traced stability boundary");
  sub->callback([runner, args] {
    *runner = {[args] { return RunMap(*args); }, /*distributed=*/true};
  });
}

}  // namespace wip::cli

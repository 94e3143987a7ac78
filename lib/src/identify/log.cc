// A robot's logged runs as `wip identify` reads them (identify.h): the CSV, its checks with the
// file and line of the first bad sample, and the conversion to the model's units (si.h).
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/identify.h"
#include "wip/io.h"
#include "wip/limits.h"

namespace wip {
namespace {

[[noreturn]] void Bad(const std::string& source, int line, const std::string& what) {
  throw invalid_argument("data", fmt::format("{}:{}: {}", source, line, what));
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// The columns a log may have, by header name; -1 where absent.
struct Columns {
  int time = -1, alpha = -1, beta = -1, alpha_dot = -1, beta_dot = -1, torque = -1;
  bool dimensionless = false;
};

Columns ReadHeader(const std::vector<std::string_view>& names, const std::string& source, int line) {
  Columns c;
  std::set<std::string_view> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string_view n = names[i];
    if (!n.empty() && !seen.insert(n).second) Bad(source, line, fmt::format("column '{}' appears twice: allowed each column once", n));
    const int k = static_cast<int>(i);
    if (n == "t" || n == "tau") {
      if (c.time >= 0) Bad(source, line, "columns 't' and 'tau' both given: allowed one time column, 't' (s) or 'tau'");
      c.time = k;
      c.dimensionless = n == "tau";
    } else if (n == "alpha") {
      c.alpha = k;
    } else if (n == "beta") {
      c.beta = k;
    } else if (n == "alpha_dot") {
      c.alpha_dot = k;
    } else if (n == "beta_dot") {
      c.beta_dot = k;
    } else if (n == "torque") {
      c.torque = k;
    }
  }
  if (c.time < 0) Bad(source, line, "the header has no time column: allowed a header with 't' (s) or 'tau'");
  if (c.alpha < 0) Bad(source, line, "the header has no column 'alpha' (rad): allowed a header with t or tau, alpha, beta");
  if (c.beta < 0) Bad(source, line, "the header has no column 'beta' (rad): allowed a header with t or tau, alpha, beta");
  return c;
}

// The bound on a column's magnitude (limits.h) and its unit, as the messages give them.
struct Bound {
  double max;
  const char* text;  // "|beta| <= 1e9 rad"
};
Bound BoundOf(std::string_view column) {
  if (column == "t" || column == "tau") return {limits::kMaxLogTime, "1e9"};
  if (column == "alpha") return {M_PI, "pi rad"};
  if (column == "beta") return {limits::kMaxLogBeta, "1e9 rad"};
  if (column == "torque") return {limits::kMaxLogTorque, "1e9"};
  return {limits::kMaxLogRate, "1e6"};  // the rates
}

double ReadNumber(std::string_view field, std::string_view column, const std::string& source,
                  int line) {
  const Bound bound = BoundOf(column);
  const std::string allowed = fmt::format("allowed a finite number with |{}| <= {}", column, bound.text);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (field.empty() || (ec != std::errc() && ec != std::errc::result_out_of_range) ||
      end != field.data() + field.size()) {
    Bad(source, line, fmt::format("{} = '{}' is not a number: {}", column, field, allowed));
  }
  // Out of range is overflow or underflow: strtod tells them apart (inf, or 0 and the subnormals,
  // which are numbers the log may hold).
  if (ec == std::errc::result_out_of_range) v = std::strtod(std::string(field).c_str(), nullptr);
  if (!std::isfinite(v)) {
    Bad(source, line, fmt::format("{} = {} is not finite: {}", column, field, allowed));
  }
  if (column != "alpha" && std::fabs(v) > bound.max) {
    Bad(source, line, fmt::format("{} = {} is out of range: {}", column, field, allowed));
  }
  return v;
}

}  // namespace

RunLog ParseRunLog(std::string_view text, const std::string& source) {
  RunLog log;
  log.source = source;
  Columns c;
  bool have_header = false;
  size_t width = 0;
  int line_number = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t eol = text.find('\n', pos);
    const std::string_view raw = text.substr(pos, eol == text.npos ? text.npos : eol - pos);
    pos = eol == text.npos ? text.size() : eol + 1;
    ++line_number;
    const std::string_view line = Trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = SplitFields(line);
    if (!have_header) {
      c = ReadHeader(fields, source, line_number);
      log.dimensionless = c.dimensionless;
      width = fields.size();
      have_header = true;
      continue;
    }
    if (fields.size() != width) {
      Bad(source, line_number, fmt::format("{} fields where the header has {}: allowed {} fields a row",
                                           fields.size(), width, width));
    }
    const auto number = [&](int column, std::string_view name) {
      return ReadNumber(fields[static_cast<size_t>(column)], name, source, line_number);
    };
    const double t = number(c.time, c.dimensionless ? "tau" : "t");
    if (!log.time.empty() && !(t > log.time.back())) {
      Bad(source, line_number,
          fmt::format("time {} does not increase (the sample before is at {}): allowed strictly "
                      "increasing time", fields[static_cast<size_t>(c.time)], log.time.back()));
    }
    const double alpha = number(c.alpha, "alpha");
    if (std::fabs(alpha) > M_PI) {
      Bad(source, line_number,
          fmt::format("alpha = {} rad is out of range: allowed [-pi, pi] (a log in degrees?)",
                      fields[static_cast<size_t>(c.alpha)]));
    }
    log.time.push_back(t);
    log.alpha.push_back(alpha);
    log.beta.push_back(number(c.beta, "beta"));
    if (c.alpha_dot >= 0) log.alpha_dot.push_back(number(c.alpha_dot, "alpha_dot"));
    if (c.beta_dot >= 0) log.beta_dot.push_back(number(c.beta_dot, "beta_dot"));
    if (c.torque >= 0) log.torque.push_back(number(c.torque, "torque"));
    log.line.push_back(line_number);
  }
  if (!have_header) Bad(source, line_number, "the log is empty: allowed a header and at least two samples");
  if (log.size() < 2) {
    Bad(source, line_number, fmt::format("{} sample(s): allowed at least two samples", log.size()));
  }
  return log;
}

RunLog ReadRunLog(const std::string& path) { return ParseRunLog(ReadTextFile("data", path), path); }

RunLog ToDimensionless(const RunLog& log, const SiUnits* si) {
  if (log.dimensionless) return log;
  if (si == nullptr) {
    throw invalid_choice(
        "data", fmt::format("{}:{}: a log in seconds (column 't') needs the robot's units: allowed "
                            "with {}, or a log in tau", log.source,
                            log.line.empty() ? 1 : log.line.front(), FieldMention("params", {"robot.toml"})));
  }
  RunLog d = log;
  d.dimensionless = true;
  for (double& t : d.time) t = si->Tau(t);
  for (double& r : d.alpha_dot) r = si->RatePerTau(r);
  for (double& r : d.beta_dot) r = si->RatePerTau(r);
  for (double& mu : d.torque) mu = si->DimensionlessTorque(mu);
  return d;
}

std::vector<RunLog> ToDimensionless(const std::vector<RunLog>& logs, const SiUnits* si) {
  std::vector<RunLog> out;
  for (const RunLog& log : logs) {
    if (log.dimensionless != logs.front().dimensionless) {
      throw invalid_argument(
          "data", fmt::format("{}:{}: this log's time is {} and the first log's ({}) is {}: allowed "
                              "logs of one kind", log.source, log.line.empty() ? 1 : log.line.front(),
                              log.dimensionless ? "tau" : "t in s", logs.front().source,
                              logs.front().dimensionless ? "tau" : "t in s"));
    }
    out.push_back(ToDimensionless(log, si));
  }
  return out;
}

void UseRobotUnits(const SiUnits& si, IdentifyOptions* options) {
  options->rho_sets_torque_unit = TorqueScaleOf(si.preset()) == TorqueScale::kWheelRadius;
}

std::string_view ToString(FitParameter p) { return NameIn(kFitParameterNames, p); }
std::string_view ToString(FitLoss loss) { return NameIn(kFitLossNames, loss); }
std::string_view ToString(FitTermination t) { return NameIn(kFitTerminationNames, t); }
FitLoss ParseFitLoss(std::string_view name) { return ValueIn(kFitLossNames, "loss", name); }

std::vector<FitParameter> ParseFitList(std::string_view list) {
  std::set<FitParameter> chosen;
  size_t start = 0;
  for (;;) {
    const size_t comma = list.find(',', start);
    const std::string_view name =
        Trim(list.substr(start, comma == list.npos ? list.npos : comma - start));
    if (name.empty()) {
      throw invalid_argument("fit", fmt::format("fit = '{}' has an empty name: allowed a comma-"
                                                "separated list of {}", list,
                                                AllowedNames(kFitParameterNames)));
    }
    const FitParameter p = ValueIn(kFitParameterNames, "fit", name);
    if (!chosen.insert(p).second) {
      throw invalid_argument("fit", fmt::format("fit names '{}' twice: allowed each once", name));
    }
    if (comma == list.npos) break;
    start = comma + 1;
  }
  if (chosen.count(FitParameter::kMotorGain) != 0) {
    for (FitParameter g : {FitParameter::kK1, FitParameter::kK2, FitParameter::kK3, FitParameter::kH0}) {
      if (chosen.count(g) != 0) {
        throw invalid_argument(
            "fit", fmt::format("fit names motor_gain and {0}, which enter only as their product "
                               "motor_gain*{0}: allowed one of them", ToString(g)));
      }
    }
  }
  return {chosen.begin(), chosen.end()};
}

}  // namespace wip

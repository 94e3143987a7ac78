// Named-placeholder templates (text_template.h) and the report's compiled-in template files.
#include "wip/text_template.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace wip {

namespace detail {
// reports/templates/*.tex, compiled in by lib/CMakeLists.txt (report_templates_data.cc).
struct TemplateFile {
  const char* name;
  const char* text;
};
extern const TemplateFile kReportTemplates[];
extern const int kReportTemplateCount;
}  // namespace detail

namespace {

bool IsName(std::string_view name) {
  if (name.empty()) return false;
  for (char ch : name) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  }
  return true;
}

[[noreturn]] void Fail(std::string_view where, int line, const std::string& what) {
  throw std::logic_error(fmt::format("template {}:{}: {}", where, line, what));
}

// Checks that every '@' of a block's line starts a placeholder @{NAME}.
void CheckLine(std::string_view line, std::string_view where, int number) {
  for (size_t at = line.find('@'); at != std::string_view::npos; at = line.find('@', at + 1)) {
    if (at + 1 >= line.size() || line[at + 1] != '{') {
      Fail(where, number,
           fmt::format("stray '@' in '{}': allowed @{{NAME}}, or @- at a line's end", line));
    }
    const size_t close = line.find('}', at + 2);
    if (close == std::string_view::npos || !IsName(line.substr(at + 2, close - at - 2))) {
      Fail(where, number,
           fmt::format("bad placeholder in '{}': allowed @{{NAME}} of letters, digits "
                       "and '_'",
                       line));
    }
  }
}

}  // namespace

std::map<std::string, std::string, std::less<>> ParseTemplateBlocks(std::string_view file,
                                                                    std::string_view where) {
  std::map<std::string, std::string, std::less<>> blocks;
  std::string* block = nullptr;
  int number = 0;
  size_t begin = 0;
  while (begin < file.size()) {
    size_t end = file.find('\n', begin);
    const bool has_newline = end != std::string_view::npos;
    if (!has_newline) end = file.size();
    std::string_view line = file.substr(begin, end - begin);
    begin = end + 1;
    ++number;
    if (line.rfind("@#", 0) == 0) continue;
    if (line.rfind("@@", 0) == 0) {
      const std::string name(line.size() > 3 && line[2] == ' ' ? line.substr(3) : "");
      if (!IsName(name)) {
        Fail(where, number, fmt::format("bad block line '{}': allowed '@@ NAME'", line));
      }
      if (blocks.count(name)) Fail(where, number, fmt::format("block '{}' is defined twice", name));
      block = &blocks[name];
      continue;
    }
    if (block == nullptr) Fail(where, number, "text before the first '@@ NAME' line");
    const bool joins = line.size() >= 2 && line.substr(line.size() - 2) == "@-";
    if (joins) line.remove_suffix(2);
    CheckLine(line, where, number);
    block->append(line);
    if (has_newline && !joins) block->push_back('\n');
  }
  return blocks;
}

std::string FillTemplate(std::string_view text, const TemplateValues& values,
                         std::string_view where) {
  std::set<std::string_view> used;
  std::string out;
  size_t from = 0;
  for (size_t at = text.find("@{"); at != std::string_view::npos; at = text.find("@{", from)) {
    out.append(text.substr(from, at - from));
    const size_t close = text.find('}', at + 2);
    if (close == std::string_view::npos) {
      throw std::logic_error(fmt::format("template {}: unclosed placeholder", where));
    }
    const std::string_view name = text.substr(at + 2, close - at - 2);
    const auto value =
        std::find_if(values.begin(), values.end(), [&](const auto& v) { return v.first == name; });
    if (value == values.end()) {
      throw std::logic_error(
          fmt::format("template {}: placeholder @{{{}}} has no value", where, name));
    }
    out += value->second;
    used.insert(name);
    from = close + 1;
  }
  out.append(text.substr(from));
  std::set<std::string_view> given;
  for (const auto& [name, value] : values) {
    if (!given.insert(name).second) {
      throw std::logic_error(fmt::format("template {}: value '{}' is given twice", where, name));
    }
    if (!used.count(name)) {
      throw std::logic_error(
          fmt::format("template {}: value '{}' fills no placeholder", where, name));
    }
  }
  return out;
}

namespace {

using Blocks = std::map<std::string, std::string, std::less<>>;

// Every compiled-in file's blocks, parsed once.
const std::map<std::string, Blocks, std::less<>>& ReportTemplates() {
  static const std::map<std::string, Blocks, std::less<>> files = [] {
    std::map<std::string, Blocks, std::less<>> parsed;
    for (int i = 0; i < detail::kReportTemplateCount; ++i) {
      const detail::TemplateFile& f = detail::kReportTemplates[i];
      parsed[f.name] = ParseTemplateBlocks(f.text, fmt::format("reports/templates/{}.tex", f.name));
    }
    return parsed;
  }();
  return files;
}

}  // namespace

std::string ReportTemplate(std::string_view file, std::string_view block,
                           const TemplateValues& values) {
  const auto f = ReportTemplates().find(file);
  if (f == ReportTemplates().end()) {
    throw std::logic_error(fmt::format("no template file reports/templates/{}.tex", file));
  }
  const auto b = f->second.find(block);
  if (b == f->second.end()) {
    throw std::logic_error(fmt::format("reports/templates/{}.tex has no block '{}'", file, block));
  }
  return FillTemplate(b->second, values, fmt::format("{}.tex@@{}", file, block));
}

std::vector<std::string> ReportTemplateFiles() {
  std::vector<std::string> names;
  for (const auto& [name, blocks] : ReportTemplates()) names.push_back(name);
  return names;
}

}  // namespace wip

// Text templates with named placeholders: how the report keeps its LaTeX out of C++ (STYLE.md
// practice 19). The templates are files under reports/templates/, compiled into the library (no
// file is read at run time); the report's renderers fill their placeholders from StudyResults.
//
// A template file is a list of named blocks, line by line:
//   "@# ..."    a comment line, dropped;
//   "@@ NAME"   starts the block NAME (letters, digits, '_'), which runs to the next "@@" line;
//   "...@-"     at the end of a line: the line joins the next (the "@-" and the newline vanish),
//               so that a block may end without a newline;
//   "@{NAME}"   a placeholder, filled by name; no other '@' may appear.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wip {

// The values of a block's placeholders, by name.
using TemplateValues = std::vector<std::pair<std::string, std::string>>;

// The blocks of a template file, by name. Throws std::logic_error naming `where` and the line for
// text outside a block, a block defined twice, a bad block name or placeholder, or a stray '@'.
std::map<std::string, std::string, std::less<>> ParseTemplateBlocks(std::string_view file,
                                                                    std::string_view where);

// `text` with every placeholder replaced by its value (values are not scanned again). Throws
// std::logic_error naming `where` and the name when a placeholder has no value, or when a value
// fills no placeholder (a renamed or misspelt name is an error, never an empty string).
std::string FillTemplate(std::string_view text, const TemplateValues& values,
                         std::string_view where);

// A block of the compiled-in template reports/templates/FILE.tex, filled. Throws std::logic_error
// for an unknown file or block, and as FillTemplate does.
std::string ReportTemplate(std::string_view file, std::string_view block,
                           const TemplateValues& values = {});

// The names of the compiled-in template files (FILE of reports/templates/FILE.tex).
std::vector<std::string> ReportTemplateFiles();

}  // namespace wip

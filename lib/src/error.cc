#include "wip/error.h"

#include <cctype>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "wip/field_mention.h"

namespace wip {
namespace {
std::string Bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", v);
}
}  // namespace

namespace {
std::string OneLine(const std::string& message) {
  std::string out;
  for (unsigned char ch : message) {
    if (ch < 0x20 || ch == 0x7f) {
      out += fmt::format("\\x{:02x}", ch);
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out;
}
}  // namespace

invalid_argument::invalid_argument(std::string field, const std::string& message)
    : std::invalid_argument(OneLine(message)), field_(std::move(field)) {}

namespace {
// A mention is kMentionOpen, its kind (kField, kNumber: a field set to numbers, kAnalysis), the name
// (letters, digits, '_'), each value after a kValue, and kMentionClose.
constexpr char kMentionOpen = '\x1e', kMentionClose = '\x1f', kValue = '\x1d';
constexpr char kField = 'F', kNumber = 'N', kAnalysis = 'A', kJoin = 'J';

bool NameChar(char ch) { return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_'; }

// The mention at message[at] into *m, its end (one past kMentionClose) into *end; false: none there.
bool MentionAt(const std::string& message, size_t at, Mention* m, size_t* end) {
  if (message[at] != kMentionOpen || at + 2 >= message.size()) return false;
  const char kind = message[at + 1];
  if (kind != kField && kind != kNumber && kind != kAnalysis && kind != kJoin) return false;
  size_t i = at + 2;
  while (i < message.size() && NameChar(message[i])) ++i;
  if ((i == at + 2) != (kind == kJoin)) return false;  // a name, except for a join
  Mention mention;
  mention.kind = kind == kAnalysis ? Mention::Kind::kAnalysis
                 : kind == kJoin   ? Mention::Kind::kJoin
                                   : Mention::Kind::kField;
  mention.numeric = kind == kNumber;
  mention.name = message.substr(at + 2, i - at - 2);
  while (i < message.size() && message[i] == kValue) {
    const size_t from = ++i;
    while (i < message.size() && static_cast<unsigned char>(message[i]) >= 0x20) ++i;
    mention.values.push_back(message.substr(from, i - from));
  }
  if (i >= message.size() || message[i] != kMentionClose) return false;
  *m = std::move(mention);
  *end = i + 1;
  return true;
}

// `marked` with each mention spelled by `spell`; with `escape`, the rest on one line (OneLine).
std::string Respelled(const std::string& marked, const Spelling& spell, bool escape) {
  std::string out, rest;
  for (size_t i = 0; i < marked.size();) {
    Mention m;
    size_t end = 0;
    if (MentionAt(marked, i, &m, &end)) {
      out += escape ? OneLine(rest) : rest;
      rest.clear();
      out += spell(m);
      i = end;
    } else {
      rest += marked[i++];
    }
  }
  return out + (escape ? OneLine(rest) : rest);
}

std::string Marked(char kind, std::string_view name, const std::vector<std::string_view>& values) {
  std::string s{kMentionOpen, kind};
  s += name;
  for (std::string_view v : values) {
    s += kValue;
    s += v;
  }
  return s + kMentionClose;
}

// "a", "a or b", "a, b or c".
std::string Alternatives(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? " or " : ", ";
    out += items[i];
  }
  return out;
}

std::string AsField(const Mention& m) {
  switch (m.kind) {
    case Mention::Kind::kAnalysis: return m.name;
    case Mention::Kind::kJoin: return ", ";
    case Mention::Kind::kField: break;
  }
  return AsFieldText(m.name, m);
}
std::string AsMention(const Mention& m) {
  if (m.kind == Mention::Kind::kAnalysis) return AnalysisMention(m.name);
  if (m.kind == Mention::Kind::kJoin) return Marked(kJoin, "", {});
  std::vector<std::string_view> values(m.values.begin(), m.values.end());
  return Marked(m.numeric ? kNumber : kField, m.name, values);
}
}  // namespace

std::string FieldMention(std::string_view field) { return Marked(kField, field, {}); }
std::string FieldMention(std::string_view field, std::initializer_list<std::string_view> names) {
  return Marked(kField, field, names);
}
std::string NumberMention(std::string_view field, std::string_view number) {
  return Marked(kNumber, field, {number});
}
std::string AnalysisMention(std::string_view analysis) { return Marked(kAnalysis, analysis, {}); }
std::string Together(std::initializer_list<std::string> mentions) {
  std::string out;
  for (const std::string& m : mentions) out += (out.empty() ? "" : Marked(kJoin, "", {})) + m;
  return out;
}

std::string AsFieldText(const std::string& name, const Mention& m) {
  return m.values.empty() ? name : name + " = " + Alternatives(m.values);
}
std::string AsFlagText(const std::string& name, const Mention& m) {
  return m.values.empty() ? name : name + " " + Alternatives(m.values);
}
std::string AsKeywordText(const std::string& name, const Mention& m) {
  if (m.values.empty()) return name;
  std::vector<std::string> values = m.values;
  if (!m.numeric) {
    for (std::string& v : values) v = "'" + v + "'";
  }
  return name + "=" + Alternatives(values);
}

invalid_choice::invalid_choice(std::string field, const std::string& marked_message)
    : invalid_argument(std::move(field), Respelled(marked_message, AsField, false)),
      marked_(Respelled(marked_message, AsMention, true)) {}

std::string invalid_choice::Spelled(const Spelling& spell) const {
  return Respelled(marked_, spell, false);
}

std::string SpelledMessage(const invalid_argument& error, const Spelling& spell) {
  const auto* choice = dynamic_cast<const invalid_choice*>(&error);
  return choice != nullptr ? choice->Spelled(spell) : std::string(error.what());
}

std::string MarkedMessage(const invalid_argument& error) {
  return SpelledMessage(error, AsMention);
}

std::string SpelledText(const std::string& marked, const Spelling& spell) {
  return Respelled(marked, spell, false);
}
std::string PlainText(const std::string& marked) { return Respelled(marked, AsField, false); }

void RequireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) {
    throw invalid_argument(field, fmt::format("{} = {} is not a finite number: allowed any finite "
                                              "value", field, value));
  }
}

void RequireInRange(const std::string& field, double value, double lo, double hi, bool lo_closed,
                    bool hi_closed) {
  const std::string range = fmt::format("{}{}, {}{}", lo_closed ? "[" : "(", Bound(lo), Bound(hi),
                                        hi_closed ? "]" : ")");
  if (!std::isfinite(value)) {
    throw invalid_argument(field, fmt::format("{} = {} is not a finite number: allowed {}", field,
                                              value, range));
  }
  const bool ok_lo = lo_closed ? value >= lo : value > lo;
  const bool ok_hi = hi_closed ? value <= hi : value < hi;
  if (!ok_lo || !ok_hi) {
    throw invalid_argument(field, fmt::format("{} = {:g} is out of range: allowed {}", field, value,
                                              range));
  }
}

void RequirePositive(const std::string& field, double value) {
  RequireInRange(field, value, 0.0, std::numeric_limits<double>::infinity(), false, false);
}

void RequireNonNegative(const std::string& field, double value) {
  RequireInRange(field, value, 0.0, std::numeric_limits<double>::infinity(), true, false);
}

void RequireMagnitude(const std::string& field, double value, double max) {
  RequireInRange(field, value, -max, max, true, true);
}

}  // namespace wip

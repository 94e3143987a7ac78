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
// A mention is kMentionOpen, the field's name (letters, digits, '_') and kMentionClose.
constexpr char kMentionOpen = '\x1e', kMentionClose = '\x1f';

// The length of the field name of the mention at message[at] (0: none there).
size_t MentionAt(const std::string& message, size_t at) {
  if (message[at] != kMentionOpen) return 0;
  size_t end = at + 1;
  while (end < message.size() && (std::isalnum(static_cast<unsigned char>(message[end])) != 0 ||
                                  message[end] == '_')) {
    ++end;
  }
  return end > at + 1 && end < message.size() && message[end] == kMentionClose ? end - at - 1 : 0;
}

// `marked` with each mention spelled by `spell`; with `escape`, the rest on one line (OneLine).
std::string Respelled(const std::string& marked,
                      const std::function<std::string(const std::string&)>& spell, bool escape) {
  std::string out, rest;
  for (size_t i = 0; i < marked.size(); ++i) {
    if (const size_t n = MentionAt(marked, i); n > 0) {
      out += escape ? OneLine(rest) : rest;
      rest.clear();
      out += spell(marked.substr(i + 1, n));
      i += n + 1;
    } else {
      rest += marked[i];
    }
  }
  return out + (escape ? OneLine(rest) : rest);
}

std::string AsField(const std::string& field) { return field; }
std::string AsMention(const std::string& field) { return FieldMention(field); }
}  // namespace

std::string FieldMention(std::string_view field) {
  return std::string(1, kMentionOpen) + std::string(field) + kMentionClose;
}

invalid_choice::invalid_choice(std::string field, const std::string& marked_message)
    : invalid_argument(std::move(field), Respelled(marked_message, AsField, false)),
      marked_(Respelled(marked_message, AsMention, true)) {}

std::string invalid_choice::Spelled(
    const std::function<std::string(const std::string&)>& spell) const {
  return Respelled(marked_, spell, false);
}

std::string SpelledMessage(const invalid_argument& error,
                           const std::function<std::string(const std::string&)>& spell) {
  const auto* choice = dynamic_cast<const invalid_choice*>(&error);
  return choice != nullptr ? choice->Spelled(spell) : std::string(error.what());
}

std::string MarkedMessage(const invalid_argument& error) {
  return SpelledMessage(error, AsMention);
}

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

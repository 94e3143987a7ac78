// Names of enumerations: one {value, name} table per enum gives its ToString, its Parse and the
// "allowed ..." list of every error and help text, so that they cannot drift apart.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "wip/error.h"

namespace wip {

template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

// A table may name a value twice: the first name is the one printed, a later one an alias that
// is accepted (ValueIn) and listed as allowed.

// The name of `value` in the table ("?" for a value the table lacks, which a test rules out).
template <typename E, std::size_t N>
constexpr std::string_view NameIn(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& e : table) {
    if (e.value == value) return e.name;
  }
  return "?";
}

// "a, b, c": the names in table order, for messages and help texts; `separator` " | " for help.
template <typename E, std::size_t N>
std::string AllowedNames(const EnumName<E> (&table)[N], std::string_view separator = ", ") {
  std::string out;
  for (const EnumName<E>& e : table) {
    if (!out.empty()) out += separator;
    out += e.name;
  }
  return out;
}

// The value named `name`; throws invalid_argument(field, "FIELD = 'NAME' is unknown[ WHERE]:
// allowed a, b, c") otherwise (`where`: " on soft ground", say).
template <typename E, std::size_t N>
E ValueIn(const EnumName<E> (&table)[N], std::string_view field, std::string_view name,
          std::string_view where = "") {
  for (const EnumName<E>& e : table) {
    if (e.name == name) return e.value;
  }
  throw invalid_argument(std::string(field), std::string(field) + " = '" + std::string(name) +
                                                 "' is unknown" + std::string(where) +
                                                 ": allowed " + AllowedNames(table));
}

}  // namespace wip

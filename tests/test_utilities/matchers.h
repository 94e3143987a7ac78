// Shared helpers: error-message matchers and named tolerances (STYLE.md practices 11-13).
#pragma once

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wip/error.h"

// Asserts that `statement` throws wip::invalid_argument whose field is `field_name` and whose
// message contains every one of the given substrings.
#define EXPECT_INVALID_ARGUMENT(statement, field_name, ...)                                  \
  do {                                                                                       \
    try {                                                                                    \
      statement;                                                                             \
      ADD_FAILURE() << "expected wip::invalid_argument from " #statement;                    \
    } catch (const wip::invalid_argument& e) {                                               \
      EXPECT_EQ(e.field(), field_name);                                                      \
      for (const std::string& part : std::initializer_list<std::string>{__VA_ARGS__}) {      \
        EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr(part));                      \
      }                                                                                      \
    }                                                                                        \
  } while (0)

namespace wip::testing {
// A root polished by Newton to the limit of double precision (ERRATA references: mpmath 30 digits).
inline constexpr double kRootTol = 1e-10;
// Agreement of two double-precision evaluations of the same closed form.
inline constexpr double kRoundOff = 1e-13;
}  // namespace wip::testing

// Paths to the real recordings in ../shared/data (tests run from the project root).
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace lpvimo::test {

/// "../shared/data/<relative>" resolved from the project root; empty if it does not exist.
std::string shared_data_path(const std::string& relative);

}  // namespace lpvimo::test

/// Sets `var` to the data path or skips the test with a clear message when the set is absent.
#define LPVIMO_REQUIRE_DATA(var, relative)                                            \
  const std::string var = ::lpvimo::test::shared_data_path(relative);                 \
  if (var.empty()) {                                                                  \
    GTEST_SKIP() << "real data ../shared/data/" << (relative)                         \
                 << " is absent (tests run from the project root next to ../shared)"; \
  }

// io_test_util.h: where the io tests find their data.
#pragma once

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "navcore/status.h"

namespace navcore::test {

/// The bundled assets/ folder.
inline std::string assets_dir() { return NAVCORE_ASSETS_DIR; }

/// The shared Moving AI folder: $NAVCORE_MOVINGAI_DIR when set, else the configured one.
inline std::string movingai_dir() {
  if (const char* env = std::getenv("NAVCORE_MOVINGAI_DIR"); env != nullptr && *env != '\0') return env;
  return NAVCORE_MOVINGAI_DIR;
}

/// gtest predicate formatter: shows the status message on failure.
inline ::testing::AssertionResult IsOk(const Status& s) {
  if (s.is_ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "status " << static_cast<int>(s.code) << ": " << s.message;
}

}  // namespace navcore::test

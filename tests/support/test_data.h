// test_data.h: where the tests find their data. The Moving AI maps are read in
// place from the shared folder (never copied into the repo); the environment
// variable NAVCORE_MOVINGAI_DIR overrides the configured path.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace navcore::test {

inline std::string movingai_dir() {
  if (const char* env = std::getenv("NAVCORE_MOVINGAI_DIR"); env && *env) return env;
  return NAVCORE_MOVINGAI_DIR;
}

inline std::string assets_dir() { return NAVCORE_ASSETS_DIR; }

inline bool sanitized_build() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

}  // namespace navcore::test

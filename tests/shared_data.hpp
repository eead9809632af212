#pragma once
// The read-only shared/ folder beside the repository (real measured logs, never copied
// into it). Its location is a run-time setting: the environment variable
// CABLELASH_SHARED_DIR when set, else the CMake value the tests were built with, so CI
// can run the same executables once more with the folder hidden (scripts/test).
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace cablelash::testing {

/// The shared folder: $CABLELASH_SHARED_DIR, else the configured default.
inline std::string shared_dir() {
  const char* env = std::getenv("CABLELASH_SHARED_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(CABLELASH_SHARED_DIR);
}

/// The path of `relative` (e.g. "data/tendon-catheter/data_1_1.csv") in the shared folder.
inline std::string shared_file(const std::string& relative) { return shared_dir() + "/" + relative; }

}  // namespace cablelash::testing

/// Skips the current test with one line naming the missing file (the shared folder is not
/// beside every clone). Use in a test body or a fixture's SetUp().
#define CABLELASH_SKIP_WITHOUT(path)                                                            \
  do {                                                                                          \
    if (!std::filesystem::exists(path))                                                         \
      GTEST_SKIP() << (path) << " not present (the shared data folder; set CABLELASH_SHARED_DIR)"; \
  } while (false)

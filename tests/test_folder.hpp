#pragma once
// A test's own scratch folder: under the system's temp folder, named after the running
// GTest test, `name` and this process, so two runs at once (two worktrees, ctest -j) never
// share one. Made empty; removed when the test program exits.
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

namespace cablelash::testing {

namespace detail {
struct FolderCleanup {
  std::mutex mutex;
  std::vector<std::filesystem::path> folders;
  ~FolderCleanup() {
    std::error_code ec;
    for (const auto& f : folders) std::filesystem::remove_all(f, ec);
  }
};
inline FolderCleanup& folder_cleanup() {
  static FolderCleanup cleanup;
  return cleanup;
}
}  // namespace detail

inline std::filesystem::path test_folder(const std::string& name) {
  std::string test = "no_test";
  if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info())
    test = std::string(info->test_suite_name()) + "." + info->name();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("cablelash_" + test + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  detail::FolderCleanup& c = detail::folder_cleanup();
  const std::lock_guard<std::mutex> lock(c.mutex);
  c.folders.push_back(dir);
  return dir;
}

}  // namespace cablelash::testing

#pragma once
// Scratch files and folders of a test: removed once the test has passed, kept and named
// when it failed (its flight's logs are what tells why). CINEMESH_KEEP_SCRATCH=1 keeps
// them all. Without this, every run of the suite left its flights behind in /tmp.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace cinemesh::testing {

/// Removes the scratch paths of each test as it ends, unless it failed.
class ScratchCleaner : public ::testing::EmptyTestEventListener {
 public:
  /// Takes @p path away at the end of the running test.
  void add(std::filesystem::path path) { paths_.push_back(std::move(path)); }

  void OnTestEnd(const ::testing::TestInfo& info) override {
    const bool keep = info.result()->Failed() || std::getenv("CINEMESH_KEEP_SCRATCH") != nullptr;
    for (const auto& path : paths_) {
      std::error_code ignored;
      if (!keep) {
        std::filesystem::remove_all(path, ignored);
      } else if (std::filesystem::exists(path, ignored)) {
        std::cerr << "scratch kept: " << path.string() << '\n';
      }
    }
    paths_.clear();
  }

 private:
  std::vector<std::filesystem::path> paths_;
};

/// The cleaner of this test program, installed among gtest's listeners at first use
/// (gtest owns it from then on).
inline ScratchCleaner& scratch_cleaner() {
  static ScratchCleaner* const cleaner = [] {
    auto* installed = new ScratchCleaner;
    ::testing::UnitTest::GetInstance()->listeners().Append(installed);
    return installed;
  }();
  return *cleaner;
}

/// A path named @p name in the temporary folder, unique to this test process and absent:
/// a file or folder the test makes there goes when the test has passed.
inline std::filesystem::path scratch_path(const std::string& name) {
  auto path = std::filesystem::temp_directory_path() / ("cinemesh_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(path);
  scratch_cleaner().add(path);
  return path;
}

}  // namespace cinemesh::testing

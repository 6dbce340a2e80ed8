// cinemesh::version_string, what every program's --version prints.

#include "cinemesh/common/version.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace {

TEST(Version, NamesTheProgramTheVersionAndTheCommit) {
  const std::string text = cinemesh::version_string("cinemesh-master");
  EXPECT_TRUE(std::regex_match(text, std::regex(R"(cinemesh-master \d+\.\d+\.\d+ \(git ([0-9a-f]{7,}(-dirty)?|unknown)\))")))
      << text;
  EXPECT_EQ(text, "cinemesh-master " + std::string(cinemesh::version()) + " (git " + std::string(cinemesh::git_commit()) + ")");
}

}  // namespace

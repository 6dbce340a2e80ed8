// cinemesh::version_string, what every program's --version prints.

#include "cinemesh/common/version.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <string_view>

namespace {

// "0.1.0": three numbers joined by dots. (No std::regex: with ASan, GCC 12 warns
// maybe-uninitialized inside its std::function, and the asan preset has -Werror.)
bool is_version_number(std::string_view text) {
  int numbers = 0;
  for (std::size_t begin = 0; begin <= text.size(); ++numbers) {
    const std::size_t end = std::min(text.find('.', begin), text.size());
    const std::string_view number = text.substr(begin, end - begin);
    if (number.empty() || !std::all_of(number.begin(), number.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return false;
    }
    begin = end + 1;
  }
  return numbers == 3;
}

// "168c52b", "168c52b-dirty" or "unknown".
bool is_commit(std::string_view text) {
  if (text == "unknown") return true;
  if (text.ends_with("-dirty")) text.remove_suffix(6);
  return text.size() >= 7 &&
         std::all_of(text.begin(), text.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

TEST(Version, NamesTheProgramTheVersionAndTheCommit) {
  EXPECT_TRUE(is_version_number(cinemesh::version())) << cinemesh::version();
  EXPECT_TRUE(is_commit(cinemesh::git_commit())) << cinemesh::git_commit();
  EXPECT_FALSE(is_version_number("0.1")) << "the check itself";
  EXPECT_FALSE(is_commit("168c52")) << "the check itself";
  const std::string text = cinemesh::version_string("cinemesh-master");
  EXPECT_EQ(text, "cinemesh-master " + std::string(cinemesh::version()) + " (git " + std::string(cinemesh::git_commit()) + ")");
}

}  // namespace

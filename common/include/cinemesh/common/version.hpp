#pragma once
/// @file
/// The version of cinemesh and the git commit it was built from, as every program's
/// `--version` prints them (library cinemesh_version, cmake/version.cmake).

#include <string>
#include <string_view>

namespace cinemesh {

/// The project's version, PROJECT_VERSION of the top-level CMakeLists.txt: "0.1.0".
std::string_view version();

/// The commit the programs were built from, as `git rev-parse --short HEAD` named it at
/// the last build: "168c52b"; "168c52b-dirty" when tracked files differed from that
/// commit; "unknown" when built without git or outside a git work tree (a tarball).
std::string_view git_commit();

/// What `@p program --version` prints: "cinemesh-master 0.1.0 (git 168c52b)",
/// "cinemesh 0.1.0 (git 168c52b-dirty)" or "cinemesh-hil 0.1.0 (git unknown)".
std::string version_string(std::string_view program);

}  // namespace cinemesh

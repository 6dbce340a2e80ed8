#pragma once
// Runs a program as a user would, for the whole-program tests.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "scratch.hpp"

namespace cinemesh::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

/// Runs @p command_line in a shell; stdout and stderr kept apart.
inline CommandResult run_command(const std::string& command_line) {
  static int runs = 0;
  const std::filesystem::path err_file = std::filesystem::temp_directory_path() /
                                         ("cinemesh_test_" + std::to_string(::getpid()) + "_" + std::to_string(++runs) + ".err");
  const std::string command = command_line + " 2>" + err_file.string();
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  result.err.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  std::filesystem::remove(err_file);
  return result;
}

/// Runs the `cinemesh` executable with @p arguments.
inline CommandResult run(const std::string& arguments) { return run_command(std::string(CINEMESH_BIN) + " " + arguments); }

}  // namespace cinemesh::testing

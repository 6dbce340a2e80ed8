#pragma once
// Runs a helper program (openssl, ip) to completion.

#include <string>
#include <vector>

namespace cinemesh::cli {

/// Runs @p argv (argv[0] looked up in PATH) and returns what it printed on stdout;
/// throws std::runtime_error with its stderr when it cannot start or exits non-zero.
std::string run_program(const std::vector<std::string>& argv);

}  // namespace cinemesh::cli

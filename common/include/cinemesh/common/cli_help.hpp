#pragma once
/// @file
/// What every cinemesh program and subcommand shows on the command line besides its own
/// options: `--version` (program, version, commit) and the example that ends its `--help`.
/// Header-only over CLI11; link cinemesh_version.

#include "cinemesh/common/version.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <string_view>

namespace cinemesh {

/// The last line of a command's `--help`: "Example: " and @p example, a whole command line
/// that runs as written ("cinemesh run --scenario soccer --drones 3 --out out/soccer"). Any
/// @p details (say, a table of the command's actions) come on the lines before it.
inline std::string example_footer(std::string_view example, std::string_view details = {}) {
  std::string footer(details);
  if (!footer.empty() && footer.back() != '\n') footer += '\n';
  footer += "Example: ";
  footer += example;
  return footer;
}

/// Ends @p app's `--help` with example_footer(@p example, @p details); returns @p app.
/// Set it after adding @p app's subcommands: CLI11 copies a footer into the subcommands
/// added after it.
inline CLI::App* set_example(CLI::App* app, std::string_view example, std::string_view details = {}) {
  app->footer(example_footer(example, details));
  return app;
}

/// Gives @p app the flag `--version`, which prints version_string(@p program) and exits 0.
inline void add_version_flag(CLI::App& app, std::string_view program) {
  app.set_version_flag("--version", version_string(program));
}

}  // namespace cinemesh

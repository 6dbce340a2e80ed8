#pragma once
/// @file
/// What every cinemesh program and subcommand does on the command line besides its own
/// options: `--version` (program, version, commit), the example that ends its `--help`, and
/// one way to parse (no NaN or infinity taken for a number, exit 1 on a bad argument).
/// Header-only over CLI11; link cinemesh_version.

#include "cinemesh/common/version.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <optional>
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

/// Makes every floating-point option of @p app and of its subcommands refuse a NaN or an
/// infinity, before any other check of the option: CLI11 reads `nan` and `inf` as numbers,
/// its range checks let a NaN through (every comparison with it is false) and word an
/// infinity's refusal with the largest double in full.
inline void refuse_non_finite_numbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_name().find("FLOAT") == std::string::npos) continue;
    option->transform(CLI::Validator(
        [](std::string& given) -> std::string {
          char* end = nullptr;
          const double value = std::strtod(given.c_str(), &end);
          return end != given.c_str() && !std::isfinite(value) ? "'" + given + "' is not a finite number" : "";
        },
        ""));
  }
  for (CLI::App* subcommand : app.get_subcommands([](CLI::App*) { return true; })) refuse_non_finite_numbers(*subcommand);
}

/// Parses the command line into @p app, refuse_non_finite_numbers first. Returns the exit
/// code when the program ends here: 0 after `--help` or `--version` (printed), 1 after a bad
/// argument (CLI11's message on stderr; the documented code, where CLI11's own are 100 and
/// up); nothing when the program goes on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv) {
  refuse_non_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  return std::nullopt;
}

/// Gives @p app the flag `--version`, which prints version_string(@p program) and exits 0.
inline void add_version_flag(CLI::App& app, std::string_view program) {
  app.set_version_flag("--version", version_string(program));
}

}  // namespace cinemesh

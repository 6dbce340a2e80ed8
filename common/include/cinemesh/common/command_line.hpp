#pragma once
/// @file
/// The command line of every cinemesh program and subcommand: options, flags and
/// subcommands, their checks, `--version` (program, version, commit), the example that ends
/// each `--help`, and one way to parse (no NaN or infinity taken for a number, exit 1 on a
/// bad argument).
///
/// A thin layer over CLI11, compiled once (library cinemesh_command_line): CLI11 is
/// header-only, and every file that includes it compiles its parser and help formatter
/// again, 5-10 s a file. The help texts are CLI11's.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace cinemesh {

/// A check of an option's value, named in its `--help` as CLI11 names it.
class Check {
 public:
  /// A value in [@p low, @p high] ("INT in [1 - 16]").
  static Check range(int low, int high);
  /// A value in [@p low, @p high] ("FLOAT in [0 - 100]").
  static Check range(double low, double high);
  static Check positive_number();      ///< A number > 0.
  static Check non_negative_number();  ///< A number >= 0.
  static Check existing_file();        ///< A file that exists.
  static Check existing_directory();   ///< A folder that exists.
  static Check ipv4();                 ///< A dotted IPv4 address.
  /// One of @p names, exactly.
  static Check one_of(std::vector<std::string> names);
  /// @p check returns why the value is refused, or "" to take it.
  template <typename F>
    requires std::is_invocable_r_v<std::string, F, const std::string&>
  Check(F check)  // NOLINT(google-explicit-constructor): a function is a check
      : kind_(Kind::Function), function_(std::move(check)) {}

  enum class Kind { RangeInt, RangeDouble, PositiveNumber, NonNegativeNumber, ExistingFile, ExistingDirectory, Ipv4, OneOf, Function };

  /// What the check is, for the layer's implementation.
  Kind kind() const { return kind_; }
  double low() const { return low_; }
  double high() const { return high_; }
  const std::vector<std::string>& names() const { return names_; }
  const std::function<std::string(const std::string&)>& function() const { return function_; }

 private:
  explicit Check(Kind kind) : kind_(kind) {}
  Kind kind_;
  double low_ = 0.0, high_ = 0.0;
  std::vector<std::string> names_;
  std::function<std::string(const std::string&)> function_;
};

/// One option or flag of a command; its setters return it, to chain.
class CommandOption {
 public:
  explicit CommandOption(CLI::Option* option) : option_(option) {}
  CommandOption* check(const Check& check);
  CommandOption* required();
  /// Shows the variable's value before parsing as the default in `--help`.
  CommandOption* capture_default_str();
  /// Refused together with @p other.
  CommandOption* excludes(CommandOption* other);
  /// Refused together with the option named @p other ("--no-render").
  CommandOption* excludes(const std::string& other);
  /// Taken only with @p other.
  CommandOption* needs(CommandOption* other);
  /// Splits each value at @p separator ("--at 12,30").
  CommandOption* delimiter(char separator);
  /// Takes exactly @p values values.
  CommandOption* expected(int values);
  /// Calls @p each with every value given, once parsed.
  CommandOption* each(std::function<void(const std::string&)> each);
  /// How many times it was given.
  std::size_t count() const;

 private:
  CLI::Option* option_;
};

/// A program's command line, or one of its subcommands.
class CommandLine {
 public:
  /// A program's: @p description heads its `--help`; @p name, if given, is the program's
  /// name there (default: argv[0]).
  explicit CommandLine(const std::string& description, const std::string& name = "");
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  /// An option that sets @p value (int, double, text, a path, or several of one of them).
  template <typename T>
  CommandOption* add_option(const std::string& name, T& value, const std::string& description = "");
  CommandOption* add_flag(const std::string& name, bool& value, const std::string& description);
  /// A subcommand, owned by this command line.
  CommandLine* add_subcommand(const std::string& name, const std::string& description);
  /// Exactly @p count of its subcommands must be given.
  void require_subcommand(int count);
  /// Every argument after the subcommand's name is left for remaining(), --help too.
  void prefix_command();
  /// No --help of its own (say, a prefix command that hands --help on).
  void remove_help_flag();
  /// `--version`: prints version_string(@p program) and exits 0.
  void add_version_flag(std::string_view program);
  /// Ends `--help` with example_footer(@p example, @p details). Set it after adding the
  /// subcommands: CLI11 copies a footer into the subcommands added after it.
  void set_example(std::string_view example, std::string_view details = {});

  /// Parses the command line. Returns the exit code when the program ends here: 0 after
  /// `--help` or `--version` (printed), 1 after a bad argument (CLI11's message on stderr;
  /// the documented code, where CLI11's own are 100 and up); nothing when it goes on.
  std::optional<int> parse(int argc, const char* const* argv);
  /// After parse: whether this subcommand was given.
  bool parsed() const;
  /// After parse: whether the subcommand @p name was given.
  bool got_subcommand(const std::string& name) const;
  /// After parse: the arguments left (a prefix command's).
  std::vector<std::string> remaining() const;

 private:
  explicit CommandLine(CLI::App* app);
  CommandOption* own(CLI::Option* option);

  std::unique_ptr<CLI::App> owned_;  ///< The program's App; a subcommand's is its parent's.
  CLI::App* app_;
  std::vector<std::unique_ptr<CommandOption>> options_;
  std::vector<std::unique_ptr<CommandLine>> subcommands_;
};

/// The last line of a command's `--help`: "Example: " and @p example, a whole command line
/// that runs as written ("cinemesh run --scenario soccer --drones 3 --out out/soccer"). Any
/// @p details (say, a table of the command's actions) come on the lines before it.
std::string example_footer(std::string_view example, std::string_view details = {});

}  // namespace cinemesh

// The command-line layer over CLI11: the one file of the project that compiles CLI11.

#include "cinemesh/common/command_line.hpp"

#include "cinemesh/common/version.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>

namespace cinemesh {

Check Check::range(int low, int high) {
  Check c(Kind::RangeInt);
  c.low_ = low;
  c.high_ = high;
  return c;
}
Check Check::range(double low, double high) {
  Check c(Kind::RangeDouble);
  c.low_ = low;
  c.high_ = high;
  return c;
}
Check Check::positive_number() { return Check(Kind::PositiveNumber); }
Check Check::non_negative_number() { return Check(Kind::NonNegativeNumber); }
Check Check::existing_file() { return Check(Kind::ExistingFile); }
Check Check::existing_directory() { return Check(Kind::ExistingDirectory); }
Check Check::ipv4() { return Check(Kind::Ipv4); }
Check Check::one_of(std::vector<std::string> names) {
  Check c(Kind::OneOf);
  c.names_ = std::move(names);
  return c;
}

namespace {

CLI::Validator validator_of(const Check& check) {
  switch (check.kind()) {
    case Check::Kind::RangeInt:
      return CLI::Range(static_cast<int>(check.low()), static_cast<int>(check.high()));
    case Check::Kind::RangeDouble:
      return CLI::Range(check.low(), check.high());
    case Check::Kind::PositiveNumber:
      return CLI::PositiveNumber;
    case Check::Kind::NonNegativeNumber:
      return CLI::NonNegativeNumber;
    case Check::Kind::ExistingFile:
      return CLI::ExistingFile;
    case Check::Kind::ExistingDirectory:
      return CLI::ExistingDirectory;
    case Check::Kind::Ipv4:
      return CLI::ValidIPV4;
    case Check::Kind::OneOf:
      return CLI::IsMember(check.names());
    case Check::Kind::Function:
      break;
  }
  return CLI::Validator(check.function(), "");
}

/// Every floating-point option of @p app and of its subcommands refuses a NaN or an
/// infinity, before any other check of the option: CLI11 reads `nan` and `inf` as numbers,
/// its range checks let a NaN through (every comparison with it is false) and word an
/// infinity's refusal with the largest double in full.
void refuse_non_finite_numbers(CLI::App& app) {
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

}  // namespace

CommandOption* CommandOption::check(const Check& check) {
  option_->check(validator_of(check));
  return this;
}
CommandOption* CommandOption::required() {
  option_->required();
  return this;
}
CommandOption* CommandOption::capture_default_str() {
  option_->capture_default_str();
  return this;
}
CommandOption* CommandOption::excludes(CommandOption* other) {
  option_->excludes(other->option_);
  return this;
}
CommandOption* CommandOption::excludes(const std::string& other) {
  option_->excludes(other);
  return this;
}
CommandOption* CommandOption::needs(CommandOption* other) {
  option_->needs(other->option_);
  return this;
}
CommandOption* CommandOption::delimiter(char separator) {
  option_->delimiter(separator);
  return this;
}
CommandOption* CommandOption::expected(int values) {
  option_->expected(values);
  return this;
}
CommandOption* CommandOption::each(std::function<void(const std::string&)> each) {
  option_->each(std::move(each));
  return this;
}
std::size_t CommandOption::count() const { return option_->count(); }

CommandLine::CommandLine(const std::string& description, const std::string& name)
    : owned_(std::make_unique<CLI::App>(description, name)), app_(owned_.get()) {}
CommandLine::CommandLine(CLI::App* app) : app_(app) {}
CommandLine::~CommandLine() = default;

CommandOption* CommandLine::own(CLI::Option* option) {
  options_.push_back(std::make_unique<CommandOption>(option));
  return options_.back().get();
}

template <typename T>
CommandOption* CommandLine::add_option(const std::string& name, T& value, const std::string& description) {
  return own(app_->add_option(name, value, description));
}
// The value types the programs take; another is one more line here.
template CommandOption* CommandLine::add_option(const std::string&, int&, const std::string&);
template CommandOption* CommandLine::add_option(const std::string&, std::uint16_t&, const std::string&);
template CommandOption* CommandLine::add_option(const std::string&, double&, const std::string&);
template CommandOption* CommandLine::add_option(const std::string&, std::string&, const std::string&);
template CommandOption* CommandLine::add_option(const std::string&, std::filesystem::path&, const std::string&);
template CommandOption* CommandLine::add_option(const std::string&, std::vector<std::string>&, const std::string&);
template CommandOption* CommandLine::add_option(const std::string&, std::vector<double>&, const std::string&);
template CommandOption* CommandLine::add_option(const std::string&, std::vector<int>&, const std::string&);
template CommandOption* CommandLine::add_option(const std::string&, std::vector<std::filesystem::path>&, const std::string&);

CommandOption* CommandLine::add_flag(const std::string& name, bool& value, const std::string& description) {
  return own(app_->add_flag(name, value, description));
}

CommandLine* CommandLine::add_subcommand(const std::string& name, const std::string& description) {
  subcommands_.push_back(std::unique_ptr<CommandLine>(new CommandLine(app_->add_subcommand(name, description))));
  return subcommands_.back().get();
}

void CommandLine::require_subcommand(int count) { app_->require_subcommand(count); }
void CommandLine::prefix_command() { app_->prefix_command(); }
void CommandLine::remove_help_flag() { app_->set_help_flag(); }
void CommandLine::add_version_flag(std::string_view program) { app_->set_version_flag("--version", version_string(program)); }
void CommandLine::set_example(std::string_view example, std::string_view details) {
  app_->footer(example_footer(example, details));
}

std::optional<int> CommandLine::parse(int argc, const char* const* argv) {
  refuse_non_finite_numbers(*app_);
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app_->exit(e) == 0 ? 0 : 1;
  }
  return std::nullopt;
}

bool CommandLine::parsed() const { return app_->parsed(); }
bool CommandLine::got_subcommand(const std::string& name) const { return app_->got_subcommand(name); }
std::vector<std::string> CommandLine::remaining() const { return app_->remaining(); }

std::string example_footer(std::string_view example, std::string_view details) {
  std::string footer(details);
  if (!footer.empty() && footer.back() != '\n') footer += '\n';
  footer += "Example: ";
  footer += example;
  return footer;
}

}  // namespace cinemesh

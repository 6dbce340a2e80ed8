// cinemesh::CommandLine: every program's options, checks, subcommands and exit codes.

#include "cinemesh/common/command_line.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace {

using cinemesh::Check;
using cinemesh::CommandLine;

/// Parses "program ARGS..." into @p line; its stderr into @p err.
std::optional<int> parse(CommandLine& line, std::vector<const char*> args, std::string& err) {
  args.insert(args.begin(), "program");
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const std::optional<int> stop = line.parse(static_cast<int>(args.size()), args.data());
  err = testing::internal::GetCapturedStderr();
  testing::internal::GetCapturedStdout();
  return stop;
}

TEST(CommandLine, SetsTheValuesGivenAndLeavesTheOthers) {
  CommandLine line{"a test program"};
  int drones = 3;
  double pace = 0.0;
  std::string out = "out/run";
  std::vector<std::string> faults;
  bool force = false;
  line.add_option("--drones", drones)->check(Check::range(1, 16));
  line.add_option("--pace", pace)->check(Check::range(0.0, 100.0));
  line.add_option("--out", out);
  auto* fault = line.add_option("--fault", faults);
  line.add_flag("--force", force, "");
  std::string err;
  EXPECT_EQ(parse(line, {"--drones", "5", "--fault", "kill-master@3", "--fault", "link-loss:0.2", "--force"}, err), std::nullopt) << err;
  EXPECT_EQ(drones, 5);
  EXPECT_EQ(pace, 0.0);
  EXPECT_EQ(out, "out/run");
  EXPECT_EQ(faults, (std::vector<std::string>{"kill-master@3", "link-loss:0.2"}));
  EXPECT_EQ(fault->count(), 2U);
  EXPECT_TRUE(force);
}

TEST(CommandLine, ABadArgumentExitsOneNamingTheOption) {
  const auto refused = [](std::vector<const char*> args) {
    CommandLine line{"a test program"};
    int drones = 3;
    double duration = 10.0;
    std::string mode = "cameras";
    bool realtime = false, lockstep = false, secure = false;
    std::string keys;
    line.add_option("--drones", drones)->check(Check::range(1, 16));
    line.add_option("--duration", duration)->check(Check::positive_number());
    line.add_option("--actor", mode)->check(Check::one_of({"cameras", "script"}));
    auto* realtime_flag = line.add_flag("--realtime", realtime, "");
    line.add_flag("--lockstep", lockstep, "")->excludes(realtime_flag);
    auto* secure_flag = line.add_flag("--secure", secure, "");
    line.add_option("--keys", keys)->needs(secure_flag);
    std::string err;
    const std::optional<int> stop = parse(line, std::move(args), err);
    EXPECT_EQ(stop, 1) << err;
    return err;
  };
  EXPECT_NE(refused({"--drones", "17"}).find("--drones: Value 17 not in range 1 to 16"), std::string::npos);
  EXPECT_NE(refused({"--duration", "-1"}).find("--duration"), std::string::npos);
  // CLI11 reads nan and inf as numbers, and its range checks let a NaN through.
  EXPECT_NE(refused({"--duration", "nan"}).find("--duration: 'nan' is not a finite number"), std::string::npos);
  EXPECT_NE(refused({"--duration", "-inf"}).find("'-inf' is not a finite number"), std::string::npos);
  EXPECT_NE(refused({"--actor", "oracle"}).find("--actor"), std::string::npos);
  EXPECT_NE(refused({"--realtime", "--lockstep"}).find("excludes"), std::string::npos);
  EXPECT_NE(refused({"--keys", "k"}).find("--keys requires --secure"), std::string::npos);
  EXPECT_NE(refused({"--no-such-option"}).find("--no-such-option"), std::string::npos);
}

TEST(CommandLine, AFunctionCheckRefusesWithItsOwnWords) {
  CommandLine line{"a test program"};
  std::string team = "cinemesh";
  line.add_option("--team", team)->check([](const std::string& name) {
    return name.find(' ') == std::string::npos ? std::string() : "a team name has no spaces";
  });
  std::string err;
  EXPECT_EQ(parse(line, {"--team", "two words"}, err), 1);
  EXPECT_NE(err.find("a team name has no spaces"), std::string::npos) << err;
  CommandLine again{"a test program"};
  again.add_option("--team", team)->check([](const std::string&) { return std::string(); });
  EXPECT_EQ(parse(again, {"--team", "red"}, err), std::nullopt) << err;
  EXPECT_EQ(team, "red");
}

TEST(CommandLine, HelpAndVersionExitZero) {
  CommandLine line{"a test program"};
  line.add_version_flag("program");
  line.set_example("program --drones 3");
  std::vector<const char*> args{"program", "--help"};
  testing::internal::CaptureStdout();
  EXPECT_EQ(line.parse(static_cast<int>(args.size()), args.data()), 0);
  const std::string help = testing::internal::GetCapturedStdout();
  EXPECT_NE(help.find("a test program"), std::string::npos) << help;
  EXPECT_NE(help.find("Example: program --drones 3"), std::string::npos) << help;
  CommandLine versioned{"a test program"};
  versioned.add_version_flag("program");
  std::string err;
  EXPECT_EQ(parse(versioned, {"--version"}, err), 0);
}

TEST(CommandLine, SubcommandsAndAPrefixCommandsArguments) {
  CommandLine line{"a test program"};
  line.require_subcommand(1);
  CommandLine* bench = line.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  CommandLine* planner = bench->add_subcommand("planner", "hands every argument on");
  planner->prefix_command();
  planner->remove_help_flag();
  CommandLine* hil = bench->add_subcommand("hil", "the bench's speed");
  bool quick = false;
  hil->add_flag("--quick", quick, "");
  std::string err;
  EXPECT_EQ(parse(line, {"bench", "planner", "--quick", "--help"}, err), std::nullopt) << err;
  EXPECT_TRUE(line.got_subcommand("bench"));
  EXPECT_TRUE(planner->parsed());
  EXPECT_FALSE(hil->parsed());
  EXPECT_EQ(planner->remaining(), (std::vector<std::string>{"--quick", "--help"}));
  EXPECT_FALSE(quick);
  CommandLine none{"a test program"};
  none.require_subcommand(1);
  none.add_subcommand("bench", "benchmarks");
  EXPECT_EQ(parse(none, {}, err), 1);
  EXPECT_NE(err.find("A subcommand is required"), std::string::npos) << err;
}

TEST(CommandLine, APathMustExistWhereTheCheckSaysSo) {
  CommandLine line{"a test program"};
  std::filesystem::path scenario;
  std::string folder;
  line.add_option("--scenario", scenario)->check(Check::existing_file())->required();
  line.add_option("--keys", folder)->check(Check::existing_directory());
  std::string err;
  EXPECT_EQ(parse(line, {"--keys", "."}, err), 1);
  EXPECT_NE(err.find("--scenario is required"), std::string::npos) << err;
  const std::string missing = (std::filesystem::temp_directory_path() / "cinemesh-no-such-file.yaml").string();
  EXPECT_EQ(parse(line, {"--scenario", missing.c_str()}, err), 1);
  EXPECT_NE(err.find("--scenario"), std::string::npos) << err;
}

TEST(CommandLine, TheExampleFooterEndsWithTheExample) {
  EXPECT_EQ(cinemesh::example_footer("cinemesh run"), "Example: cinemesh run");
  EXPECT_EQ(cinemesh::example_footer("cinemesh run", "Actions: a table"), "Actions: a table\nExample: cinemesh run");
}

}  // namespace

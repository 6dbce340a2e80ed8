// DDS Security as `cinemesh keys init` sets it up: secure nodes talk; a participant
// without credentials (or with another CA's) neither reads nor injects; a drone's
// credentials publish neither plans nor another drone's state; a node starts from
// its own bundle (`cinemesh keys export`) only. The peers run as separate processes
// (security_peer), on loopback only, each from its own bundle.

#include "command_runner.hpp"

#include "cinemesh/common/topics.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace cinemesh::dds {
namespace {

using namespace std::chrono_literals;
using cinemesh::testing::scratch_path;

/// Long enough for discovery and the handshakes of a secure pair on loopback
/// (it takes well under a second); the refusal checks wait this long for nothing.
constexpr auto kSettle = 3s;

/// Where the suite exports @p identity's bundle of the keys in @p dir.
std::filesystem::path bundle_of(const std::filesystem::path& dir, const std::string& identity) {
  return dir.parent_path() / (dir.filename().string() + "-bundles") / identity;
}

class Security : public ::testing::Test {
 protected:
  // Every case runs as a process of its own (ctest), two at a time: the keys (two
  // CAs, 14 identities, their bundles) are made once per build of `cinemesh`, under a
  // lock, and kept while they are valid (made again after 12 hours).
  static void SetUpTestSuite() {
    setenv("CYCLONEDDS_URI", "file://" CINEMESH_DDS_CONFIG, 1);
    const std::filesystem::path root = CINEMESH_SECURITY_KEYS;
    std::filesystem::create_directories(root);
    const int lock = ::open((root / "lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0600);
    ASSERT_GE(lock, 0) << "cannot open " << (root / "lock");
    ::flock(lock, LOCK_EX);
    keys_ = new std::filesystem::path(root / "team");
    other_ca_ = new std::filesystem::path(root / "other-ca");
    const std::filesystem::path ready = root / "ready";
    // Made again by a newer `cinemesh` too: its permissions may grant otherwise.
    const bool fresh = std::filesystem::exists(ready) &&
                       std::filesystem::last_write_time(ready) > std::filesystem::file_time_type::clock::now() - 12h &&
                       std::filesystem::last_write_time(ready) > std::filesystem::last_write_time(CINEMESH_BIN);
    if (!fresh) {
      std::filesystem::remove(ready);
      for (const auto* dir : {keys_, other_ca_}) {
        std::filesystem::remove_all(*dir);
        std::filesystem::remove_all(bundle_of(*dir, "x").parent_path());
        const auto made = cinemesh::testing::run("keys init " + dir->string() + " --drones 2 --days 1");
        ASSERT_EQ(made.exit_code, 0) << made.err;
        for (const char* identity : {"bench", "master", "ground", "standby-0", "standby-1", "drone-0", "drone-1"}) {
          const auto exported = cinemesh::testing::run("keys export " + dir->string() + " --for " + identity + " " +
                                                       bundle_of(*dir, identity).string());
          ASSERT_EQ(exported.exit_code, 0) << exported.err;
        }
      }
      std::ofstream(ready) << "made by security_tests\n";
    }
    ::flock(lock, LOCK_UN);
    ::close(lock);
  }
  static void TearDownTestSuite() {
    delete keys_;
    delete other_ca_;
  }
  // Domains 201..230, which `cinemesh run` never takes (an open flight's plans would reach the
  // unauthenticated readers), and two tests with different offsets (1..9) never share one.
  static dds_domainid_t fresh_domain(int offset) {
    return static_cast<dds_domainid_t>(201 + (3 * offset + ::getpid() % 3) % 30);
  }
  static Credentials as(const std::string& identity) { return Credentials{bundle_of(*keys_, identity), identity}; }

  static std::filesystem::path* keys_;
  static std::filesystem::path* other_ca_;
};
std::filesystem::path* Security::keys_ = nullptr;
std::filesystem::path* Security::other_ca_ = nullptr;

/// What each peer printed: its role's counts ({"read-plans", {received, accepted}}).
struct PeerCounts {
  std::map<std::string, std::pair<int, int>> by_role;
  std::string output;
  std::pair<int, int> operator[](const std::string& role) const {
    const auto found = by_role.find(role);
    return found == by_role.end() ? std::pair{-1, -1} : found->second;
  }
};

/// Runs the peers (security_peer argument lines) side by side on a fresh domain for
/// kSettle and gathers their counts.
PeerCounts run_peers(dds_domainid_t domain, const std::vector<std::string>& peers) {
  std::string line;
  for (const std::string& p : peers) {
    line += std::string(CINEMESH_SECURITY_PEER) + " " + p + " --domain " + std::to_string(domain) + " --seconds " +
            std::to_string(std::chrono::duration_cast<std::chrono::seconds>(kSettle).count()) + " & ";
  }
  const auto result = cinemesh::testing::run_command(line + "wait");
  PeerCounts counts;
  counts.output = result.out + result.err;
  std::istringstream lines(result.out);
  for (std::string text; std::getline(lines, text);) {
    const auto colon = text.find(':');
    int first = -1, second = -1;
    if (colon == std::string::npos) continue;
    if (std::sscanf(text.c_str() + colon + 1, " wrote %d, matched %d", &first, &second) == 2 ||
        std::sscanf(text.c_str() + colon + 1, " received %d, accepted %d", &first, &second) == 2) {
      counts.by_role[text.substr(0, colon) + (counts.by_role.count(text.substr(0, colon)) ? "#2" : "")] = {first, second};
    }
  }
  return counts;
}

std::string keys_as(const std::filesystem::path& dir, const std::string& identity) {
  return "--keys " + bundle_of(dir, identity).string() + " --as " + identity;
}

TEST_F(Security, SecureNodesTalkAndAnUnauthenticatedReaderGetsNothing) {
  const PeerCounts c = run_peers(fresh_domain(1), {"write-plans " + keys_as(*keys_, "master"),
                                                   "read-plans " + keys_as(*keys_, "drone-0"), "read-plans"});
  // The two readers print in either order: one got the plans (the secure drone), the other none.
  const auto a = c["read-plans"], b = c["read-plans#2"];
  EXPECT_EQ(std::min(a.first, b.first), 0) << "the unauthenticated reader got plans\n" << c.output;
  EXPECT_GT(std::max(a.first, b.first), 10) << "the positive control: secure peers exchange plans\n" << c.output;
  EXPECT_EQ(c["write-plans"].second, 1) << "the master's writer matched only the secure drone\n" << c.output;
}

TEST_F(Security, AnUnauthenticatedWriterInjectsNoPlan) {
  const PeerCounts c = run_peers(fresh_domain(2), {"write-plans", "read-plans " + keys_as(*keys_, "drone-0")});
  EXPECT_GT(c["write-plans"].first, 10) << c.output;
  EXPECT_EQ(c["write-plans"].second, 0) << c.output;
  EXPECT_EQ(c["read-plans"].first, 0) << "a secure drone took an unauthenticated plan\n" << c.output;
}

TEST_F(Security, CredentialsOfAnotherAuthorityAreRefused) {
  const PeerCounts c = run_peers(fresh_domain(3), {"write-plans " + keys_as(*keys_, "master"),
                                                   "read-plans " + keys_as(*other_ca_, "drone-0")});
  EXPECT_EQ(c["read-plans"].first, 0) << "a drone certified by another CA got the master's plans\n" << c.output;
}

TEST_F(Security, AnUnauthenticatedReaderGetsNoDroneState) {
  const PeerCounts c = run_peers(fresh_domain(4), {"write-states --partition drone-0 --drone 0 " + keys_as(*keys_, "drone-0"),
                                                   "read-states", "read-states " + keys_as(*keys_, "master")});
  const auto a = c["read-states"], b = c["read-states#2"];
  EXPECT_EQ(std::min(a.first, b.first), 0) << "the unauthenticated reader got states\n" << c.output;
  EXPECT_GT(std::max(a.second, b.second), 10) << "the master accepted drone 0's own states\n" << c.output;
}

TEST_F(Security, AStateClaimingAnotherDroneIsRejectedByItsPartition) {
  // Drone 1 may write only in its partition; there it says it is drone 0.
  const PeerCounts c = run_peers(fresh_domain(5), {"write-states --partition drone-1 --drone 0 " + keys_as(*keys_, "drone-1"),
                                                   "read-states " + keys_as(*keys_, "master")});
  EXPECT_GT(c["read-states"].first, 10) << c.output;
  EXPECT_EQ(c["read-states"].second, 0) << "the master accepted drone 1's forged states of drone 0\n" << c.output;
}

Qos plan_qos() {
  Qos qos;
  qos.reliable().keep_last(1);
  return qos;
}

// The access control plugin refuses the writers themselves (one participant in this process).
TEST_F(Security, ADroneMayNotPublishAPlanNorAnotherDronesState) {
  const dds_domainid_t domain = fresh_domain(4);
  const Participant drone(domain, as("drone-1"));
  const Topic<cinemesh_msg_Plan> plans(drone, topic::kPlan, plan_qos());
  try {
    const Writer<cinemesh_msg_Plan> forged(drone, plans, plan_qos());
    FAIL() << "drone 1's credentials made a plan writer";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << e.what();
  }
  Qos states_qos;
  states_qos.reliable().keep_last(1);
  const Topic<cinemesh_msg_DroneState> states(drone, topic::kDroneState, states_qos);
  Qos as_drone_0(states_qos);
  as_drone_0.partition(drone_partition(0));
  try {
    const Writer<cinemesh_msg_DroneState> forged(drone, states, as_drone_0);
    FAIL() << "drone 1's credentials made a writer in drone 0's partition";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << e.what();
  }
  Qos own(states_qos);
  own.partition(drone_partition(1));
  EXPECT_NO_THROW(Writer<cinemesh_msg_DroneState>(drone, states, own)) << "its own state, in its own partition";
}

// Only the ground station's operator changes the planners' settings.
TEST_F(Security, OnlyTheGroundStationMayPublishOperatorSettings) {
  const dds_domainid_t domain = fresh_domain(7);
  Qos qos;
  qos.reliable().transient_local().keep_last(1).partition(team_partition(kDefaultTeam));
  for (const char* identity : {"drone-0", "master", "bench"}) {
    const Participant intruder(domain, as(identity));
    const Topic<cinemesh_msg_OperatorSettings> topic(intruder, topic::kOperator, qos);
    try {
      const Writer<cinemesh_msg_OperatorSettings> forged(intruder, topic, qos);
      ADD_FAILURE() << identity << "'s credentials made an operator settings writer";
    } catch (const DdsError& e) {
      EXPECT_EQ(e.code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << identity << ": " << e.what();
    }
  }
  const Participant ground(domain, as("ground"));
  const Topic<cinemesh_msg_OperatorSettings> topic(ground, topic::kOperator, qos);
  EXPECT_NO_THROW(Writer<cinemesh_msg_OperatorSettings>(ground, topic, qos)) << "the operator's own credentials";
}

// Only the ground station's operator commands the mission, and only the planners (the
// master and the standbys) publish its state: the writers with the QoS the nodes use
// (dds::Topics' command_qos; mission_qos with a planner's ownership strength).
TEST_F(Security, OnlyTheGroundStationCommandsTheMissionAndOnlyPlannersPublishItsState) {
  const dds_domainid_t domain = fresh_domain(8);
  for (const char* identity : {"drone-0", "master", "bench"}) {
    const Topics intruder(domain, as(identity));
    try {
      const Writer<cinemesh_msg_MissionCommand> forged(intruder.participant, intruder.mission_command, intruder.command_qos);
      ADD_FAILURE() << identity << "'s credentials made a mission command writer";
    } catch (const DdsError& e) {
      EXPECT_EQ(e.code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << identity << ": " << e.what();
    }
  }
  for (const char* identity : {"drone-0", "ground", "bench"}) {
    const Topics intruder(domain, as(identity));
    Qos strongest(intruder.mission_qos);
    strongest.exclusive_ownership(kMasterStrength);
    try {
      const Writer<cinemesh_msg_MissionState> forged(intruder.participant, intruder.mission, strongest);
      ADD_FAILURE() << identity << "'s credentials made a mission state writer";
    } catch (const DdsError& e) {
      EXPECT_EQ(e.code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << identity << ": " << e.what();
    }
  }
  // One participant at a time: this process's secure participants on a domain take the
  // access control of the first one alive (the nodes each have one).
  {
    const Topics ground(domain, as("ground"));
    EXPECT_NO_THROW(Writer<cinemesh_msg_MissionCommand>(ground.participant, ground.mission_command, ground.command_qos))
        << "the operator's own credentials";
  }
  for (const auto& [identity, strength] : {std::pair{"master", kMasterStrength}, std::pair{"standby-0", kStandbyStrength}}) {
    const Topics planner(domain, as(identity));
    Qos qos(planner.mission_qos);
    qos.exclusive_ownership(strength);
    EXPECT_NO_THROW(Writer<cinemesh_msg_MissionState>(planner.participant, planner.mission, qos))
        << identity << ": a planner's own credentials";
  }
}

TEST_F(Security, MissingCredentialsAreNamed) {
  // A bundle of the team's shared files only.
  const std::filesystem::path shared = scratch_path("security_shared");
  std::filesystem::copy(bundle_of(*keys_, "drone-0"), shared, std::filesystem::copy_options::recursive);
  std::filesystem::remove_all(shared / "drone-0");
  try {
    const Participant p(fresh_domain(6), Credentials{shared, "drone-7"});
    FAIL() << "a participant for an identity the keys do not have";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("drone-7/identity.pem"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(shared);
}

/// Every file under @p dir, relative to it, sorted.
std::vector<std::string> files_in(const std::filesystem::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(std::filesystem::relative(entry.path(), dir).string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST_F(Security, AnExportedBundleHoldsOnlyWhatItsNodeNeeds) {
  const std::filesystem::path bundle = bundle_of(*keys_, "drone-0");
  EXPECT_EQ(files_in(bundle), (std::vector<std::string>{"ca.pem", "drone-0/identity.key", "drone-0/identity.pem", "governance.p7s",
                                                        "permissions.p7s"}));
  const auto key_perms = std::filesystem::status(bundle / "drone-0" / "identity.key").permissions();
  EXPECT_EQ(key_perms & std::filesystem::perms::all, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);

  const std::filesystem::path out = scratch_path("security_export");
  const auto unknown = cinemesh::testing::run("keys export " + keys_->string() + " --for drone-9 " + out.string());
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("has no identity 'drone-9' (it has: bench, drone-0, drone-1, ground, master, standby-0, standby-1)"),
            std::string::npos)
      << unknown.err;
  const auto from_a_bundle = cinemesh::testing::run("keys export " + bundle.string() + " --for master " + out.string());
  EXPECT_EQ(from_a_bundle.exit_code, 1) << "a bundle holds no other identity to export";
  EXPECT_NE(from_a_bundle.err.find("has no identity 'master' (it has: drone-0)"), std::string::npos) << from_a_bundle.err;
  ASSERT_EQ(cinemesh::testing::run("keys export " + keys_->string() + " --for master " + out.string()).exit_code, 0);
  const auto again = cinemesh::testing::run("keys export " + keys_->string() + " --for ground " + out.string());
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("is not empty; --force"), std::string::npos) << again.err;
  ASSERT_EQ(cinemesh::testing::run("keys export " + keys_->string() + " --for ground " + out.string() + " --force").exit_code, 0);
  EXPECT_EQ(files_in(out).size(), 5U) << "--force replaces the bundle, it does not add to it";
  std::filesystem::remove_all(out);
}

TEST_F(Security, ANodeRefusesAFolderWithOtherIdentitiesPrivateKeys) {
  try {
    const Participant p(fresh_domain(7), Credentials{*keys_, "master"});
    FAIL() << "a participant from the team's whole folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds the CA's private key (ca.key)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cinemesh keys export"), std::string::npos) << e.what();
  }
  // The whole folder without ca.key, as the README used to say to copy it.
  const std::filesystem::path copied = scratch_path("security_copied");
  std::filesystem::copy(*keys_, copied, std::filesystem::copy_options::recursive);
  std::filesystem::remove(copied / "ca.key");
  try {
    const Participant p(fresh_domain(7), Credentials{copied, "master"});
    FAIL() << "a participant from a folder with every identity's key";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds the private keys of 6 other identities (bench, drone-0, drone-1, ground, ...)"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(copied);
}

}  // namespace
}  // namespace cinemesh::dds

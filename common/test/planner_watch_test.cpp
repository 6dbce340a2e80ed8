// The planner watch on loopback: planners of this team at their own strengths pass;
// another team's planner, and a second one at a strength of this team's, are reported
// once each, with why; a planner that comes back after its first one has gone is not.

#include "cinemesh/common/planner_watch.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <thread>
#include <unistd.h>

namespace cinemesh::dds {
namespace {

using namespace std::chrono_literals;

/// A planner: its own participant, writing the mission state as a planner does.
struct Planner {
  Planner(dds_domainid_t domain, const std::string& team, int strength) : topics(domain, std::nullopt, team) {
    Qos qos(topics.mission_qos);
    qos.exclusive_ownership(strength);
    writer = std::make_unique<Writer<cinemesh_msg_MissionState>>(topics.participant, topics.mission, qos);
  }
  Topics topics;
  std::unique_ptr<Writer<cinemesh_msg_MissionState>> writer;
};

/// What the watch reports within @p wait.
std::vector<ReportedPlanner> reports_within(PlannerWatch& watch, std::chrono::milliseconds wait) {
  std::vector<ReportedPlanner> all;
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (std::chrono::steady_clock::now() < deadline) {
    for (ReportedPlanner& r : watch.poll()) all.push_back(std::move(r));
    std::this_thread::sleep_for(20ms);
  }
  return all;
}

class PlannerWatchTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("CYCLONEDDS_URI", "file://" CINEMESH_DDS_CONFIG, 1); }
  static dds_domainid_t fresh_domain() { return static_cast<dds_domainid_t>(100 + (::getpid() + 37) % 100); }
};

TEST_F(PlannerWatchTest, NamesAnotherTeamsPlannerAndASecondMasterButNotTheTeam) {
  const dds_domainid_t domain = fresh_domain();
  const Topics drone(domain, std::nullopt, "alpha");
  PlannerWatch watch(drone, "alpha");
  const Planner master(domain, "alpha", kMasterStrength);
  const Planner standby(domain, "alpha", kStandbyStrength - 1);
  EXPECT_TRUE(reports_within(watch, 1500ms).empty()) << "the team's master and standby-1";

  const Planner outsider(domain, "beta", kMasterStrength);
  std::vector<ReportedPlanner> seen = reports_within(watch, 1500ms);
  ASSERT_EQ(seen.size(), 1U);
  EXPECT_EQ(seen[0].partition, "team-beta");
  EXPECT_EQ(seen[0].claims, "master");
  EXPECT_EQ(seen[0].participant.size(), 32U);
  EXPECT_NE(seen[0].why.find("not of this team: it writes in partition 'team-beta', this team in 'team-alpha'"), std::string::npos)
      << seen[0].why;
  EXPECT_NE(seen[0].describe().find("never flown"), std::string::npos);

  const Planner second_master(domain, "alpha", kMasterStrength);
  seen = reports_within(watch, 1500ms);
  ASSERT_EQ(seen.size(), 1U);
  EXPECT_EQ(seen[0].partition, "team-alpha");
  EXPECT_NE(seen[0].why.find("a second master (the first: "), std::string::npos) << seen[0].why;
  EXPECT_EQ(watch.reported().size(), 2U);

  // A reader of the team's mission matches its planners and the second master; only its writer is a reported one.
  const Reader<cinemesh_msg_MissionState> missions(drone.participant, drone.mission, drone.mission_qos);
  std::vector<dds_instance_handle_t> writers(8);
  dds_return_t matched = 0;
  for (int k = 0; k < 100 && matched < 3; ++k) {
    std::this_thread::sleep_for(20ms);
    matched = dds_get_matched_publications(missions.get(), writers.data(), writers.size());
  }
  ASSERT_EQ(matched, 3) << "the team's master and standby, and the second master";
  int reported = 0;
  for (dds_return_t k = 0; k < matched; ++k) reported += watch.from_reported(missions.get(), writers[static_cast<std::size_t>(k)]) ? 1 : 0;
  EXPECT_EQ(reported, 1);
}

TEST_F(PlannerWatchTest, APlannerStartedAgainAfterItsFirstWentIsNotReported) {
  const dds_domainid_t domain = fresh_domain();
  const Topics drone(domain, std::nullopt, "alpha");
  PlannerWatch watch(drone, "alpha");
  auto standby = std::make_unique<Planner>(domain, "alpha", kStandbyStrength);
  EXPECT_TRUE(reports_within(watch, 1000ms).empty());
  standby.reset();  // its companion computer restarts
  EXPECT_TRUE(reports_within(watch, 500ms).empty());
  const Planner again(domain, "alpha", kStandbyStrength);
  EXPECT_TRUE(reports_within(watch, 1500ms).empty()) << "the same standby, started again";
}

TEST(PlannerOfStrength, NamesThePlannerAStrengthIs) {
  EXPECT_EQ(planner_of_strength(kMasterStrength), "master");
  EXPECT_EQ(planner_of_strength(kStandbyStrength), "standby-0");
  EXPECT_EQ(planner_of_strength(kStandbyStrength - 3), "standby-3");
  EXPECT_EQ(planner_of_strength(7), "strength 7");
}

}  // namespace
}  // namespace cinemesh::dds

// The DDS layer on loopback (the project's loopback-only configuration).

#include "cinemesh/common/dds.hpp"
#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/topics.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <thread>
#include <unistd.h>

namespace cinemesh::dds {
namespace {

using namespace std::chrono_literals;

// Every DDS test runs on loopback only, in a domain of its own.
class DdsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("CYCLONEDDS_URI", "file://" CINEMESH_DDS_CONFIG, 1); }
  static dds_domainid_t fresh_domain() { return static_cast<dds_domainid_t>(100 + ::getpid() % 100); }
};

TEST_F(DdsTest, APlanCrossesBetweenTwoParticipants) {
  const dds_domainid_t domain = fresh_domain();
  const Participant master(domain);
  const Participant onboard(domain);
  Qos qos;
  qos.reliable().transient_local().keep_last(1);
  const Topic<cinemesh_msg_Plan> master_topic(master, "cinemesh/plan", qos);
  const Topic<cinemesh_msg_Plan> onboard_topic(onboard, "cinemesh/plan", qos);
  const Writer<cinemesh_msg_Plan> writer(master, master_topic, qos);
  const Reader<cinemesh_msg_Plan> reader(onboard, onboard_topic, qos);
  WaitSet waitset(onboard);
  waitset.attach(reader);
  for (int i = 0; i < 200 && writer.matched() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(writer.matched(), 1) << "discovery over loopback";

  cinemesh_msg_Vector3 points[3] = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  cinemesh_msg_DroneWaypoints drone{};
  drone.drone = 2;
  drone.waypoints._buffer = points;
  drone.waypoints._length = 3;
  drone.waypoints._maximum = 3;
  cinemesh_msg_Plan plan{};
  plan.master = 0;
  plan.counter = 41;
  plan.stamp = 12.5;
  plan.step_dt = 2.0;
  plan.drones._buffer = &drone;
  plan.drones._length = 1;
  plan.drones._maximum = 1;
  writer.write(plan);

  ASSERT_TRUE(waitset.wait(2000ms));
  int received = 0;
  reader.take([&](const cinemesh_msg_Plan& got) {
    ++received;
    EXPECT_EQ(got.counter, 41U);
    EXPECT_DOUBLE_EQ(got.stamp, 12.5);
    ASSERT_EQ(got.drones._length, 1U);
    EXPECT_EQ(got.drones._buffer[0].drone, 2);
    ASSERT_EQ(got.drones._buffer[0].waypoints._length, 3U);
    EXPECT_DOUBLE_EQ(got.drones._buffer[0].waypoints._buffer[2].z, 9.0);
  });
  EXPECT_EQ(received, 1);
}

TEST_F(DdsTest, AScreenThatJoinsLateGetsTheMastersCutsOnly) {
  // The director's cut is state: a ground station started mid-shoot shows the live camera
  // without waiting for the next cut (cinemesh/cut is transient local), and of the
  // planners' directors it hears the strongest's (exclusive ownership, as the plans).
  const dds_domainid_t domain = static_cast<dds_domainid_t>(fresh_domain() + 1);
  const Topics master(domain), standby(domain);
  Qos strong(master.cut_qos), weak(standby.cut_qos);
  strong.exclusive_ownership(kMasterStrength);
  weak.exclusive_ownership(kStandbyStrength);
  const Writer<cinemesh_msg_DirectorCut> master_cuts(master.participant, master.cut, strong);
  const Writer<cinemesh_msg_DirectorCut> standby_cuts(standby.participant, standby.cut, weak);
  const auto cut = [](int planner, std::uint32_t counter, double stamp, int camera) {
    return msg::to_message(msg::DirectorCut{planner, counter, stamp, camera, 0.6, 4, 3, 0.5, false});
  };
  master_cuts.write(cut(0, 150, 3.0, 1));
  standby_cuts.write(cut(1, 151, 3.02, 0));
  master_cuts.write(cut(0, 375, 7.5, 2));
  const Topics screen(domain);
  const Reader<cinemesh_msg_DirectorCut> live(screen.participant, screen.cut, screen.cut_qos);
  WaitSet waitset(screen.participant);
  waitset.attach(live);
  // (A late joiner may hear the standby's history before it has discovered the master's
  // writer; once it has, ownership leaves it the master's cuts only.)
  std::vector<std::pair<int, int>> heard;  // planner, camera
  for (int k = 0; k < 20 && (heard.empty() || heard.back() != std::pair{0, 2}); ++k) {
    waitset.wait(200ms);
    live.take([&](const cinemesh_msg_DirectorCut& c) { heard.emplace_back(c.planner, c.camera); });
  }
  ASSERT_FALSE(heard.empty()) << "the current cut, from the writer's history";
  EXPECT_EQ(heard.back(), (std::pair{0, 2})) << "the master's live one comes last";
  standby_cuts.write(cut(1, 400, 8.0, 0));
  std::this_thread::sleep_for(300ms);
  live.take([&](const cinemesh_msg_DirectorCut& c) { heard.emplace_back(c.planner, c.camera); });
  EXPECT_EQ(heard.back(), (std::pair{0, 2})) << "a standby's cut while the master's writer is alive";
}

TEST_F(DdsTest, ErrorsNameTheCallAndTheReason) {
  try {
    const Participant participant(static_cast<dds_domainid_t>(100000));  // far past the port range
    FAIL() << "a participant on domain 100000";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("dds_create_participant failed"), std::string::npos) << e.what();
    EXPECT_LT(e.code(), 0);
  }
}

}  // namespace
}  // namespace cinemesh::dds

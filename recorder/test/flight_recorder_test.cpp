// The flight recorder on a DDS domain of its own: every sample in the file, by topic
// and partition, decodable back into what was written; a disk that fills mid-flight.

#include "cinemesh/recorder/cdr.hpp"
#include "cinemesh/recorder/flight_recorder.hpp"
#include "cinemesh/recorder/mcap.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include "scratch.hpp"

#include <csignal>
#include <cstdint>
#include <stdexcept>
#include <thread>

namespace cinemesh::recorder {
namespace {

using cinemesh::testing::scratch_path;

using namespace std::chrono_literals;

class FlightRecorderTest : public ::testing::Test {
 protected:
  // A domain no other process on this machine is on: the recorder takes every sample of
  // its domain, a concurrent test's or flight's too (CI, 2026-12-24: 3001 of 3000).
  static dds_domainid_t fresh_domain(int offset) {
    return dds::unused_domain(150, 50, static_cast<unsigned>(::getpid() + offset));
  }
};

// Waits until @p writer has matched a reader (the recorder's).
template <typename W>
void wait_matched(const W& writer) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (writer.matched() == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  ASSERT_GT(writer.matched(), 0);
}

// Polls @p recorder until @p topic has @p count samples, for at most 10 s.
void poll_until(FlightRecorder& recorder, const std::string& topic, std::uint64_t count) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (recorder.tallies()[topic].received < count && std::chrono::steady_clock::now() < deadline) recorder.poll(50ms);
}

cinemesh_msg_DroneState state_of(int drone, int i) {
  cinemesh_msg_DroneState s{};
  s.drone = drone;
  s.stamp = 0.02 * i;
  s.position = {1.0 * i, -2.0, 3.5};
  s.yaw = 0.1 * i;
  s.battery_percent = 90;
  return s;
}

TEST_F(FlightRecorderTest, RecordsEverySampleByTopicAndPartitionAsItTravelled) {
  const dds_domainid_t domain = fresh_domain(0);
  const auto file = scratch_path("flight.mcap");
  FlightRecorder recorder(domain, file, std::nullopt);
  EXPECT_EQ(recorder.topics().size(), 17U);
  const dds::Topics team(domain);
  dds::Qos drone1(team.state_qos);
  drone1.partition(dds::drone_partition(1));
  const dds::Writer<cinemesh_msg_DroneState> states(team.participant, team.drone_state, drone1);
  dds::Qos master(team.plan_qos);
  master.exclusive_ownership(dds::kMasterStrength);
  const dds::Writer<cinemesh_msg_Plan> plans(team.participant, team.plan, master);
  wait_matched(states);
  wait_matched(plans);
  constexpr int kStates = 300, kPlans = 40;
  for (int i = 0; i < kStates; ++i) states.write(state_of(1, i));
  for (int i = 0; i < kPlans; ++i) {
    cinemesh_msg_Plan plan{};
    plan.counter = static_cast<std::uint32_t>(i + 1);
    plan.stamp = 0.2 * i;
    plans.write(plan);
  }
  poll_until(recorder, dds::topic::kDroneState, kStates);
  poll_until(recorder, dds::topic::kPlan, kPlans);
  ASSERT_TRUE(recorder.finish()) << recorder.failure();
  const auto tallies = recorder.tallies();
  EXPECT_EQ(tallies.at(dds::topic::kDroneState).received, static_cast<std::uint64_t>(kStates));
  EXPECT_EQ(tallies.at(dds::topic::kDroneState).written, static_cast<std::uint64_t>(kStates));
  EXPECT_EQ(tallies.at(dds::topic::kPlan).written, static_cast<std::uint64_t>(kPlans));
  EXPECT_EQ(tallies.at(dds::topic::kDroneState).dropped, 0U);

  std::map<std::string, int> per_topic;
  std::map<std::string, std::string> partition_of;
  DecodedSample decoded(&cinemesh_msg_DroneState_desc);
  int checked = 0;
  std::uint64_t last_log_time = 0;
  const mcap::ReadResult result = mcap::read(file, [&](const mcap::Schema& schema, const mcap::Channel& channel, const mcap::Message& m) {
    ++per_topic[channel.topic];
    partition_of[channel.topic] = channel.metadata.at("partition");
    EXPECT_EQ(schema.encoding, "omgidl");
    EXPECT_NE(schema.data.find("struct " + schema.name.substr(schema.name.rfind(':') + 1) + " {"), std::string::npos);
    EXPECT_EQ(channel.message_encoding, "cdr");
    EXPECT_GE(m.log_time, last_log_time);
    last_log_time = m.log_time;
    if (channel.topic == dds::topic::kDroneState) {
      std::string why;
      ASSERT_TRUE(decoded.decode(m.data, why)) << why;
      const cinemesh_msg_DroneState expected = state_of(1, checked++);
      EXPECT_EQ(decoded.as<cinemesh_msg_DroneState>().drone, 1);
      EXPECT_DOUBLE_EQ(decoded.as<cinemesh_msg_DroneState>().position.x, expected.position.x);
      EXPECT_DOUBLE_EQ(decoded.as<cinemesh_msg_DroneState>().yaw, expected.yaw);
    }
  });
  EXPECT_TRUE(result.complete) << result.stopped;
  EXPECT_EQ(per_topic[dds::topic::kDroneState], kStates);
  EXPECT_EQ(per_topic[dds::topic::kPlan], kPlans);
  EXPECT_EQ(partition_of[dds::topic::kDroneState], "drone-1");
  EXPECT_EQ(partition_of[dds::topic::kPlan], dds::team_partition(kDefaultTeam));
  EXPECT_EQ(checked, kStates);
}

TEST_F(FlightRecorderTest, DamagedCdrIsRefusedWithAReason) {
  // A plan's CDR from the recorder's own encoding, then cut and corrupted.
  const dds_domainid_t domain = fresh_domain(1);
  const auto file = scratch_path("plan.mcap");
  {
    FlightRecorder recorder(domain, file, std::nullopt);
    const dds::Topics team(domain);
    dds::Qos master(team.plan_qos);
    master.exclusive_ownership(dds::kMasterStrength);
    const dds::Writer<cinemesh_msg_Plan> plans(team.participant, team.plan, master);
    wait_matched(plans);
    cinemesh_msg_Plan plan{};
    cinemesh_msg_DroneWaypoints drones[2]{};
    cinemesh_msg_Vector3 points[3]{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
    drones[0].drone = 0;
    drones[0].waypoints = {3, 3, points, false};
    drones[1].drone = 1;
    plan.drones = {2, 2, drones, false};
    plan.counter = 9;
    plans.write(plan);
    poll_until(recorder, dds::topic::kPlan, 1);
    ASSERT_TRUE(recorder.finish());
  }
  std::string cdr;
  mcap::read(file, [&](const mcap::Schema&, const mcap::Channel&, const mcap::Message& m) { cdr = m.data; });
  ASSERT_FALSE(cdr.empty());
  DecodedSample decoded(&cinemesh_msg_Plan_desc);
  std::string why;
  ASSERT_TRUE(decoded.decode(cdr, why)) << why;
  const auto& plan = decoded.as<cinemesh_msg_Plan>();
  EXPECT_EQ(plan.counter, 9U);
  ASSERT_EQ(plan.drones._length, 2U);
  ASSERT_EQ(plan.drones._buffer[0].waypoints._length, 3U);
  EXPECT_DOUBLE_EQ(plan.drones._buffer[0].waypoints._buffer[2].z, 9.0);
  EXPECT_FALSE(decoded.decode(cdr.substr(0, cdr.size() - 30), why));
  EXPECT_NE(why.find("cinemesh::msg::Plan"), std::string::npos) << why;
  EXPECT_FALSE(decoded.decode(std::string("\x12\x34\0\0", 4), why));
  EXPECT_NE(why.find("encapsulation"), std::string::npos) << why;
}

TEST_F(FlightRecorderTest, ARecorderThatFallsBehindCountsWhatItDrops) {
  // Room for one sample between DDS and the disk: a burst taken at once overflows it.
  const dds_domainid_t domain = fresh_domain(3);
  const auto file = scratch_path("behind.mcap");
  FlightRecorder recorder(domain, file, std::nullopt, RecorderOptions{.max_queue_bytes = 100, .flush_every_s = 2.0, .compress = true});
  const dds::Topics team(domain);
  dds::Qos drone2(team.state_qos);
  drone2.partition(dds::drone_partition(2));
  const dds::Writer<cinemesh_msg_DroneState> states(team.participant, team.drone_state, drone2);
  wait_matched(states);
  constexpr int kBurst = 300;
  for (int i = 0; i < kBurst; ++i) states.write(state_of(2, i));
  std::this_thread::sleep_for(500ms);  // all of it in the reader's cache, taken in one poll
  poll_until(recorder, dds::topic::kDroneState, kBurst);
  ASSERT_TRUE(recorder.finish()) << "falling behind is not a failure of the file";
  const TopicTally tally = recorder.tallies().at(dds::topic::kDroneState);
  EXPECT_EQ(tally.received, static_cast<std::uint64_t>(kBurst));
  EXPECT_GT(tally.dropped, kBurst / 2U);
  EXPECT_EQ(tally.written + tally.dropped, tally.received);
  int read_back = 0;
  mcap::read(file, [&](const mcap::Schema&, const mcap::Channel&, const mcap::Message&) { ++read_back; });
  EXPECT_EQ(static_cast<std::uint64_t>(read_back), tally.written);
}

TEST_F(FlightRecorderTest, ADiskThatFillsStopsTheFileNotTheRecorder) {
  // The file may grow to 80 kB: past it, a write fails as on a full disk (EFBIG, not a signal).
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 80'000;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const dds_domainid_t domain = fresh_domain(2);
  const auto file = scratch_path("full.mcap");
  {
    FlightRecorder recorder(domain, file, std::nullopt, RecorderOptions{.max_queue_bytes = 1U << 20, .flush_every_s = 0.0, .compress = false});
    const dds::Topics team(domain);
    dds::Qos drone0(team.state_qos);
    drone0.partition(dds::drone_partition(0));
    const dds::Writer<cinemesh_msg_DroneState> states(team.participant, team.drone_state, drone0);
    wait_matched(states);
    // A first stretch reaches the disk; then the file outgrows its room.
    constexpr int kFirst = 200, kStates = 3000;  // the first about 40 kB with the schema, all about 400 kB
    for (int i = 0; i < kFirst; ++i) states.write(state_of(0, i));
    poll_until(recorder, dds::topic::kDroneState, kFirst);
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (recorder.tallies()[dds::topic::kDroneState].written < kFirst && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(5ms);
    }
    for (int i = kFirst; i < kStates; ++i) {
      states.write(state_of(0, i));
      if (i % 100 == 0) recorder.poll(1ms);
    }
    poll_until(recorder, dds::topic::kDroneState, kStates);
    EXPECT_FALSE(recorder.finish());
    EXPECT_NE(recorder.failure().find("File too large"), std::string::npos) << recorder.failure();
    const TopicTally tally = recorder.tallies().at(dds::topic::kDroneState);
    EXPECT_EQ(tally.received, static_cast<std::uint64_t>(kStates));
    EXPECT_EQ(tally.written + tally.dropped, tally.received);
    EXPECT_GT(tally.dropped, 0U);
  }
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
  std::signal(SIGXFSZ, old_handler);
  // What reached the disk reads back, up to the chunk that failed.
  int read_back = 0;
  const mcap::ReadResult result = mcap::read(file, [&](const mcap::Schema&, const mcap::Channel&, const mcap::Message&) { ++read_back; });
  EXPECT_FALSE(result.complete);
  EXPECT_GE(read_back, 200);
}

}  // namespace
}  // namespace cinemesh::recorder

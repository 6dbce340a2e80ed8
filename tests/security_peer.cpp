// security_peer: one DDS participant of the security tests, in a process of its own
// (Cyclone DDS shares one domain, and its security, between the participants of a
// process, and delivers between them without the network: a refusal must be
// tested across processes). It writes or reads plans or drone states for a while,
// as an identity of a `cinemesh keys init` folder or with no credentials, and
// prints what it managed: "ROLE: wrote N, matched M" or "ROLE: received N, accepted A".

#include "cinemesh/common/command_line.hpp"
#include "cinemesh/common/topics.hpp"


#include <iostream>
#include <thread>

using namespace cinemesh;
using namespace std::chrono_literals;

// Outside the try/catch(std::exception) below only the command line's set-up can throw: on a
// programming error or out of memory, where std::terminate is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CommandLine app{"security_peer: a participant of the DDS Security tests"};
  std::string role, keys, identity, partition;
  int domain = 0, drone = 0;
  double seconds = 3.0;
  app.add_option("role", role, "write-plans, read-plans, write-states or read-states")
      ->required()
      ->check(Check::one_of({"write-plans", "read-plans", "write-states", "read-states"}));
  app.add_option("--domain", domain)->required();
  app.add_option("--seconds", seconds);
  app.add_option("--keys", keys, "credentials folder; none: an unauthenticated participant");
  app.add_option("--as", identity, "identity in --keys");
  app.add_option("--partition", partition, "the state writer's partition");
  app.add_option("--drone", drone, "the drone id the states claim");
  if (const std::optional<int> stop = app.parse(argc, argv)) return *stop;
  try {
    const dds::Participant participant(static_cast<dds_domainid_t>(domain), dds::credentials_in(keys, identity));
    dds::Qos qos;
    qos.reliable().keep_last(8);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    if (role == "write-plans" || role == "read-plans") {
      qos.partition(dds::team_partition(kDefaultTeam));  // a team's topic, as the nodes have it
      const dds::Topic<cinemesh_msg_Plan> topic(participant, dds::topic::kPlan, qos);
      if (role == "write-plans") {
        const dds::Writer<cinemesh_msg_Plan> writer(participant, topic, qos);
        cinemesh_msg_Vector3 point{1.0, 2.0, 3.0};
        cinemesh_msg_DroneWaypoints waypoints{};
        waypoints.waypoints._buffer = &point;
        waypoints.waypoints._length = waypoints.waypoints._maximum = 1;
        cinemesh_msg_Plan plan{};
        plan.step_dt = 2.0;
        plan.drones._buffer = &waypoints;
        plan.drones._length = plan.drones._maximum = 1;
        int wrote = 0, matched = 0;
        while (std::chrono::steady_clock::now() < end) {
          plan.counter = static_cast<std::uint32_t>(++wrote);
          writer.write(plan);
          matched = std::max(matched, writer.matched());
          std::this_thread::sleep_for(50ms);
        }
        std::cout << role << ": wrote " << wrote << ", matched " << matched << std::endl;
      } else {
        const dds::Reader<cinemesh_msg_Plan> reader(participant, topic, qos);
        int received = 0;
        while (std::chrono::steady_clock::now() < end) {
          std::this_thread::sleep_for(20ms);
          received += reader.take([](const cinemesh_msg_Plan&) {});
        }
        std::cout << role << ": received " << received << ", accepted " << received << std::endl;
      }
      return 0;
    }
    const dds::Topic<cinemesh_msg_DroneState> topic(participant, dds::topic::kDroneState, qos);
    if (role == "write-states") {
      dds::Qos in_partition(qos);
      in_partition.partition(partition);
      const dds::Writer<cinemesh_msg_DroneState> writer(participant, topic, in_partition);
      cinemesh_msg_DroneState state{};
      state.drone = drone;
      int wrote = 0, matched = 0;
      while (std::chrono::steady_clock::now() < end) {
        state.stamp = 0.05 * ++wrote;
        writer.write(state);
        matched = std::max(matched, writer.matched());
        std::this_thread::sleep_for(50ms);
      }
      std::cout << role << ": wrote " << wrote << ", matched " << matched << std::endl;
    } else {
      dds::Qos every(qos);
      every.partition(dds::kEveryDronePartition);
      const dds::Reader<cinemesh_msg_DroneState> reader(participant, topic, every);
      dds::WriterPartitions writers;
      int received = 0, accepted = 0;
      while (std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(20ms);
        reader.take_from([&](const cinemesh_msg_DroneState& m, dds_instance_handle_t writer) {
          std::string why;
          ++received;
          if (dds::from_drone_partition(m.drone, writers, reader.get(), writer, why)) ++accepted;
        });
      }
      std::cout << role << ": received " << received << ", accepted " << accepted << std::endl;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cout << role << ": refused: " << e.what() << std::endl;
    return 1;
  }
}

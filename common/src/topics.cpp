#include "cinemesh/common/topics.hpp"

namespace cinemesh::dds {
namespace {

using std::chrono::milliseconds;

// Writers of the samples the lock-step barrier names keep a few: a lost packet is
// resent from the writer's history, which a newer sample must not have overwritten.
constexpr int kBarrierHistory = 4;

}  // namespace

Topics::Topics(dds_domainid_t domain)
    : participant(domain),
      clock(participant, "cinemesh/clock", clock_qos.reliable().transient_local().keep_last(1).liveliness_automatic(milliseconds(1000))),
      tick_done(participant, "cinemesh/tick_done", tick_qos.reliable().transient_local().keep_last(1).liveliness_automatic(milliseconds(1000))),
      actor(participant, "cinemesh/actor",
            actor_qos.reliable().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000)).exclusive_ownership()),
      drone_state(participant, "cinemesh/drone_state", state_qos.reliable().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000))),
      plan(participant, "cinemesh/plan",
           plan_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000)).exclusive_ownership()),
      trajectory(participant, "cinemesh/trajectory",
                 trajectory_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000))),
      heartbeat(participant, "cinemesh/heartbeat", heartbeat_qos.best_effort().keep_last(1).liveliness_automatic(milliseconds(1000))) {}

}  // namespace cinemesh::dds

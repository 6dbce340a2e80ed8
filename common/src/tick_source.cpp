#include "cinemesh/common/tick_source.hpp"

#include "cinemesh/common/messages.hpp"

#include <chrono>
#include <cmath>
#include <thread>

namespace cinemesh {

double mission_time() { return msg::wall_seconds() - kMissionEpoch; }

TickSource::TickSource(const dds::Topics& topics, bool sim_time, double dt, double lead) : dt_(dt), lead_(lead) {
  if (!sim_time) return;
  clock_.emplace(topics.participant, topics.clock, topics.clock_qos);
  waitset_.emplace(topics.participant);
  waitset_->attach(*clock_);
}

std::optional<Tick> TickSource::next() {
  if (!clock_) {
    // The next multiple of dt on the mission clock; a node that fell behind goes on from now.
    const double now = mission_time() + lead_;
    auto tick = static_cast<std::uint64_t>(std::floor(now / dt_)) + 1;
    if (last_wall_tick_ && tick <= *last_wall_tick_) tick = *last_wall_tick_ + 1;
    const double at = static_cast<double>(tick) * dt_;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, at - now)));
    last_wall_tick_ = tick;
    Tick out;
    out.tick = tick;
    out.time = at;
    out.dt = dt_;
    return out;
  }
  waitset_->wait(std::chrono::milliseconds(500));
  std::optional<Tick> out;
  bool over = false;
  clock_->take([&](const cinemesh_msg_SimClock& c) {
    over = over || c.over;
    Tick t;
    t.tick = c.tick;
    t.time = c.time;
    t.dt = c.dt;
    t.simulated = true;
    t.mission = c.mission;
    t.forecast = c.forecast;
    t.published.assign(c.published._buffer, c.published._buffer + c.published._length);
    t.sent.assign(c.sent._buffer, c.sent._buffer + c.sent._length);
    t.states.assign(c.states._buffer, c.states._buffer + c.states._length);
    out = std::move(t);
  });
  if (over) {
    Tick end;
    end.simulated = true;
    end.over = true;
    return end;
  }
  return out;
}

}  // namespace cinemesh

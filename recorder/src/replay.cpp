#include "cinemesh/recorder/replay.hpp"

#include "cinemesh/common/messages.hpp"
#include "cinemesh/recorder/cdr.hpp"
#include "cinemesh/recorder/mcap.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

namespace cinemesh::recorder {

struct Replay::Loaded {
  std::size_t channel = 0;
  std::uint64_t offset_ns = 0;  // since the recording's first message
  std::string data;
};

struct Replay::Channel {
  std::string topic;
  std::string partition;
  dds::Entity writer;
  std::unique_ptr<DecodedSample> sample;
};

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSlowest = 0.1, kFastest = 20.0;
const std::string kTeamPrefix = "team-";

}  // namespace

Replay::Replay(dds_domainid_t domain, const std::filesystem::path& file, ReplayOptions options)
    : file_(file), options_(std::move(options)) {
  if (!(options_.rate >= kSlowest && options_.rate <= kFastest)) {
    throw std::invalid_argument("replay: the rate must be in 0.1 .. 20");
  }
  std::map<std::uint16_t, std::size_t> channel_of;  // the file's channel -> channels_ index
  std::vector<std::pair<std::string, std::string>> wanted;  // (topic, partition) per channel
  std::uint64_t first_ns = 0;
  bool any = false;
  const mcap::ReadResult read = mcap::read(file, [&](const mcap::Schema&, const mcap::Channel& c, const mcap::Message& m) {
    auto at = channel_of.find(c.id);
    if (at == channel_of.end()) {
      const auto partition = c.metadata.find("partition");
      at = channel_of.emplace(c.id, wanted.size()).first;
      wanted.emplace_back(c.topic, partition == c.metadata.end() ? std::string() : partition->second);
    }
    if (!any) first_ns = m.log_time;
    any = true;
    messages_.push_back(Loaded{at->second, m.log_time >= first_ns ? m.log_time - first_ns : 0, m.data});
  });
  if (!read.complete) spdlog::warn("replay: {}: {}; replaying its {} whole chunks", file.string(), read.stopped, read.chunks);
  if (messages_.empty()) throw std::runtime_error("replay: " + file.string() + " holds no messages");
  std::stable_sort(messages_.begin(), messages_.end(), [](const Loaded& a, const Loaded& b) { return a.offset_ns < b.offset_ns; });
  length_s_ = static_cast<double>(messages_.back().offset_ns) / 1e9;
  // The team the page steers: the replay's, or the recorded one.
  team_ = options_.team;
  for (const auto& [topic, partition] : wanted) {
    if (team_.empty() && partition.rfind(kTeamPrefix, 0) == 0) team_ = partition.substr(kTeamPrefix.size());
  }
  if (team_.empty()) team_ = kDefaultTeam;
  topics_ = std::make_unique<dds::Topics>(domain, std::nullopt, team_);
  const std::vector<TopicEntry> table = topic_table(*topics_);
  for (const auto& recorded : wanted) {
    const std::string& topic = recorded.first;
    const std::string& partition = recorded.second;
    auto channel = std::make_unique<Channel>();
    channel->topic = topic;
    channel->partition = partition.rfind(kTeamPrefix, 0) == 0 ? dds::team_partition(team_) : partition;
    const auto entry = std::find_if(table.begin(), table.end(), [&](const TopicEntry& e) { return topic == e.name; });
    // A replay's own topics are not replayed (it writes its own status).
    if (entry != table.end() && topic != dds::topic::kReplay && topic != dds::topic::kReplayControl) {
      dds::Qos qos(*entry->qos);
      qos.partition(channel->partition);
      dds_ownership_kind_t ownership = DDS_OWNERSHIP_SHARED;
      if (dds_qget_ownership(qos.get(), &ownership) && ownership == DDS_OWNERSHIP_EXCLUSIVE) {
        qos.exclusive_ownership(dds::kMasterStrength);  // what the team took came from its strongest writer
      }
      channel->writer = dds::Entity(dds::check(dds_create_writer(topics_->participant.get(), entry->topic, qos.get(), nullptr),
                                               "dds_create_writer"));
      channel->sample = std::make_unique<DecodedSample>(entry->descriptor);
    }
    channels_.push_back(std::move(channel));
  }
  status_ = std::make_unique<dds::Writer<cinemesh_msg_ReplayStatus>>(topics_->participant, topics_->replay, topics_->replay_qos);
  control_ = std::make_unique<dds::Reader<cinemesh_msg_ReplayControl>>(topics_->participant, topics_->replay_control,
                                                                       topics_->replay_control_qos);
}

Replay::~Replay() = default;

std::size_t Replay::messages() const { return messages_.size(); }

void Replay::publish_status(double position, bool paused, bool ended, double rate) {
  cinemesh_msg_ReplayStatus s{};
  s.replay = 0;
  s.position_s = position;
  s.length_s = length_s_;
  s.paused = paused;
  s.ended = ended;
  s.rate = rate;
  const std::string name = file_.filename().string().substr(0, sizeof s.file - 1);
  std::memcpy(s.file, name.c_str(), name.size() + 1);
  status_->write(s);
}

ReplayFigures Replay::run(const volatile std::sig_atomic_t& stop, bool stay) {
  ReplayFigures figures;
  double rate = options_.rate;
  bool paused = options_.paused;
  double step_until = -1.0;  // while paused: play up to here
  std::uint32_t control_counter = 0;
  double position = std::clamp(options_.from_s, 0.0, length_s_);
  auto next = std::find_if(messages_.begin(), messages_.end(),
                           [&](const Loaded& m) { return static_cast<double>(m.offset_ns) / 1e9 >= position; });
  Clock::time_point anchor_wall = Clock::now();
  double anchor_position = position;
  Clock::time_point next_status{};
  const auto reanchor = [&] {
    anchor_wall = Clock::now();
    anchor_position = position;
  };
  while (stop == 0) {
    control_->take([&](const cinemesh_msg_ReplayControl& c) {
      if (c.counter <= control_counter) return;
      control_counter = c.counter;
      if (!(c.rate >= kSlowest && c.rate <= kFastest) || !(c.step_s >= 0.0 && c.step_s <= 600.0)) {
        spdlog::warn("replay: a control request refused (rate {} or step {} s out of bounds)", c.rate, c.step_s);
        return;
      }
      rate = c.rate;
      paused = c.paused;
      step_until = paused && c.step_s > 0.0 ? position + c.step_s : -1.0;
      spdlog::info("replay: {} at {:.2f} s, x{:.2f}{}", paused ? "paused" : "playing", position, rate,
                   step_until > 0.0 ? fmt::format(", one step of {:.1f} s", c.step_s) : "");
      reanchor();
    });
    const bool playing = !paused || step_until > position;
    if (playing) {
      double target = anchor_position + std::chrono::duration<double>(Clock::now() - anchor_wall).count() * rate;
      if (paused) target = std::min(target, step_until);
      for (; next != messages_.end() && static_cast<double>(next->offset_ns) / 1e9 <= target; ++next) {
        Channel& channel = *channels_[next->channel];
        std::string why;
        if (!channel.sample || !channel.sample->decode(next->data, why)) {
          if (figures.skipped++ == 0) spdlog::warn("replay: a {} sample skipped: {}", channel.topic, why.empty() ? "no such topic" : why);
          continue;
        }
        dds::check(dds_write(channel.writer.get(), channel.sample->data()), "dds_write");
        ++figures.written;
      }
      position = std::min(target, length_s_);
      if (paused && position >= step_until) step_until = -1.0;
    } else {
      reanchor();
    }
    const bool ended = next == messages_.end();
    if (Clock::now() >= next_status || ended) {
      publish_status(position, paused || ended, ended, rate);
      next_status = Clock::now() + std::chrono::milliseconds(250);
    }
    if (ended && !stay) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(ended || !playing ? 50 : 2));
  }
  figures.position_s = position;
  figures.ended = next == messages_.end();
  return figures;
}

}  // namespace cinemesh::recorder

#include "cinemesh/recorder/cdr.hpp"

#include "cinemesh/common/topics.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstdlib>
#include <map>
#include <cstring>
#include <vector>

namespace cinemesh::recorder {
namespace {

constexpr std::uint32_t kXcdr1 = 1;
constexpr std::uint32_t kXcdr2 = 2;

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

const dds_topic_descriptor_t* topic_descriptor(std::string_view topic) {
  namespace t = dds::topic;
  static const std::map<std::string_view, const dds_topic_descriptor_t*> types{
      {t::kClock, &cinemesh_msg_SimClock_desc},
      {t::kTickDone, &cinemesh_msg_TickDone_desc},
      {t::kActor, &cinemesh_msg_ActorForecast_desc},
      {t::kDroneState, &cinemesh_msg_DroneState_desc},
      {t::kActorObservation, &cinemesh_msg_ActorObservation_desc},
      {t::kPlan, &cinemesh_msg_Plan_desc},
      {t::kTrajectory, &cinemesh_msg_ExpectedTrajectory_desc},
      {t::kHeartbeat, &cinemesh_msg_Heartbeat_desc},
      {t::kCut, &cinemesh_msg_DirectorCut_desc},
      {t::kOperator, &cinemesh_msg_OperatorSettings_desc},
      {t::kSettings, &cinemesh_msg_PlannerSettings_desc},
      {t::kCamera, &cinemesh_msg_CameraImage_desc},
      {t::kMission, &cinemesh_msg_MissionState_desc},
      {t::kMissionCommand, &cinemesh_msg_MissionCommand_desc},
      {t::kTruth, &cinemesh_msg_BenchTruth_desc},
      {t::kReplay, &cinemesh_msg_ReplayStatus_desc},
      {t::kReplayControl, &cinemesh_msg_ReplayControl_desc},
  };
  const auto found = types.find(topic);
  return found == types.end() ? nullptr : found->second;
}

std::vector<TopicEntry> topic_table(const dds::Topics& t) {
  namespace n = dds::topic;
  const auto entry = [](const char* name, dds_entity_t topic, const dds::Qos& qos) {
    return TopicEntry{name, topic, &qos, topic_descriptor(name)};
  };
  return {entry(n::kClock, t.clock.get(), t.clock_qos),
          entry(n::kTickDone, t.tick_done.get(), t.tick_qos),
          entry(n::kActor, t.actor.get(), t.actor_qos),
          entry(n::kDroneState, t.drone_state.get(), t.state_qos),
          entry(n::kActorObservation, t.observation.get(), t.observation_qos),
          entry(n::kPlan, t.plan.get(), t.plan_qos),
          entry(n::kTrajectory, t.trajectory.get(), t.trajectory_qos),
          entry(n::kHeartbeat, t.heartbeat.get(), t.heartbeat_qos),
          entry(n::kCut, t.cut.get(), t.cut_qos),
          entry(n::kOperator, t.operator_settings.get(), t.operator_qos),
          entry(n::kSettings, t.settings.get(), t.settings_qos),
          entry(n::kCamera, t.camera.get(), t.camera_qos),
          entry(n::kMission, t.mission.get(), t.mission_qos),
          entry(n::kMissionCommand, t.mission_command.get(), t.command_qos),
          entry(n::kTruth, t.truth.get(), t.truth_qos),
          entry(n::kReplay, t.replay.get(), t.replay_qos),
          entry(n::kReplayControl, t.replay_control.get(), t.replay_control_qos)};
}

DecodedSample::DecodedSample(const dds_topic_descriptor_t* descriptor)
    : descriptor_(descriptor), storage_(static_cast<char*>(std::calloc(1, descriptor->m_size))) {
  if (storage_ == nullptr) throw std::bad_alloc();
}

DecodedSample::DecodedSample(DecodedSample&& other) noexcept
    : descriptor_(other.descriptor_), storage_(other.storage_), holds_(other.holds_) {
  other.storage_ = nullptr;
  other.holds_ = false;
}

DecodedSample::~DecodedSample() {
  release();
  std::free(storage_);
}

void DecodedSample::release() {
  if (holds_) dds_stream_free_sample(storage_, descriptor_->m_ops);
  if (storage_ != nullptr) std::memset(storage_, 0, descriptor_->m_size);
  holds_ = false;
}

bool DecodedSample::decode(std::string_view cdr, std::string& why) {
  release();
  if (cdr.size() < 4) {
    why = "shorter than the 4-byte CDR header";
    return false;
  }
  const unsigned identifier = (static_cast<unsigned>(static_cast<unsigned char>(cdr[0])) << 8) | static_cast<unsigned char>(cdr[1]);
  std::uint32_t version = 0;
  bool little = false;
  switch (identifier) {
    case 0x0000: version = kXcdr1; break;                  // CDR_BE
    case 0x0001: version = kXcdr1; little = true; break;   // CDR_LE
    case 0x0006: case 0x0008: version = kXcdr2; break;     // CDR2_BE, D_CDR2_BE
    case 0x0007: case 0x0009: version = kXcdr2; little = true; break;  // CDR2_LE, D_CDR2_LE
    default:
      why = "unknown CDR encapsulation 0x" + std::to_string(identifier);
      return false;
  }
  const std::string_view payload = cdr.substr(4);
  // An aligned copy: the validator swaps bytes in place and reads aligned words.
  std::vector<std::uint64_t> buffer((payload.size() + 7) / 8 + 1, 0);
  std::memcpy(buffer.data(), payload.data(), payload.size());
  auto* bytes = static_cast<char*>(static_cast<void*>(buffer.data()));
  const auto size = static_cast<std::uint32_t>(payload.size());
  std::uint32_t end = 0;
  if (dds_stream_normalize_data(bytes, &end, size, little != host_is_little_endian(), version, descriptor_->m_ops) == nullptr) {
    why = std::string("not a valid ") + descriptor_->m_typename + " (its CDR does not fit the type)";
    return false;
  }
  dds_istream_t stream;
  dds_istream_init(&stream, size, bytes, version);
  dds_stream_read(&stream, storage_, descriptor_->m_ops);
  dds_istream_fini(&stream);
  holds_ = true;
  return true;
}

}  // namespace cinemesh::recorder

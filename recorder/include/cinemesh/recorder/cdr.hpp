#pragma once
/// @file
/// A recorded sample back into its message: the CDR bytes as they travelled (the
/// 4-byte encapsulation header, then XCDR1 or XCDR2 data in either byte order) are
/// checked against the type's marshalling ops (Cyclone DDS's own validator, which a
/// subscriber runs on what arrives from the network) and then read into the C type
/// idlc generated. Damaged bytes are refused with a reason, never read.

#include "cinemesh/common/topics.hpp"

#include <dds/dds.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cinemesh::recorder {

/// The message type of the cinemesh topic named @p topic (dds::topic::k*), or nullptr.
const dds_topic_descriptor_t* topic_descriptor(std::string_view topic);

/// One topic of a dds::Topics: its name, entity, QoS (the topic's own: what matches its
/// writers and readers) and type.
struct TopicEntry {
  const char* name;
  dds_entity_t topic;
  const dds::Qos* qos;
  const dds_topic_descriptor_t* descriptor;
};
/// Every cinemesh topic of @p topics: what a recorder reads and a replay writes.
std::vector<TopicEntry> topic_table(const dds::Topics& topics);

/// A decoded sample of the C message type whose descriptor is @p descriptor, owning
/// what its sequences and strings point to.
class DecodedSample {
 public:
  explicit DecodedSample(const dds_topic_descriptor_t* descriptor);
  DecodedSample(const DecodedSample&) = delete;
  DecodedSample& operator=(const DecodedSample&) = delete;
  DecodedSample(DecodedSample&& other) noexcept;
  DecodedSample& operator=(DecodedSample&&) = delete;
  ~DecodedSample();

  /// Reads @p cdr into the sample (what it held before is freed); false with @p why when
  /// the bytes are not a valid sample of the type.
  bool decode(std::string_view cdr, std::string& why);
  /// The sample, as the C type (e.g. `as<cinemesh_msg_Plan>()`).
  template <typename T>
  const T& as() const {
    return *static_cast<const T*>(static_cast<const void*>(storage_));
  }
  const void* data() const { return storage_; }

 private:
  void release();
  const dds_topic_descriptor_t* descriptor_;
  char* storage_;
  bool holds_ = false;
};

}  // namespace cinemesh::recorder

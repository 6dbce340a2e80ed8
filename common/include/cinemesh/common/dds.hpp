#pragma once
/// @file
/// A small RAII layer over the Cyclone DDS C API: participant, typed topic,
/// writer, reader and waitset, with QoS built by name. Every failing call throws
/// DdsError carrying the DDS return code's text. Messages are the C types idlc
/// generates from common/idl/cinemesh.idl; MessageTraits names each one's
/// descriptor.

#include "cinemesh_messages.h"

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cinemesh::dds {

/// A DDS call failed: what() names the call and DDS's reason.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& call, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

/// Throws DdsError if @p result (an entity or return code) is negative; returns it otherwise.
dds_entity_t check(dds_entity_t result, const char* call);

/// A DDS domain among first .. first + count - 1 that no process on this machine is on:
/// the unicast discovery port of its first participant (index 0: 7400 + 250 domain + 10,
/// the DDSI default mapping) is free on the loopback. Two runs or tests on one domain
/// would take each other's samples. @p seed (e.g. the process id) spreads the callers'
/// first tries. Throws std::runtime_error when every one is in use.
dds_domainid_t unused_domain(int first, int count, unsigned seed);

/// The idlc descriptor of each message type.
template <typename T>
struct MessageTraits;
#define CINEMESH_MESSAGE(type)                                                      \
  template <>                                                                       \
  struct MessageTraits<cinemesh_msg_##type> {                                       \
    static const dds_topic_descriptor_t* descriptor() { return &cinemesh_msg_##type##_desc; } \
  }
CINEMESH_MESSAGE(SimClock);
CINEMESH_MESSAGE(TickDone);
CINEMESH_MESSAGE(ActorForecast);
CINEMESH_MESSAGE(DroneState);
CINEMESH_MESSAGE(Plan);
CINEMESH_MESSAGE(ExpectedTrajectory);
CINEMESH_MESSAGE(Heartbeat);
CINEMESH_MESSAGE(DirectorCut);
CINEMESH_MESSAGE(ActorObservation);
CINEMESH_MESSAGE(OperatorSettings);
CINEMESH_MESSAGE(PlannerSettings);
CINEMESH_MESSAGE(CameraImage);
CINEMESH_MESSAGE(MissionState);
CINEMESH_MESSAGE(MissionCommand);
CINEMESH_MESSAGE(BenchTruth);
CINEMESH_MESSAGE(ReplayStatus);
CINEMESH_MESSAGE(ReplayControl);
#undef CINEMESH_MESSAGE

/// An owned DDS entity, deleted on destruction.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity();
  dds_entity_t get() const { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

/// QoS policies, set by name.
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos& other);  ///< A copy, to add a policy to a topic's QoS for one reader or writer.
  Qos& operator=(const Qos&) = delete;
  Qos& reliable();
  Qos& best_effort();
  Qos& transient_local();  ///< Late joiners get the last samples.
  Qos& keep_last(int depth);
  Qos& keep_all();  ///< Every sample until taken (a recorder's readers).
  Qos& deadline(std::chrono::milliseconds period);
  Qos& liveliness_automatic(std::chrono::milliseconds lease);
  /// Exclusive ownership: a reader takes each instance from its strongest live writer
  /// only. @p strength matters on writers; readers must ask for it too to match them.
  Qos& exclusive_ownership(int strength = 0);
  /// The partition a writer writes in or a reader reads from (a reader's may hold
  /// the wildcards * and ?).
  Qos& partition(const std::string& name);
  const dds_qos_t* get() const { return qos_; }
  dds_qos_t* get() { return qos_; }

 private:
  dds_qos_t* qos_;
};

/// One node's DDS Security credentials: the files `cinemesh keys init DIR` makes
/// (DIR/ca.pem, DIR/governance.p7s, DIR/permissions.p7s, DIR/IDENTITY/identity.pem and
/// identity.key). With them, a participant authenticates every peer against the CA,
/// encrypts what it sends, and may publish and read only what the signed
/// permissions grant IDENTITY.
struct Credentials {
  std::filesystem::path dir;
  std::string identity;  ///< "bench", "master", "standby-I" or "drone-I"

  /// Throws std::runtime_error naming the first file that is missing.
  void check_files() const;
};

/// A domain participant. The configuration comes from CYCLONEDDS_URI (the
/// project's loopback config in every test and run); with @p credentials it is a
/// secure participant (DDS Security's authentication, encryption and access
/// control plugins, from Cyclone DDS's package).
class Participant {
 public:
  explicit Participant(dds_domainid_t domain, const std::optional<Credentials>& credentials = std::nullopt);
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
};

/// A typed topic.
template <typename T>
class Topic {
 public:
  Topic(const Participant& participant, const std::string& name, const Qos& qos)
      : entity_(check(dds_create_topic(participant.get(), MessageTraits<T>::descriptor(), name.c_str(), qos.get(), nullptr),
                      "dds_create_topic")) {}
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
};

/// The process's count of samples written on @p topic (by every Writer of it).
std::atomic<std::uint64_t>& sent_counter(dds_entity_t topic);
/// Every topic's count of samples this process wrote: what a node reports at its end, so
/// that a recording can be checked against it.
std::map<std::string, std::uint64_t> samples_sent();
/// samples_sent() as one log line's words: "cinemesh/plan 120, cinemesh/trajectory 361" ("none").
std::string describe_samples_sent();

template <typename T>
class Writer {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const Qos& qos)
      : entity_(check(dds_create_writer(participant.get(), topic.get(), qos.get(), nullptr), "dds_create_writer")),
        sent_(&sent_counter(topic.get())) {}
  void write(const T& sample) const {
    check(dds_write(entity_.get(), &sample), "dds_write");
    ++*sent_;
  }
  /// Waits up to @p timeout for every matched reliable reader to acknowledge what was written
  /// (a node's last words before it ends); false when one did not.
  bool wait_for_acks(std::chrono::milliseconds timeout) const {
    return dds_wait_for_acks(entity_.get(), DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
  }
  /// Readers currently matched (0 until discovery found one).
  int matched() const {
    dds_publication_matched_status_t status{};
    check(dds_get_publication_matched_status(entity_.get(), &status), "dds_get_publication_matched_status");
    return static_cast<int>(status.current_count);
  }
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
  std::atomic<std::uint64_t>* sent_;
};

template <typename T>
class Reader {
 public:
  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos)
      : entity_(check(dds_create_reader(participant.get(), topic.get(), qos.get(), nullptr), "dds_create_reader")) {}

  /// Takes every available sample and hands each valid one to @p handle (the sample
  /// is DDS's loan: copy what you keep). Returns how many were handled.
  int take(const std::function<void(const T&)>& handle) const {
    return take_from([&](const T& sample, dds_instance_handle_t) { handle(sample); });
  }
  /// take(), also naming each sample's writer (its publication handle).
  int take_from(const std::function<void(const T&, dds_instance_handle_t writer)>& handle) const {
    constexpr int kBatch = 16;
    int handled = 0;
    for (;;) {
      void* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_take(entity_.get(), samples, infos, kBatch, kBatch);
      check(n, "dds_take");
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          handle(*static_cast<const T*>(samples[i]), infos[i].publication_handle);
          ++handled;
        }
      }
      if (n > 0) check(dds_return_loan(entity_.get(), samples, n), "dds_return_loan");
      if (n < kBatch) return handled;
    }
  }
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
};

/// The first partition named by @p qos ("" for the default partition).
std::string first_partition(const dds_qos_t* qos);

/// The partitions of the writers a reader has matched, by publication handle: who
/// wrote a sample, as far as DDS (and with security, its access control) vouches.
class WriterPartitions {
 public:
  /// The first partition of @p writer's QoS ("" for the default partition), or
  /// nullopt when @p reader has not matched such a writer.
  std::optional<std::string> of(dds_entity_t reader, dds_instance_handle_t writer);

 private:
  std::map<dds_instance_handle_t, std::string> known_;
};

/// Waits for data on attached readers.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  /// Wakes the waitset when @p reader has data.
  template <typename T>
  void attach(const Reader<T>& reader) {
    attach_entity(reader.get());
  }
  /// Wakes the waitset when the reader entity @p reader (of any type) has data.
  void attach_entity(dds_entity_t reader);
  /// Blocks up to @p timeout; true when something is ready.
  bool wait(std::chrono::milliseconds timeout) const;

 private:
  Entity entity_;
  std::vector<Entity> conditions_;
};

}  // namespace cinemesh::dds

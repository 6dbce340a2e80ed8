#pragma once
/// @file
/// The flight recorder: a DDS participant that reads every cinemesh topic in every
/// partition and writes each sample, as it travelled (its CDR bytes), with its receive
/// time, its writer's time and its partition, into one MCAP file (mcap.hpp). One MCAP
/// channel per topic and partition; the schemas are the project's IDL (omgidl).
///
/// Nothing it does slows the team: its readers keep every sample (no writer ever waits
/// on it), one thread takes them from DDS into a queue and another writes the file. A
/// queue grown past its bound (the disk is slower than the team) drops what comes,
/// counts it per topic and says so; a write that fails (the disk is full) is reported
/// once, and the samples after it are counted as dropped: the flight goes on, and the
/// file holds every chunk written before.
///
/// On the topics with exclusive ownership (plans, forecasts, cuts, settings, mission)
/// it records what every reader of the team takes: the strongest live writer's samples.
/// A standby planner's shadow samples are not recorded.

#include "cinemesh/common/topics.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace cinemesh::mcap {
class Writer;
}

namespace cinemesh::recorder {

/// One topic's figures (all partitions).
struct TopicTally {
  std::uint64_t received = 0;  ///< samples DDS handed the recorder
  std::uint64_t written = 0;   ///< of them, in the file
  std::uint64_t dropped = 0;   ///< of them, not in the file (queue full or the file failed)
  std::uint64_t lost = 0;      ///< samples DDS reports lost on the way or rejected (not a weaker owner's)
  std::uint64_t bytes = 0;     ///< CDR bytes received
};

struct RecorderOptions {
  std::size_t max_queue_bytes = 256U << 20;  ///< samples waiting for the disk; past it, new ones are dropped
  double flush_every_s = 2.0;                ///< a chunk at least this often: a cut loses at most this much
  bool compress = true;                      ///< zstd chunks
  std::vector<std::string> exclude{};        ///< topics not recorded (e.g. cinemesh/camera on a slow disk)
};

class FlightRecorder {
 public:
  /// Joins @p domain (secure with @p credentials), opens @p file and starts its writer
  /// thread; throws DdsError or mcap::WriteError. A topic the credentials do not allow
  /// reading is left out, with a warning.
  FlightRecorder(dds_domainid_t domain, const std::filesystem::path& file, const std::optional<dds::Credentials>& credentials,
                 RecorderOptions options = {});
  FlightRecorder(const FlightRecorder&) = delete;
  FlightRecorder& operator=(const FlightRecorder&) = delete;
  ~FlightRecorder();

  /// Waits up to @p timeout for samples and queues every one DDS holds; returns how many.
  std::size_t poll(std::chrono::milliseconds timeout);
  /// Writes what is queued and closes the file (its summary and footer); false when the file failed.
  bool finish();

  /// Each recorded topic's figures.
  std::map<std::string, TopicTally> tallies() const;
  /// The write error that stopped the file, or "".
  std::string failure() const;
  /// The file's bytes so far.
  std::uint64_t file_bytes() const { return file_bytes_; }
  /// The topics read (those the credentials allow).
  const std::vector<std::string>& topics() const { return topic_names_; }

 private:
  struct Sample {
    std::size_t topic = 0;
    std::string partition;
    std::uint64_t receive_ns = 0;
    std::uint64_t source_ns = 0;
    std::string cdr;
  };
  struct Source;
  void write_loop(mcap::Writer& writer);

  RecorderOptions options_;
  std::unique_ptr<dds::Topics> topics_;
  std::vector<std::unique_ptr<Source>> sources_;
  std::vector<std::string> topic_names_;
  dds::WaitSet waitset_;

  mutable std::mutex mutex_;  // guards queue_, queued_bytes_, tallies_, failure_, done_
  std::condition_variable wake_;
  std::deque<Sample> queue_;
  std::size_t queued_bytes_ = 0;
  std::vector<TopicTally> tallies_;
  std::string failure_;
  bool done_ = false;
  bool warned_full_ = false;
  std::atomic<std::uint64_t> file_bytes_{0};
  std::thread writer_;
};

/// The IDL the recorder's schemas carry (common/idl/cinemesh_messages.idl).
const std::string& message_idl();

}  // namespace cinemesh::recorder

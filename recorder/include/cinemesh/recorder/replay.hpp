#pragma once
/// @file
/// A recording played back onto a DDS domain (`cinemesh replay`): every sample written
/// again on its topic, in its partition, at its recorded pace times a rate, so that a
/// ground station on that domain shows the flight again. The replay publishes where it
/// is (ReplayStatus) and follows the ground station's ReplayControl: pause, step, rate.
/// Each sample is decoded and checked before it is written: a damaged one is skipped
/// and counted.

#include "cinemesh/common/topics.hpp"

#include <atomic>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cinemesh::recorder {

struct ReplayOptions {
  double rate = 1.0;    ///< recording seconds per wall second
  double from_s = 0.0;  ///< start this far into the recording
  /// Replay the team's topics as this team's (their partition "team-NAME"); empty: as recorded.
  std::string team;
  bool paused = false;  ///< start paused (the page's play starts it)
};

/// What a replay did.
struct ReplayFigures {
  std::uint64_t written = 0;
  std::uint64_t skipped = 0;  ///< samples that did not decode or are of no cinemesh topic
  double position_s = 0.0;
  bool ended = false;
};

class Replay {
 public:
  /// Reads @p file (a cut one up to its last whole chunk) and joins @p domain with a
  /// writer per recorded topic and partition; throws std::runtime_error or dds::DdsError.
  Replay(dds_domainid_t domain, const std::filesystem::path& file, ReplayOptions options);
  Replay(const Replay&) = delete;
  Replay& operator=(const Replay&) = delete;
  ~Replay();

  /// Plays until the recording's end or @p stop is set; with @p stay, then waits
  /// (answering the page, ended) until @p stop.
  ReplayFigures run(const volatile std::sig_atomic_t& stop, bool stay);

  double length_s() const { return length_s_; }
  std::size_t messages() const;
  /// The team the recording's team topics are replayed as.
  const std::string& team() const { return team_; }

 private:
  struct Loaded;
  struct Channel;
  void publish_status(double position, bool paused, bool ended, double rate);

  std::filesystem::path file_;
  ReplayOptions options_;
  std::string team_;
  double length_s_ = 0.0;
  std::vector<Loaded> messages_;
  std::unique_ptr<dds::Topics> topics_;
  std::vector<std::unique_ptr<Channel>> channels_;
  std::unique_ptr<dds::Writer<cinemesh_msg_ReplayStatus>> status_;
  std::unique_ptr<dds::Reader<cinemesh_msg_ReplayControl>> control_;
};

}  // namespace cinemesh::recorder

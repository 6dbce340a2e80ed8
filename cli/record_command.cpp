// `cinemesh record`: the flight recorder, a DDS node of its own (recorder/flight_recorder.hpp),
// and `cinemesh record --recover`: a recording cut short made whole again.

#include "commands.hpp"

#include "cinemesh/common/team.hpp"
#include "cinemesh/recorder/flight_recorder.hpp"
#include "cinemesh/recorder/mcap.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <iostream>

namespace cinemesh::cli {
namespace {

volatile std::sig_atomic_t g_stop_recording = 0;

struct RecordOptions {
  std::filesystem::path out;
  std::filesystem::path recover;
  int domain = 0;
  std::string dds_config;
  std::string keys;
  double duration = 0.0;
  bool no_compress = false;
  std::vector<std::string> exclude;
  bool json = false;
};

int recover_file(const RecordOptions& o) {
  std::filesystem::path repaired = o.out;
  if (repaired.empty()) repaired = o.recover.parent_path() / (o.recover.stem().string() + "-recovered.mcap");
  if (std::filesystem::weakly_canonical(o.recover) == std::filesystem::weakly_canonical(repaired)) {
    throw std::invalid_argument("record --recover: --out must be another file than the one recovered");
  }
  const mcap::ReadResult r = mcap::recover(o.recover, repaired);
  if (r.complete) {
    std::cerr << fmt::format("record: {} was whole already ({} messages in {} chunks); copied into {}\n", o.recover.string(),
                             r.messages, r.chunks, repaired.string());
  } else {
    std::cerr << fmt::format("record: {}: {}\nrecord: recovered {} messages in {} whole chunks (the first {} bytes) into {}\n",
                             o.recover.string(), r.stopped, r.messages, r.chunks, r.readable_bytes, repaired.string());
  }
  if (o.json) {
    std::cout << nlohmann::json{{"file", repaired.string()}, {"messages", r.messages}, {"chunks", r.chunks},
                                {"was_complete", r.complete}, {"readable_bytes", r.readable_bytes}, {"stopped", r.stopped}}
                     .dump()
              << "\n";
  }
  return 0;
}

int record(const RecordOptions& o) {
  if (o.out.empty()) throw std::invalid_argument("record: --out FILE.mcap is needed (or --recover FILE)");
  if (!o.dds_config.empty()) setenv("CYCLONEDDS_URI", ("file://" + o.dds_config).c_str(), 1);
  std::signal(SIGINT, [](int) { g_stop_recording = 1; });
  std::signal(SIGTERM, [](int) { g_stop_recording = 1; });
  // The ground station's identity: it may read every topic of a secure team.
  recorder::FlightRecorder recorder(static_cast<dds_domainid_t>(o.domain), o.out, dds::credentials_in(o.keys, "ground"),
                                    recorder::RecorderOptions{.max_queue_bytes = 256U << 20, .flush_every_s = 2.0,
                                                              .compress = !o.no_compress, .exclude = o.exclude});
  spdlog::info("record: recording domain {} into {} ({} topics, every partition); stop with Ctrl-C", o.domain, o.out.string(),
               recorder.topics().size());
  const auto start = std::chrono::steady_clock::now();
  auto next_progress = start + std::chrono::seconds(10);
  while (g_stop_recording == 0) {
    recorder.poll(std::chrono::milliseconds(100));
    const auto now = std::chrono::steady_clock::now();
    if (o.duration > 0.0 && now - start >= std::chrono::duration<double>(o.duration)) break;
    if (now >= next_progress) {
      std::uint64_t samples = 0, dropped = 0;
      for (const auto& [topic, t] : recorder.tallies()) {
        samples += t.received;
        dropped += t.dropped;
      }
      spdlog::info("record: {:.0f} s, {} samples, {:.1f} MB written, {} dropped",
                   std::chrono::duration<double>(now - start).count(), samples, recorder.file_bytes() / 1e6, dropped);
      next_progress = now + std::chrono::seconds(10);
    }
  }
  recorder.poll(std::chrono::milliseconds(0));  // what arrived while stopping
  const bool whole = recorder.finish();
  nlohmann::json topics = nlohmann::json::object();
  std::uint64_t received = 0, cdr_bytes = 0;
  for (const auto& [topic, t] : recorder.tallies()) {
    spdlog::info("record: {}: received {}, written {}, dropped {}, lost {}, {} bytes", topic, t.received, t.written, t.dropped,
                 t.lost, t.bytes);
    topics[topic] = {{"received", t.received}, {"written", t.written}, {"dropped", t.dropped}, {"lost", t.lost}, {"bytes", t.bytes}};
    received += t.received;
    cdr_bytes += t.bytes;
  }
  if (whole) {
    spdlog::info("record: wrote {} ({} samples, {:.1f} MB of CDR into {:.1f} MB)", o.out.string(), received, cdr_bytes / 1e6,
                 recorder.file_bytes() / 1e6);
  } else {
    spdlog::error("record: {} is incomplete ({}); `cinemesh record --recover {}` reads what it holds", o.out.string(),
                  recorder.failure(), o.out.string());
  }
  if (o.json) {
    std::cout << nlohmann::json{{"file", o.out.string()}, {"complete", whole}, {"failure", recorder.failure()},
                                {"file_bytes", recorder.file_bytes()}, {"topics", topics}}
                     .dump()
              << "\n";
  }
  return whole ? 0 : 1;
}

}  // namespace

Runner add_record_command(CommandLine& app) {
  auto options = std::make_shared<RecordOptions>();
  CommandLine* cmd = app.add_subcommand(
      "record", "The flight recorder: every sample of every cinemesh topic on a DDS domain into one MCAP file, until stopped");
  cmd->add_option("--out", options->out, "The MCAP file to write (with --recover: the repaired file; default FILE-recovered.mcap)");
  cmd->add_option("--recover", options->recover, "Repair a recording cut short: copy its whole chunks into a complete file")
      ->check(Check::existing_file());
  cmd->add_option("--domain", options->domain, "The team's DDS domain id")->check(Check::range(0, 230))->capture_default_str();
  cmd->add_option("--dds-config", options->dds_config, "Cyclone DDS configuration file (default: $CYCLONEDDS_URI)")
      ->check(Check::existing_file());
  cmd->add_option("--keys", options->keys, "Secure team: the ground identity's bundle (`cinemesh keys export DIR --for ground OUT`)")
      ->check(Check::existing_directory());
  cmd->add_option("--duration", options->duration, "Stop after this long [s] (default: when interrupted)")->check(Check::range(0.0, 1e6));
  cmd->add_flag("--no-compress", options->no_compress, "Write uncompressed chunks (zstd by default)");
  cmd->add_option("--exclude", options->exclude, "Leave this topic out (repeatable), e.g. cinemesh/camera (the JPEG previews)");
  cmd->add_flag("--json", options->json, "At the end, print the per-topic figures as JSON");
  cmd->set_example("cinemesh record --out flight.mcap --domain 7 --dds-config config/cyclonedds-mesh.xml",
              "Stops on Ctrl-C (or SIGTERM), then writes the file's summary. Every topic's samples received, written and\n"
              "dropped are logged at the end. A file cut short (power lost): cinemesh record --recover flight.mcap\n"
              "Exit 0: a complete file; 1: the file failed (disk full: the log names why; it holds every chunk before).");
  return [options] {
    if (!options->recover.empty()) return recover_file(*options);
    return record(*options);
  };
}

}  // namespace cinemesh::cli

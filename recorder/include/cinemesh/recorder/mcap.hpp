#pragma once
/// @file
/// MCAP files (https://mcap.dev/spec), written and read by the project's own code:
/// Debian packages no MCAP library (docs/recorder.md says why no other route). The
/// writer puts every record in zstd-compressed chunks (a chunk's messages channel by
/// channel: alike records side by side compress better), each followed by its message
/// indexes, and ends the file with a summary (schemas, channels, statistics, chunk
/// indexes) and summary offsets, so indexed readers (Foxglove, `mcap`, @mcap/core)
/// find everything from the footer. A schema or channel is written in the first
/// chunk that uses it, so a file cut short (power lost) still reads up to its last
/// whole chunk. The reader checks every length and CRC against the bytes it holds and
/// stops, saying where and why, at the first record it cannot trust.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cinemesh::mcap {

/// Writing failed (the disk is full, the folder is gone): what() names the file and the
/// system's reason. The file holds every chunk before the failed one.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A schema: @p name is the type's full name (e.g. "cinemesh::msg::Plan"), @p encoding
/// the schema language ("omgidl"), @p data its text.
struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

/// A stream of messages on one topic.
struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  ///< "cdr" for DDS samples
  std::map<std::string, std::string> metadata;
};

/// One message; times are nanoseconds since the Unix epoch.
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< when the recorder received it
  std::uint64_t publish_time = 0;  ///< when its writer wrote it (DDS's source timestamp)
  std::string data;
};

/// CRC-32 (ISO-HDLC, as zlib and MCAP use) of @p bytes, continuing from @p crc.
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

/// How the writer chunks.
struct WriterOptions {
  std::size_t chunk_size = 1U << 20;  ///< a chunk is closed once its records reach this many bytes
  bool compress = true;               ///< zstd (level 3); false: uncompressed chunks
  std::string profile;                ///< the header's profile ("" : none of the well-known ones)
  std::string library = "cinemesh";   ///< the header's writer library
};

/// What a writer wrote so far.
struct WriterStats {
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;
  std::uint64_t uncompressed_bytes = 0;  ///< of the chunks' records
  std::uint64_t file_bytes = 0;
};

/// Writes one MCAP file. Not thread-safe: one thread writes.
class Writer {
 public:
  /// Creates (or truncates) @p path and writes the magic and header; throws WriteError.
  Writer(const std::filesystem::path& path, WriterOptions options = {});
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  /// Closes the file as close() does, unless it failed before (then it is left as it is).
  ~Writer();

  /// Registers a schema (written with the first message that needs it); returns its id (from 1).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Registers a channel of @p schema_id; returns its id (from 0).
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// Appends @p message to the open chunk (writing the chunk when it is full); throws
  /// WriteError when writing fails, and std::invalid_argument for an unknown channel.
  void write(const Message& message);
  /// Writes the open chunk now (a recorder does so every few seconds, so that a cut
  /// loses little).
  void flush();
  /// Writes the last chunk, the data end, the summary and the footer; throws WriteError.
  void close();

  const WriterStats& stats() const { return stats_; }

 private:
  void write_chunk();
  void write_out(std::string_view bytes);

  int fd_ = -1;
  std::filesystem::path path_;
  WriterOptions options_;
  WriterStats stats_;
  bool failed_ = false;
  bool closed_ = false;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<bool> schema_written_, channel_written_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_start_ = 0, message_end_ = 0;
  // The open chunk: its schema and channel records, then each channel's messages side by
  // side (alike records next to each other compress far better than interleaved ones).
  struct ChannelRun {
    std::string records;
    std::string index;  // (log_time, offset in records) pairs
  };
  std::string chunk_definitions_;
  std::map<std::uint16_t, ChannelRun> chunk_runs_;
  std::size_t chunk_bytes_ = 0;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_message_ = false;
  std::string chunk_indexes_;                                  // the summary's chunk index records
  std::uint64_t offset_ = 0;
};

/// What a read found.
struct ReadResult {
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;         ///< whole chunks read
  bool complete = false;            ///< the data end, a footer and the closing magic were found
  std::uint64_t readable_bytes = 0;  ///< the file's bytes up to the end of the last whole record read
  std::string stopped;              ///< why reading stopped early ("" when complete)
};

/// Reads @p path from its start, handing every message to @p on_message in file order
/// (each chunk's by log time), with its channel and the channel's schema (id 0: none). Throws std::runtime_error when the file is not
/// MCAP at all (no magic) or cannot be opened; a file cut short or damaged is read up to
/// its last whole chunk and says why it stopped.
using MessageHandler = std::function<void(const Schema& schema, const Channel& channel, const Message& message)>;
ReadResult read(const std::filesystem::path& path, const MessageHandler& on_message);
/// read() of a file's bytes; throws std::runtime_error when they do not start with the MCAP magic.
ReadResult parse(std::string_view bytes, const MessageHandler& on_message);

/// Copies every whole chunk of @p damaged (a recording cut short) into a complete file
/// @p repaired, with a summary; returns what was read.
ReadResult recover(const std::filesystem::path& damaged, const std::filesystem::path& repaired);

}  // namespace cinemesh::mcap

#include "cinemesh/recorder/mcap.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace cinemesh::mcap {
namespace {

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// A chunk's records are decompressed into memory: a damaged size field must not ask for more.
constexpr std::uint64_t kLargestChunk = 1ULL << 30;

// Little-endian serialization, as MCAP's fixed-width types are.
class Out {
 public:
  Out& u8(std::uint8_t v) {
    bytes_.push_back(static_cast<char>(v));
    return *this;
  }
  Out& u16(std::uint16_t v) { return little(v, 2); }
  Out& u32(std::uint32_t v) { return little(v, 4); }
  Out& u64(std::uint64_t v) { return little(v, 8); }
  Out& str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes_.append(s);
    return *this;
  }
  Out& raw(std::string_view s) {
    bytes_.append(s);
    return *this;
  }
  Out& string_map(const std::map<std::string, std::string>& map) {
    Out entries;
    for (const auto& [key, value] : map) entries.str(key).str(value);
    return str(entries.bytes());
  }
  const std::string& bytes() const { return bytes_; }

 private:
  Out& little(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
    return *this;
  }
  std::string bytes_;
};

std::string record(std::uint8_t opcode, std::string_view body) {
  Out out;
  out.u8(opcode).u64(body.size()).raw(body);
  return out.bytes();
}

std::string schema_body(const Schema& s) { return Out().u16(s.id).str(s.name).str(s.encoding).str(s.data).bytes(); }

std::string channel_body(const Channel& c) {
  return Out().u16(c.id).u16(c.schema_id).str(c.topic).str(c.message_encoding).string_map(c.metadata).bytes();
}

// Bounds-checked little-endian reading of one record's body: a short field sets failed().
class In {
 public:
  explicit In(std::string_view bytes) : bytes_(bytes) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(little(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(little(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(little(4)); }
  std::uint64_t u64() { return little(8); }
  std::string_view take(std::uint64_t n) {
    if (failed_ || n > bytes_.size() - at_) {
      failed_ = true;
      return {};
    }
    const std::string_view part = bytes_.substr(at_, n);
    at_ += n;
    return part;
  }
  std::string str() { return std::string(take(u32())); }
  std::map<std::string, std::string> string_map() {
    In entries(take(u32()));
    std::map<std::string, std::string> map;
    while (!entries.failed_ && !entries.done()) {
      std::string key = entries.str();
      map[key] = entries.str();
    }
    failed_ = failed_ || entries.failed_;
    return map;
  }
  std::string_view rest() { return take(bytes_.size() - at_); }
  bool done() const { return at_ == bytes_.size(); }
  bool failed() const { return failed_; }
  std::size_t at() const { return at_; }

 private:
  std::uint64_t little(int n) {
    const std::string_view b = take(static_cast<std::uint64_t>(n));
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < b.size(); ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[i])) << (8 * i);
    return v;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
  bool failed_ = false;
};

std::array<std::uint32_t, 256> crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

std::string system_error(const std::filesystem::path& path, const char* doing) {
  return std::string(doing) + " " + path.string() + ": " + std::strerror(errno);
}

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = crc_table();
  crc = ~crc;
  for (const char ch : bytes) crc = table[(crc ^ static_cast<unsigned char>(ch)) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

Writer::Writer(const std::filesystem::path& path, WriterOptions options) : path_(path), options_(std::move(options)) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw WriteError(system_error(path, "cannot create"));
  std::string start(kMagic);
  start += record(kHeader, Out().str(options_.profile).str(options_.library).bytes());
  write_out(start);
}

Writer::~Writer() {
  try {
    if (!failed_) close();
  } catch (const WriteError&) {  // the file keeps its whole chunks: `cinemesh record --recover` reads them
  }
  if (fd_ >= 0) ::close(fd_);
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back(Schema{id, name, encoding, data});
  schema_written_.push_back(false);
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) throw std::invalid_argument("MCAP channel " + topic + ": no schema " + std::to_string(schema_id));
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back(Channel{id, schema_id, topic, message_encoding, metadata});
  channel_written_.push_back(false);
  return id;
}

void Writer::write(const Message& message) {
  if (failed_) throw WriteError("writing " + path_.string() + " failed before");
  if (message.channel_id >= channels_.size()) {
    throw std::invalid_argument("MCAP message on channel " + std::to_string(message.channel_id) + ", which was never added");
  }
  const Channel& channel = channels_[message.channel_id];
  if (channel.schema_id != 0 && !schema_written_[channel.schema_id - 1]) {
    chunk_definitions_ += record(kSchema, schema_body(schemas_[channel.schema_id - 1]));
    schema_written_[channel.schema_id - 1] = true;
  }
  if (!channel_written_[channel.id]) {
    chunk_definitions_ += record(kChannel, channel_body(channel));
    channel_written_[channel.id] = true;
  }
  ChannelRun& run = chunk_runs_[message.channel_id];
  run.index += Out().u64(message.log_time).u64(run.records.size()).bytes();
  Out body;
  body.u16(message.channel_id).u32(message.sequence).u64(message.log_time).u64(message.publish_time).raw(message.data);
  run.records += record(kMessage, body.bytes());
  chunk_bytes_ += 9 + body.bytes().size();
  if (!chunk_has_message_ || message.log_time < chunk_start_) chunk_start_ = message.log_time;
  if (!chunk_has_message_ || message.log_time > chunk_end_) chunk_end_ = message.log_time;
  if (stats_.messages == 0 || message.log_time < message_start_) message_start_ = message.log_time;
  if (stats_.messages == 0 || message.log_time > message_end_) message_end_ = message.log_time;
  chunk_has_message_ = true;
  ++stats_.messages;
  ++channel_counts_[message.channel_id];
  if (chunk_bytes_ >= options_.chunk_size) write_chunk();
}

void Writer::flush() {
  if (!chunk_definitions_.empty() || !chunk_runs_.empty()) write_chunk();
}

void Writer::write_chunk() {
  // The records: definitions first (a message's channel comes before it), then each channel's run.
  std::string chunk_records = std::move(chunk_definitions_);
  std::map<std::uint16_t, std::string> index_entries;  // channel -> (log_time, offset in the chunk's records)
  for (const auto& [channel, run] : chunk_runs_) {
    const std::uint64_t base = chunk_records.size();
    In entries(run.index);
    Out shifted;
    while (!entries.done()) {
      const std::uint64_t log_time = entries.u64();
      const std::uint64_t offset = entries.u64();
      shifted.u64(log_time).u64(base + offset);
    }
    index_entries[channel] = shifted.bytes();
    chunk_records += run.records;
  }
  const std::uint32_t records_crc = crc32(chunk_records);
  std::string compressed;
  std::string compression;
  if (options_.compress) {
    compressed.resize(ZSTD_compressBound(chunk_records.size()));
    const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_records.data(), chunk_records.size(), 3);
    if (ZSTD_isError(n) != 0U) throw WriteError(std::string("zstd: ") + ZSTD_getErrorName(n));
    compressed.resize(n);
    compression = "zstd";
  } else {
    compressed = chunk_records;
  }
  Out chunk;
  chunk.u64(chunk_start_).u64(chunk_end_).u64(chunk_records.size()).u32(records_crc).str(compression).u64(compressed.size()).raw(compressed);
  const std::uint64_t chunk_offset = offset_;
  std::string bytes = record(kChunk, chunk.bytes());
  const std::uint64_t chunk_length = bytes.size();
  std::map<std::uint16_t, std::uint64_t> index_offsets;
  for (const auto& [channel, entries] : index_entries) {
    index_offsets[channel] = chunk_offset + bytes.size();
    bytes += record(kMessageIndex, Out().u16(channel).str(entries).bytes());
  }
  Out offsets;
  for (const auto& [channel, at] : index_offsets) offsets.u16(channel).u64(at);
  Out chunk_index;
  chunk_index.u64(chunk_start_).u64(chunk_end_).u64(chunk_offset).u64(chunk_length).str(offsets.bytes())
      .u64(bytes.size() - chunk_length).str(compression).u64(compressed.size()).u64(chunk_records.size());
  write_out(bytes);
  chunk_indexes_ += record(kChunkIndex, chunk_index.bytes());
  stats_.uncompressed_bytes += chunk_records.size();
  ++stats_.chunks;
  chunk_definitions_.clear();
  chunk_runs_.clear();
  chunk_bytes_ = 0;
  chunk_has_message_ = false;
}

void Writer::close() {
  if (closed_) return;
  if (failed_) throw WriteError("writing " + path_.string() + " failed before");
  flush();
  write_out(record(kDataEnd, Out().u32(0).bytes()));  // 0: no data section CRC
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::string schemas, channels;
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    if (schema_written_[i]) schemas += record(kSchema, schema_body(schemas_[i]));
  }
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channel_written_[i]) channels += record(kChannel, channel_body(channels_[i]));
  }
  Out counts;
  for (const auto& [channel, n] : channel_counts_) counts.u16(channel).u64(n);
  Out statistics;
  statistics.u64(stats_.messages).u16(static_cast<std::uint16_t>(std::count(schema_written_.begin(), schema_written_.end(), true)))
      .u32(static_cast<std::uint32_t>(std::count(channel_written_.begin(), channel_written_.end(), true)))
      .u32(0).u32(0).u32(static_cast<std::uint32_t>(stats_.chunks)).u64(message_start_).u64(message_end_).str(counts.bytes());
  const std::string stats_record = record(kStatistics, statistics.bytes());
  Out summary_offsets;
  std::uint64_t at = summary_start;
  for (const auto& [opcode, group] : {std::pair<std::uint8_t, const std::string*>{kSchema, &schemas}, {kChannel, &channels},
                                      {kStatistics, &stats_record}, {kChunkIndex, &chunk_indexes_}}) {
    if (group->empty()) continue;
    summary += *group;
    summary_offsets.raw(record(kSummaryOffset, Out().u8(opcode).u64(at).u64(group->size()).bytes()));
    at += group->size();
  }
  const std::uint64_t summary_offset_start = at;
  summary += summary_offsets.bytes();
  // The footer's CRC covers the summary and the footer up to (not with) the CRC itself.
  Out footer_start;
  footer_start.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  const std::uint32_t summary_crc = crc32(footer_start.bytes(), crc32(summary));
  summary += footer_start.bytes();
  summary += Out().u32(summary_crc).bytes();
  summary += kMagic;
  write_out(summary);
  closed_ = true;
}

void Writer::write_out(std::string_view bytes) {
  const std::uint64_t total = bytes.size();
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failed_ = true;
      throw WriteError(system_error(path_, "cannot write"));
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  offset_ += total;
  stats_.file_bytes = offset_;
}

namespace {

struct Parsed {
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Message> messages;
};

// Parses a sequence of records (a chunk's, or one top-level record); false with @p why on damage.
bool parse_records(std::string_view bytes, Parsed& parsed, std::string& why) {
  In in(bytes);
  while (!in.done()) {
    const std::size_t at = in.at();
    const std::uint8_t opcode = in.u8();
    const std::uint64_t length = in.u64();
    In body(in.take(length));
    if (in.failed()) {
      why = "record at byte " + std::to_string(at) + " of a chunk runs past its end";
      return false;
    }
    if (opcode == kSchema) {
      Schema s;
      s.id = body.u16();
      s.name = body.str();
      s.encoding = body.str();
      s.data = body.str();
      if (!body.failed()) parsed.schemas.push_back(std::move(s));
    } else if (opcode == kChannel) {
      Channel c;
      c.id = body.u16();
      c.schema_id = body.u16();
      c.topic = body.str();
      c.message_encoding = body.str();
      c.metadata = body.string_map();
      if (!body.failed()) parsed.channels.push_back(std::move(c));
    } else if (opcode == kMessage) {
      Message m;
      m.channel_id = body.u16();
      m.sequence = body.u32();
      m.log_time = body.u64();
      m.publish_time = body.u64();
      m.data = std::string(body.rest());
      if (!body.failed()) parsed.messages.push_back(std::move(m));
    }
    if (body.failed()) {
      why = "record (opcode " + std::to_string(opcode) + ") at byte " + std::to_string(at) + " is shorter than its fields";
      return false;
    }
  }
  return true;
}

bool has_magic(std::string_view bytes) { return bytes.size() >= kMagic.size() && bytes.substr(0, kMagic.size()) == kMagic; }

bool unpack_chunk(In& body, std::string& records, std::string& why) {
  body.u64();  // message start and end times: the messages carry their own
  body.u64();
  const std::uint64_t uncompressed_size = body.u64();
  const std::uint32_t uncompressed_crc = body.u32();
  const std::string compression = body.str();
  const std::string_view stored = body.take(body.u64());
  if (body.failed()) {
    why = "a chunk is shorter than its fields";
    return false;
  }
  if (uncompressed_size > kLargestChunk) {
    why = "a chunk says it holds " + std::to_string(uncompressed_size) + " bytes, more than a recording's chunk can";
    return false;
  }
  if (compression.empty()) {
    records = std::string(stored);
  } else if (compression == "zstd") {
    records.resize(uncompressed_size);
    const std::size_t n = ZSTD_decompress(records.data(), records.size(), stored.data(), stored.size());
    if (ZSTD_isError(n) != 0U || n != uncompressed_size) {
      why = std::string("a chunk's zstd data is damaged (") + (ZSTD_isError(n) != 0U ? ZSTD_getErrorName(n) : "wrong size") + ")";
      return false;
    }
  } else {
    why = "a chunk is compressed with '" + compression + "', which this reader does not read (it reads zstd and none)";
    return false;
  }
  if (records.size() != uncompressed_size) {
    why = "a chunk's records are not the size it says";
    return false;
  }
  if (uncompressed_crc != 0 && crc32(records) != uncompressed_crc) {
    why = "a chunk's CRC does not match its records";
    return false;
  }
  return true;
}

}  // namespace

ReadResult read(const std::filesystem::path& path, const MessageHandler& on_message) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot open " + path.string());
  std::ostringstream content;
  content << file.rdbuf();
  const std::string bytes = content.str();
  if (!has_magic(bytes)) throw std::runtime_error(path.string() + " is not an MCAP file (no MCAP magic at its start)");
  return parse(bytes, on_message);
}

ReadResult parse(std::string_view bytes, const MessageHandler& on_message) {
  if (!has_magic(bytes)) throw std::runtime_error("not an MCAP file (no MCAP magic at its start)");
  ReadResult result;
  In in(std::string_view(bytes).substr(kMagic.size()));
  const auto stop = [&](const std::string& why) {
    result.stopped = why;
    return result;
  };
  const auto deliver = [&](Parsed& parsed) {
    for (Schema& s : parsed.schemas) result.schemas[s.id] = std::move(s);
    for (Channel& c : parsed.channels) result.channels[c.id] = std::move(c);
    // A chunk may hold its messages in any order (ours: channel by channel): hand them on by time.
    std::stable_sort(parsed.messages.begin(), parsed.messages.end(),
                     [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
    for (const Message& m : parsed.messages) {
      const auto channel = result.channels.find(m.channel_id);
      if (channel == result.channels.end()) return false;
      const auto schema = result.schemas.find(channel->second.schema_id);
      on_message(schema == result.schemas.end() ? Schema{} : schema->second, channel->second, m);
      ++result.messages;
    }
    return true;
  };
  bool data_ended = false;
  result.readable_bytes = kMagic.size();
  while (!in.done()) {
    const std::uint64_t at = kMagic.size() + in.at();
    const std::uint8_t opcode = in.u8();
    const std::uint64_t length = in.u64();
    In body(in.take(length));
    if (in.failed()) {
      return stop("the file is cut short: the record at byte " + std::to_string(at) + " needs " + std::to_string(length) +
                  " bytes, " + std::to_string(bytes.size() - std::min<std::uint64_t>(bytes.size(), at + 9)) + " remain");
    }
    if (opcode == kFooter) {
      const std::string_view tail = std::string_view(bytes).substr(kMagic.size() + in.at());
      if (tail != kMagic) return stop("the footer is not followed by the closing MCAP magic");
      result.readable_bytes = bytes.size();
      result.complete = data_ended;
      if (!data_ended) result.stopped = "the file has no data end record";
      return result;
    }
    if (!data_ended) {
      Parsed parsed;
      std::string why;
      if (opcode == kChunk) {
        std::string records;
        if (!unpack_chunk(body, records, why) || !parse_records(records, parsed, why)) {
          return stop("the chunk at byte " + std::to_string(at) + " is damaged: " + why);
        }
        ++result.chunks;
      } else if (opcode == kSchema || opcode == kChannel || opcode == kMessage) {
        if (!parse_records(std::string_view(bytes).substr(at, 9 + length), parsed, why)) {
          return stop("the record at byte " + std::to_string(at) + " is damaged: " + why);
        }
      } else if (opcode == kDataEnd) {
        data_ended = true;
      }
      if (!deliver(parsed)) return stop("a message at byte " + std::to_string(at) + " names a channel never defined before it");
      if (!data_ended) result.readable_bytes = at + 9 + length;
    }
  }
  return stop("the file ends without a footer");
}

ReadResult recover(const std::filesystem::path& damaged, const std::filesystem::path& repaired) {
  Writer writer(repaired);
  std::map<std::uint16_t, std::uint16_t> schemas;   // damaged file's id -> repaired file's
  std::map<std::uint16_t, std::uint16_t> channels;
  ReadResult result = read(damaged, [&](const Schema& schema, const Channel& channel, const Message& message) {
    auto c = channels.find(channel.id);
    if (c == channels.end()) {
      std::uint16_t schema_id = 0;
      if (schema.id != 0) {
        auto s = schemas.find(schema.id);
        if (s == schemas.end()) s = schemas.emplace(schema.id, writer.add_schema(schema.name, schema.encoding, schema.data)).first;
        schema_id = s->second;
      }
      c = channels.emplace(channel.id, writer.add_channel(schema_id, channel.topic, channel.message_encoding, channel.metadata)).first;
    }
    Message copy = message;
    copy.channel_id = c->second;
    writer.write(copy);
  });
  writer.close();
  return result;
}

}  // namespace cinemesh::mcap

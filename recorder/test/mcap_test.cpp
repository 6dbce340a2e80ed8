// The MCAP writer and reader: round trips, files cut short at any byte, damaged
// chunks, a full disk.

#include "cinemesh/recorder/mcap.hpp"

#include <gtest/gtest.h>

#include "scratch.hpp"

#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

namespace cinemesh::mcap {
namespace {

using cinemesh::testing::scratch_path;

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void write_bytes(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Writes @p count messages on two channels in chunks of about 2 KiB; returns them in order.
std::vector<Message> write_flight(const std::filesystem::path& path, int count, bool compress = true) {
  Writer writer(path, WriterOptions{.chunk_size = 2048, .compress = compress, .profile = "", .library = "test"});
  const std::uint16_t schema = writer.add_schema("cinemesh::msg::DroneState", "omgidl", "module cinemesh { };");
  const std::uint16_t a = writer.add_channel(schema, "cinemesh/drone_state", "cdr", {{"partition", "drone-0"}});
  const std::uint16_t b = writer.add_channel(schema, "cinemesh/drone_state", "cdr", {{"partition", "drone-1"}});
  std::vector<Message> written;
  std::mt19937 random(7);
  for (int i = 0; i < count; ++i) {
    Message m{i % 3 == 0 ? b : a, static_cast<std::uint32_t>(i), 1'000'000'000ULL + 20'000'000ULL * i, 999'000'000ULL + 20'000'000ULL * i, {}};
    m.data.resize(20 + random() % 200);
    for (char& c : m.data) c = static_cast<char>(random() % 7);  // compressible, like CDR
    writer.write(m);
    written.push_back(m);
  }
  writer.close();
  return written;
}

std::vector<Message> read_all(const std::filesystem::path& path, ReadResult& result) {
  std::vector<Message> read_back;
  result = read(path, [&](const Schema&, const Channel&, const Message& m) { read_back.push_back(m); });
  return read_back;
}

bool same(const Message& x, const Message& y) {
  return x.channel_id == y.channel_id && x.sequence == y.sequence && x.log_time == y.log_time &&
         x.publish_time == y.publish_time && x.data == y.data;
}

TEST(Mcap, CrcIsTheStandardOne) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926U);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(crc32("6789", crc32("12345")), 0xCBF43926U);
}

TEST(Mcap, WhatIsWrittenIsReadBackWithItsChannelsAndSchema) {
  for (const bool compress : {true, false}) {
    const auto path = scratch_path(compress ? "round-zstd.mcap" : "round-plain.mcap");
    const std::vector<Message> written = write_flight(path, 500, compress);
    std::map<std::uint16_t, std::string> partitions;
    std::string schema_name;
    std::vector<Message> read_back;
    const ReadResult result = read(path, [&](const Schema& s, const Channel& c, const Message& m) {
      schema_name = s.name;
      partitions[c.id] = c.metadata.at("partition");
      read_back.push_back(m);
    });
    EXPECT_TRUE(result.complete) << result.stopped;
    EXPECT_GT(result.chunks, 10U);
    ASSERT_EQ(read_back.size(), written.size());
    for (std::size_t i = 0; i < written.size(); ++i) EXPECT_TRUE(same(read_back[i], written[i])) << "message " << i;
    EXPECT_EQ(schema_name, "cinemesh::msg::DroneState");
    EXPECT_EQ(partitions.at(0), "drone-0");
    EXPECT_EQ(partitions.at(1), "drone-1");
  }
}

TEST(Mcap, CompressionPaysOnRepetitiveSamples) {
  const auto path = scratch_path("small.mcap");
  Writer writer(path);
  const std::uint16_t channel = writer.add_channel(writer.add_schema("T", "omgidl", "struct T { long x; };"), "t", "cdr");
  for (int i = 0; i < 5000; ++i) writer.write(Message{channel, static_cast<std::uint32_t>(i), 10ULL * i, 10ULL * i, std::string(100, 'a')});
  writer.close();
  // The message indexes (16 bytes a message) stay uncompressed, as MCAP has them.
  EXPECT_LT(writer.stats().file_bytes * 4, writer.stats().uncompressed_bytes);
}

TEST(Mcap, AFileCutAnywhereGivesEveryWholeChunkBeforeTheCut) {
  const auto path = scratch_path("whole.mcap");
  const std::vector<Message> written = write_flight(path, 400);
  const std::string bytes = file_bytes(path);
  // The end of each chunk, from the file's top-level records (opcode, length, body).
  std::vector<std::size_t> chunk_ends;
  for (std::size_t at = 8; at + 9 <= bytes.size();) {
    std::uint64_t length = 0;
    std::memcpy(&length, bytes.data() + at + 1, 8);
    if (bytes[at] == 0x06) chunk_ends.push_back(at + 9 + length);
    if (bytes[at] == 0x02) break;
    at += 9 + length;
  }
  ASSERT_GT(chunk_ends.size(), 10U);
  // Messages in the chunks up to each end.
  std::vector<std::size_t> through;
  const auto cut_path = scratch_path("cut.mcap");
  for (const std::size_t end : chunk_ends) {
    write_bytes(cut_path, std::string_view(bytes).substr(0, end));
    ReadResult r;
    through.push_back(read_all(cut_path, r).size());
    EXPECT_FALSE(r.complete);
    EXPECT_EQ(r.readable_bytes, end);
  }
  EXPECT_EQ(through.back(), written.size());
  std::mt19937 random(11);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t cut = 8 + random() % (bytes.size() - 8);
    write_bytes(cut_path, std::string_view(bytes).substr(0, cut));
    ReadResult r;
    const std::vector<Message> got = read_all(cut_path, r);
    std::size_t expected = 0;
    for (std::size_t k = 0; k < chunk_ends.size() && chunk_ends[k] <= cut; ++k) expected = through[k];
    ASSERT_EQ(got.size(), expected) << "cut at byte " << cut << ": " << r.stopped;
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(same(got[i], written[i]));
    if (!r.complete) {
      EXPECT_FALSE(r.stopped.empty());
    }
  }
}

TEST(Mcap, RecoveryMakesACompleteFileOfTheWholeChunks) {
  const auto path = scratch_path("power-cut.mcap");
  const std::vector<Message> written = write_flight(path, 300);
  const std::string bytes = file_bytes(path);
  write_bytes(path, std::string_view(bytes).substr(0, bytes.size() * 2 / 3));
  const auto repaired = scratch_path("repaired.mcap");
  const ReadResult cut = recover(path, repaired);
  EXPECT_FALSE(cut.complete);
  ASSERT_GT(cut.messages, 100U);
  ReadResult again;
  const std::vector<Message> got = read_all(repaired, again);
  EXPECT_TRUE(again.complete) << again.stopped;
  ASSERT_EQ(got.size(), cut.messages);
  // The repaired file numbers its channels in the order they first carry a message.
  for (std::size_t i = 0; i < got.size(); ++i) {
    Message renumbered = got[i];
    renumbered.channel_id = written[i].channel_id;
    EXPECT_TRUE(same(renumbered, written[i])) << "message " << i;
  }
}

TEST(Mcap, ADamagedChunkStopsTheReadThere) {
  const auto path = scratch_path("damaged.mcap");
  write_flight(path, 300);
  std::string bytes = file_bytes(path);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5A);
  write_bytes(path, bytes);
  ReadResult r;
  const std::vector<Message> got = read_all(path, r);
  EXPECT_FALSE(r.complete);
  EXPECT_LT(got.size(), 300U);
  EXPECT_GT(got.size(), 50U);
  EXPECT_NE(r.stopped.find("damaged"), std::string::npos) << r.stopped;
}

TEST(Mcap, NotAnMcapFileIsAClearError) {
  const auto path = scratch_path("not.mcap");
  write_bytes(path, "PK\x03\x04 a zip file");
  try {
    ReadResult r;
    read_all(path, r);
    FAIL() << "read a file that is not MCAP";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos) << e.what();
  }
}

TEST(Mcap, AFullDiskIsAWriteErrorNamingTheFile) {
  try {
    Writer writer("/dev/full", WriterOptions{.chunk_size = 64, .compress = false, .profile = "", .library = "test"});
    const std::uint16_t channel = writer.add_channel(0, "t", "cdr");
    for (int i = 0; i < 100; ++i) writer.write(Message{channel, 0, 1, 1, std::string(100, 'x')});
    writer.close();
    FAIL() << "writing to /dev/full succeeded";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cinemesh::mcap

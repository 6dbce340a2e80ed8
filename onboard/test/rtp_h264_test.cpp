#include "cinemesh/onboard/rtp_h264.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

namespace cinemesh::rtp {
namespace {

using Bytes = std::vector<std::uint8_t>;
using Datagrams = std::vector<Bytes>;

// A NAL unit of @p type and @p size bytes, its bytes counting up from @p seed.
Bytes nal_unit(std::uint8_t type, std::size_t size, std::uint8_t seed = 1) {
  Bytes unit(size);
  std::iota(unit.begin(), unit.end(), seed);
  unit[0] = static_cast<std::uint8_t>(0x60U | type);  // NRI 3
  // No 00 00 0x in the payload, or it would read as a start code.
  for (std::size_t i = 1; i < unit.size(); ++i) unit[i] = static_cast<std::uint8_t>(unit[i] | 0x10U);
  // A slice's header starts with first_mb_in_slice, ue(v): a leading 1 bit is 0, the picture's first slice.
  if ((type == 1 || type == nal::kIdrSlice) && unit.size() > 1) unit[1] |= 0x80U;
  return unit;
}

Bytes annex_b(const std::vector<Bytes>& units) {
  Bytes out;
  for (const Bytes& u : units) {
    out.insert(out.end(), {0, 0, 0, 1});
    out.insert(out.end(), u.begin(), u.end());
  }
  return out;
}

// Frame @p k: an IDR picture with parameter sets every 5th, else one P slice; sizes that need FU-A.
std::vector<Bytes> frame_units(int k) {
  if (k % 5 == 0) return {nal_unit(nal::kSps, 12), nal_unit(nal::kPps, 4), nal_unit(nal::kIdrSlice, 3000, 7)};
  return {nal_unit(1, 900 + 10 * static_cast<std::size_t>(k), static_cast<std::uint8_t>(k))};
}

Datagrams packetize(H264Packetizer& packetizer, int k) {
  const std::vector<Bytes> units = frame_units(k);
  std::vector<std::span<const std::uint8_t>> views(units.begin(), units.end());
  return packetizer.packetize(views, static_cast<std::uint32_t>(k * 6000));
}

TEST(Rtp, PacketRoundTripsAndParsesCsrcExtensionAndPadding) {
  const Bytes payload{0x65, 1, 2, 3};
  const Bytes datagram = encode_packet(Packet{96, true, 0xBEEF, 123456, 0xCAFEF00D, payload});
  ASSERT_EQ(datagram.size(), kHeaderBytes + 4);
  std::string why;
  const auto packet = parse_packet(datagram, why);
  ASSERT_TRUE(packet) << why;
  EXPECT_TRUE(packet->marker);
  EXPECT_EQ(packet->payload_type, 96);
  EXPECT_EQ(packet->sequence, 0xBEEF);
  EXPECT_EQ(packet->timestamp, 123456U);
  EXPECT_EQ(packet->ssrc, 0xCAFEF00DU);
  EXPECT_EQ(Bytes(packet->payload.begin(), packet->payload.end()), payload);

  // One CSRC, a one-word extension and two bytes of padding around the same payload.
  Bytes fancy{0xB1, 96, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, /*csrc*/ 9, 9, 9, 9, /*ext*/ 0xBE, 0xDE, 0, 1, 7, 7, 7, 7};
  fancy.insert(fancy.end(), payload.begin(), payload.end());
  fancy.insert(fancy.end(), {0, 2});
  const auto parsed = parse_packet(fancy, why);
  ASSERT_TRUE(parsed) << why;
  EXPECT_EQ(Bytes(parsed->payload.begin(), parsed->payload.end()), payload);
}

TEST(Rtp, MalformedPacketsSayWhy) {
  std::string why;
  EXPECT_FALSE(parse_packet(Bytes(11, 0x80), why));
  EXPECT_NE(why.find("12-byte header"), std::string::npos);
  EXPECT_FALSE(parse_packet(Bytes(12, 0x40), why));
  EXPECT_NE(why.find("version 1"), std::string::npos);
  Bytes csrcs(12, 0);
  csrcs[0] = 0x8F;  // 15 CSRCs that are not there
  EXPECT_FALSE(parse_packet(csrcs, why));
  EXPECT_NE(why.find("CSRC"), std::string::npos);
  Bytes padded(14, 0);
  padded[0] = 0xA0;
  padded.back() = 9;  // more padding than payload
  EXPECT_FALSE(parse_packet(padded, why));
  EXPECT_NE(why.find("padding"), std::string::npos);
}

TEST(Rtp, AnnexBSplitsOnThreeAndFourByteStartCodes) {
  const Bytes stream{0, 0, 0, 1, 0x67, 1, 2, 0, 0, 1, 0x68, 3, 0, 0, 0, 1, 0x65, 4, 5};
  const auto units = split_annex_b(stream);
  ASSERT_EQ(units.size(), 3U);
  EXPECT_EQ(Bytes(units[0].begin(), units[0].end()), (Bytes{0x67, 1, 2}));
  EXPECT_EQ(Bytes(units[1].begin(), units[1].end()), (Bytes{0x68, 3}));
  EXPECT_EQ(Bytes(units[2].begin(), units[2].end()), (Bytes{0x65, 4, 5}));
  EXPECT_TRUE(split_annex_b(Bytes{1, 2, 3}).empty());
}

TEST(Rtp, PacketizerUsesSingleUnitsAndFuAWithinThePayloadLimit) {
  H264Packetizer packetizer(7, 65534, 1000);
  const Datagrams idr = packetize(packetizer, 0);  // 12 + 4 bytes alone, 3000 in FU-A
  ASSERT_EQ(idr.size(), 2U + 4U);
  std::string why;
  for (std::size_t i = 0; i < idr.size(); ++i) {
    const auto p = parse_packet(idr[i], why);
    ASSERT_TRUE(p) << why;
    EXPECT_LE(p->payload.size(), 1000U);
    EXPECT_EQ(p->marker, i + 1 == idr.size());
    EXPECT_EQ(p->sequence, static_cast<std::uint16_t>(65534 + i));  // wraps
  }
  const auto first_fragment = parse_packet(idr[2], why);
  EXPECT_EQ(first_fragment->payload[0], 0x60 | nal::kFuA);
  EXPECT_EQ(first_fragment->payload[1], 0x80 | nal::kIdrSlice);
  EXPECT_EQ(packetizer.packets_sent(), 6U);
}

// Sends frames 0..n-1 through @p change (which may drop, reorder, duplicate) into a depacketizer.
struct Received {
  std::vector<AccessUnit> units;
  DepacketizerStatistics statistics;
};
template <typename Change>
Received send_frames(int n, Change change) {
  H264Packetizer packetizer(42, 60000, 1000);
  Datagrams all;
  for (int k = 0; k < n; ++k) {
    for (Bytes& d : packetize(packetizer, k)) all.push_back(std::move(d));
  }
  change(all);
  H264Depacketizer depacketizer;
  Received run;
  for (const Bytes& d : all) {
    depacketizer.add(d);
    for (AccessUnit& u : depacketizer.take_access_units()) run.units.push_back(std::move(u));
  }
  run.statistics = depacketizer.statistics();
  return run;
}

TEST(Rtp, DepacketizerRebuildsEveryAccessUnitExactly) {
  const Received run = send_frames(12, [](Datagrams&) {});
  ASSERT_EQ(run.units.size(), 12U);
  for (int k = 0; k < 12; ++k) {
    const AccessUnit& u = run.units[static_cast<std::size_t>(k)];
    EXPECT_TRUE(u.complete) << k;
    EXPECT_EQ(u.keyframe, k % 5 == 0) << k;
    EXPECT_EQ(u.timestamp, static_cast<std::uint32_t>(k * 6000));
    EXPECT_EQ(u.annex_b, annex_b(frame_units(k))) << k;
  }
  EXPECT_EQ(run.statistics.frames_complete, 12U);
  EXPECT_EQ(run.statistics.lost, 0U);
}

TEST(Rtp, ReorderedAndDuplicatedPacketsChangeNothing) {
  const Received run = send_frames(12, [](Datagrams& d) {
    std::swap(d[3], d[4]);     // inside an access unit
    std::swap(d[10], d[12]);
    // Not vector::insert: GCC 12 at -O3 warns (-Warray-bounds) inside its reallocation here.
    const auto insert_copy = [&d](std::size_t at, std::size_t of) {
      const auto copy = d[of];
      d.resize(d.size() + 1);
      std::move_backward(d.begin() + static_cast<std::ptrdiff_t>(at), d.end() - 1, d.end());
      d[at] = copy;
    };
    insert_copy(7, 5);  // a duplicate, after its place was released
    insert_copy(9, 9);  // one right after itself
  });
  ASSERT_EQ(run.units.size(), 12U);
  for (int k = 0; k < 12; ++k) {
    EXPECT_TRUE(run.units[static_cast<std::size_t>(k)].complete) << k;
    EXPECT_EQ(run.units[static_cast<std::size_t>(k)].annex_b, annex_b(frame_units(k))) << k;
  }
  EXPECT_EQ(run.statistics.duplicates, 2U);
  EXPECT_EQ(run.statistics.lost, 0U);
}

TEST(Rtp, ALostPacketCostsItsAccessUnitOnlyAndIsGivenUpAtTheNextEnd) {
  // Frame 0 is packets 0..5 (SPS, PPS, four FU-A); frame 1 is 6; frame 2 is 7.
  std::size_t units_when_its_marker_came = 0;
  H264Packetizer packetizer(42, 100, 1000);
  Datagrams all;
  for (int k = 0; k < 4; ++k) {
    for (Bytes& d : packetize(packetizer, k)) all.push_back(std::move(d));
  }
  all.erase(all.begin() + 3);  // the IDR slice's second fragment
  H264Depacketizer depacketizer;
  std::vector<AccessUnit> units;
  for (std::size_t i = 0; i < all.size(); ++i) {
    depacketizer.add(all[i]);
    for (AccessUnit& u : depacketizer.take_access_units()) units.push_back(std::move(u));
    if (i == 4) units_when_its_marker_came = units.size();  // frame 0's marker is in: the gap is given up on
  }
  EXPECT_EQ(units_when_its_marker_came, 1U);
  ASSERT_EQ(units.size(), 4U);
  EXPECT_FALSE(units[0].complete);
  EXPECT_EQ(units[0].annex_b, annex_b({nal_unit(nal::kSps, 12), nal_unit(nal::kPps, 4)}));  // the broken slice is dropped
  for (std::size_t k = 1; k < 4; ++k) EXPECT_TRUE(units[k].complete) << k;
  EXPECT_EQ(depacketizer.statistics().lost, 1U);
  EXPECT_EQ(depacketizer.statistics().frames_incomplete, 1U);
  // The lost packet, arriving after all: late, counted, ignored.
  H264Packetizer again(42, 100, 1000);
  depacketizer.add(packetize(again, 0)[3]);
  EXPECT_EQ(depacketizer.statistics().late, 1U);
  EXPECT_TRUE(depacketizer.take_access_units().empty());
}

TEST(Rtp, ALostMarkerEndsItsUnitWhenTheNextTimestampComes) {
  const Received run = send_frames(4, [](Datagrams& d) { d.erase(d.begin() + 6); });  // frame 1's only packet
  // Frame 1 vanished whole; frame 2 begins with its picture's first slice, so it is
  // whole too; nothing waits for frame 1.
  ASSERT_EQ(run.units.size(), 3U);
  EXPECT_EQ(run.units[1].timestamp, 12000U);
  EXPECT_TRUE(run.units[1].complete);
  EXPECT_TRUE(run.units[2].complete);
  EXPECT_EQ(run.statistics.lost, 1U);

  // A gap that held the start of the next picture (its SPS, PPS and first fragment): that one is damaged.
  const Received idr_start_lost = send_frames(6, [](Datagrams& d) { d.erase(d.begin() + 10, d.begin() + 13); });
  // Nothing of frame 5 could be put together (its slice's start is gone): counted, not handed on.
  ASSERT_EQ(idr_start_lost.units.size(), 5U);
  EXPECT_TRUE(idr_start_lost.units[4].complete);
  EXPECT_EQ(idr_start_lost.statistics.frames_incomplete, 1U);
  EXPECT_EQ(idr_start_lost.statistics.lost, 3U);
}

TEST(Rtp, GarbageAndTruncatedDatagramsAreCountedAndTheStreamGoesOn) {
  H264Depacketizer depacketizer;
  H264Packetizer packetizer(5, 0, 1000);
  std::vector<AccessUnit> units;
  for (int k = 0; k < 6; ++k) {
    for (Bytes& d : packetize(packetizer, k)) {
      depacketizer.add(Bytes{0xde, 0xad});                                 // too short
      depacketizer.add(Bytes(40, 0xFF));                                   // version 3
      Bytes other_type = d;
      other_type[1] = 97;                                                  // not H.264's payload type
      depacketizer.add(other_type);
      depacketizer.add(d);
    }
    for (AccessUnit& u : depacketizer.take_access_units()) units.push_back(std::move(u));
  }
  EXPECT_EQ(units.size(), 6U);
  EXPECT_TRUE(std::all_of(units.begin(), units.end(), [](const AccessUnit& u) { return u.complete; }));
  EXPECT_GE(depacketizer.statistics().malformed, 3U * 6U);
  EXPECT_FALSE(depacketizer.last_error().empty());
}

TEST(Rtp, AStreamThatStartsOverIsFollowed) {
  H264Depacketizer depacketizer;
  H264Packetizer first(1, 500, 1000);
  for (int k = 0; k < 3; ++k) {
    for (const Bytes& d : packetize(first, k)) depacketizer.add(d);
  }
  EXPECT_EQ(depacketizer.take_access_units().size(), 3U);
  // The emulator restarted: a new SSRC and sequence; then the same SSRC jumping far.
  H264Packetizer second(2, 17, 1000);
  for (int k = 0; k < 3; ++k) {
    for (const Bytes& d : packetize(second, k)) depacketizer.add(d);
  }
  H264Packetizer jumped(2, 40000, 1000);
  for (int k = 0; k < 3; ++k) {
    for (const Bytes& d : packetize(jumped, k)) depacketizer.add(d);
  }
  const auto units = depacketizer.take_access_units();
  ASSERT_EQ(units.size(), 6U);
  EXPECT_TRUE(std::all_of(units.begin(), units.end(), [](const AccessUnit& u) { return u.complete; }));
  EXPECT_EQ(depacketizer.statistics().restarts, 2U);
}

TEST(Rtp, StapAAndInterleavedPayloads) {
  H264Depacketizer depacketizer;
  const Bytes sps = nal_unit(nal::kSps, 6), pps = nal_unit(nal::kPps, 3);
  Bytes stap{0x78, 0, static_cast<std::uint8_t>(sps.size())};
  stap.insert(stap.end(), sps.begin(), sps.end());
  stap.insert(stap.end(), {0, static_cast<std::uint8_t>(pps.size())});
  stap.insert(stap.end(), pps.begin(), pps.end());
  depacketizer.add(encode_packet(Packet{96, false, 1, 90, 3, stap}));
  const Bytes idr = nal_unit(nal::kIdrSlice, 20);
  depacketizer.add(encode_packet(Packet{96, true, 2, 90, 3, idr}));
  auto units = depacketizer.take_access_units();
  ASSERT_EQ(units.size(), 1U);
  EXPECT_TRUE(units[0].complete);
  EXPECT_TRUE(units[0].keyframe);
  EXPECT_EQ(units[0].annex_b, annex_b({sps, pps, idr}));

  // A STAP-A whose size overruns it, and an MTAP16: the unit is marked damaged.
  const Bytes overrun{0x78, 0, 50, 0x67};
  depacketizer.add(encode_packet(Packet{96, false, 3, 180, 3, overrun}));
  depacketizer.add(encode_packet(Packet{96, true, 4, 180, 3, Bytes{0x7A, 1, 2, 3}}));
  units = depacketizer.take_access_units();
  EXPECT_TRUE(units.empty() || !units[0].complete);
  EXPECT_EQ(depacketizer.statistics().unsupported, 1U);
  EXPECT_EQ(depacketizer.statistics().malformed, 1U);
}

TEST(Rtp, SenderReportsRoundTripAndDateAccessUnits) {
  const SenderReport report{77, 1'700'000'000.25, 900000, 10, 12000};
  const Bytes datagram = encode_sender_report(report);
  EXPECT_EQ(datagram.size(), 28U);
  std::string why;
  auto parsed = parse_sender_report(datagram, why);
  ASSERT_TRUE(parsed) << why;
  EXPECT_EQ(parsed->ssrc, 77U);
  EXPECT_NEAR(parsed->wall_seconds, report.wall_seconds, 1e-6);
  EXPECT_EQ(parsed->rtp_timestamp, 900000U);
  EXPECT_EQ(parsed->packet_count, 10U);
  EXPECT_EQ(parsed->octet_count, 12000U);
  // After a receiver report in one compound datagram.
  Bytes compound{0x80, 201, 0, 1, 0, 0, 0, 9};
  compound.insert(compound.end(), datagram.begin(), datagram.end());
  EXPECT_TRUE(parse_sender_report(compound, why));
  EXPECT_FALSE(parse_sender_report(Bytes{0x80, 201, 0, 1, 0, 0, 0, 9}, why));
  EXPECT_FALSE(parse_sender_report(Bytes{0x80, 200, 0, 9, 1}, why));

  SenderClock clock;
  EXPECT_FALSE(clock.wall_seconds(0));
  clock.add(report);
  EXPECT_NEAR(*clock.wall_seconds(900000 + 45000), report.wall_seconds + 0.5, 1e-9);
  EXPECT_NEAR(*clock.wall_seconds(900000 - 9000), report.wall_seconds - 0.1, 1e-9);
}

}  // namespace
}  // namespace cinemesh::rtp

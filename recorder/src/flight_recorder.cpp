#include "cinemesh/recorder/flight_recorder.hpp"

#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/topics.hpp"
#include "cinemesh/recorder/cdr.hpp"
#include "cinemesh/recorder/mcap.hpp"
#include "cinemesh/common/version.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <utility>

namespace cinemesh::recorder {

struct FlightRecorder::Source {
  std::string topic;
  bool exclusive = false;  // exclusive ownership: DDS counts a weaker writer's samples as lost
  const dds_topic_descriptor_t* descriptor = nullptr;
  dds::Entity reader;
  dds::WriterPartitions writers;
};

namespace {

std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

}  // namespace

FlightRecorder::FlightRecorder(dds_domainid_t domain, const std::filesystem::path& file,
                               const std::optional<dds::Credentials>& credentials, RecorderOptions options)
    : options_(std::move(options)), topics_(std::make_unique<dds::Topics>(domain, credentials)), waitset_(topics_->participant) {
  for (const std::string& name : options_.exclude) {
    if (topic_descriptor(name) == nullptr) throw std::invalid_argument("record: --exclude " + name + ": no such cinemesh topic");
  }
  for (const TopicEntry& r : topic_table(*topics_)) {
    if (std::find(options_.exclude.begin(), options_.exclude.end(), r.name) != options_.exclude.end()) continue;
    // The topic's own QoS (reliability, durability, ownership: what matches its writers),
    // every sample kept until taken; a reader per kind of partition, as DDS Security's
    // permissions grant reading them (one reader of all three would be refused).
    bool recorded = false;
    for (const char* partition : {"", dds::kEveryDronePartition, dds::kEveryTeamPartition}) {
      dds::Qos qos(*r.qos);
      qos.keep_all().partition(partition);
      const dds_entity_t reader = dds_create_reader(topics_->participant.get(), r.topic, qos.get(), nullptr);
      if (reader < 0) {
        spdlog::warn("record: {} in partition '{}' is not recorded: {}", r.name, partition,
                     dds::DdsError("dds_create_reader", reader).what());
        continue;
      }
      auto source = std::make_unique<Source>();
      source->topic = r.name;
      dds_ownership_kind_t ownership = DDS_OWNERSHIP_SHARED;
      source->exclusive = dds_qget_ownership(qos.get(), &ownership) && ownership == DDS_OWNERSHIP_EXCLUSIVE;
      source->descriptor = r.descriptor;
      source->reader = dds::Entity(reader);
      waitset_.attach_entity(reader);
      sources_.push_back(std::move(source));
      recorded = true;
    }
    if (recorded) topic_names_.emplace_back(r.name);
  }
  tallies_.resize(sources_.size());
  auto writer = std::make_unique<mcap::Writer>(
      file, mcap::WriterOptions{.chunk_size = 1U << 20, .compress = options_.compress, .profile = "",
                                .library = version_string("cinemesh record")});
  writer_ = std::thread([this, w = std::move(writer)]() mutable { write_loop(*w); });
}

FlightRecorder::~FlightRecorder() { finish(); }

std::size_t FlightRecorder::poll(std::chrono::milliseconds timeout) {
  waitset_.wait(timeout);
  constexpr int kBatch = 32;
  std::size_t taken = 0;
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    Source& source = *sources_[i];
    dds_sample_lost_status_t lost{};
    dds_sample_rejected_status_t rejected{};
    dds_get_sample_lost_status(source.reader.get(), &lost);
    dds_get_sample_rejected_status(source.reader.get(), &rejected);
    std::vector<Sample> samples;
    for (;;) {
      std::array<ddsi_serdata*, kBatch> data{};
      std::array<dds_sample_info_t, kBatch> infos{};
      const dds_return_t n = dds_takecdr(source.reader.get(), data.data(), kBatch, infos.data(), DDS_ANY_STATE);
      if (n < 0) throw dds::DdsError("dds_takecdr", n);
      const std::uint64_t now = wall_ns();
      for (dds_return_t k = 0; k < n; ++k) {
        if (infos[k].valid_data) {
          Sample sample;
          sample.topic = i;
          sample.partition = source.writers.of(source.reader.get(), infos[k].publication_handle).value_or("?");
          sample.receive_ns = now;
          sample.source_ns = static_cast<std::uint64_t>(std::max<dds_time_t>(infos[k].source_timestamp, 0));
          sample.cdr.resize(ddsi_serdata_size(data[k]));
          ddsi_serdata_to_ser(data[k], 0, sample.cdr.size(), sample.cdr.data());
          samples.push_back(std::move(sample));
        }
        ddsi_serdata_unref(data[k]);
      }
      if (n < kBatch) break;
    }
    taken += samples.size();
    const std::lock_guard lock(mutex_);
    TopicTally& tally = tallies_[i];
    tally.lost += (source.exclusive ? 0 : lost.total_count_change) + rejected.total_count_change;
    for (Sample& sample : samples) {
      ++tally.received;
      tally.bytes += sample.cdr.size();
      if (!failure_.empty() || queued_bytes_ + sample.cdr.size() > options_.max_queue_bytes) {
        ++tally.dropped;
        if (failure_.empty() && !warned_full_) {
          spdlog::warn("record: falling behind: {} MiB wait for the disk; dropping samples until it catches up",
                       queued_bytes_ >> 20);
          warned_full_ = true;
        }
        continue;
      }
      queued_bytes_ += sample.cdr.size();
      queue_.push_back(std::move(sample));
    }
  }
  if (taken > 0) wake_.notify_one();
  return taken;
}

void FlightRecorder::write_loop(mcap::Writer& writer) {
  std::map<std::string, std::uint16_t> schemas;  // type name -> schema
  std::map<std::pair<std::size_t, std::string>, std::uint16_t> channels;  // (topic, partition) -> channel
  std::map<std::uint16_t, std::uint32_t> sequences;
  auto last_flush = std::chrono::steady_clock::now();
  const auto flush_every = std::chrono::duration<double>(options_.flush_every_s);
  const auto fail = [&](const std::exception& e) {
    const std::lock_guard lock(mutex_);
    failure_ = e.what();
    spdlog::error("record: {}: the recording stops here (the file keeps what was written before; the flight goes on)",
                  failure_);
    for (const Sample& s : queue_) ++tallies_[s.topic].dropped;
    queue_.clear();
    queued_bytes_ = 0;
  };
  for (;;) {
    std::deque<Sample> batch;
    bool done = false;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(200), [&] { return done_ || !queue_.empty(); });
      batch.swap(queue_);
      queued_bytes_ = 0;
      done = done_;
      if (batch.empty()) warned_full_ = false;
    }
    if (!failure().empty()) {  // the file failed before: what still came is dropped
      const std::lock_guard lock(mutex_);
      for (const Sample& s : batch) ++tallies_[s.topic].dropped;
      if (done) return;
      continue;
    }
    try {
      std::vector<std::size_t> written(sources_.size(), 0);
      for (Sample& sample : batch) {
        const Source& source = *sources_[sample.topic];
        auto channel = channels.find({sample.topic, sample.partition});
        if (channel == channels.end()) {
          std::uint16_t& schema = schemas[source.descriptor->m_typename];
          if (schema == 0) schema = writer.add_schema(source.descriptor->m_typename, "omgidl", message_idl());
          const std::uint16_t id = writer.add_channel(schema, source.topic, "cdr",
                                                      {{"partition", sample.partition}, {"dds_type", source.descriptor->m_typename}});
          channel = channels.emplace(std::make_pair(sample.topic, sample.partition), id).first;
        }
        writer.write(mcap::Message{channel->second, sequences[channel->second]++, sample.receive_ns, sample.source_ns,
                                   std::move(sample.cdr)});
        ++written[sample.topic];
      }
      // The batch counts as written once it is in the file (or in the open chunk, which close() writes).
      if (done) {
        writer.close();
      } else if (std::chrono::steady_clock::now() - last_flush >= flush_every) {
        writer.flush();
        last_flush = std::chrono::steady_clock::now();
      }
      {
        const std::lock_guard lock(mutex_);
        for (std::size_t i = 0; i < written.size(); ++i) tallies_[i].written += written[i];
      }
      file_bytes_ = writer.stats().file_bytes;
      if (done) return;
    } catch (const mcap::WriteError& e) {
      // The batch is counted as lost with the chunk that failed (part of it may be in an earlier chunk).
      fail(e);
      const std::lock_guard lock(mutex_);
      for (const Sample& s : batch) ++tallies_[s.topic].dropped;
      if (done) return;
    }
  }
}

bool FlightRecorder::finish() {
  {
    const std::lock_guard lock(mutex_);
    done_ = true;
  }
  wake_.notify_one();
  if (writer_.joinable()) writer_.join();
  return failure().empty();
}

std::map<std::string, TopicTally> FlightRecorder::tallies() const {
  const std::lock_guard lock(mutex_);
  std::map<std::string, TopicTally> by_topic;
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    TopicTally& t = by_topic[sources_[i]->topic];
    t.received += tallies_[i].received;
    t.written += tallies_[i].written;
    t.dropped += tallies_[i].dropped;
    t.lost += tallies_[i].lost;
    t.bytes += tallies_[i].bytes;
  }
  return by_topic;
}

std::string FlightRecorder::failure() const {
  const std::lock_guard lock(mutex_);
  return failure_;
}

}  // namespace cinemesh::recorder

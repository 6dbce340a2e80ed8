#include "cinemesh/common/dds.hpp"

#include "cinemesh/common/net.hpp"

#include <algorithm>
#include <array>
#include <mutex>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace cinemesh::dds {

DdsError::DdsError(const std::string& call, dds_return_t code)
    : std::runtime_error(call + " failed: " + dds_strretcode(code) + " (" + std::to_string(code) + ")"), code_(code) {}

dds_domainid_t unused_domain(int first, int count, unsigned seed) {
  for (int attempt = 0; attempt < 2 * count; ++attempt) {
    const int domain = first + static_cast<int>((seed + 37U * static_cast<unsigned>(attempt)) % static_cast<unsigned>(count));
    try {
      net::UdpSocket::bind("127.0.0.1", static_cast<std::uint16_t>(7400 + 250 * domain + 10));
      return static_cast<dds_domainid_t>(domain);
    } catch (const net::NetError&) {
    }
  }
  throw std::runtime_error("no free DDS domain among " + std::to_string(first) + ".." + std::to_string(first + count - 1) +
                           " on this machine");
}

dds_entity_t check(dds_entity_t result, const char* call) {
  if (result < 0) throw DdsError(call, result);
  return result;
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

Entity::~Entity() {
  // A child already deleted with its participant answers "bad parameter": nothing to do.
  if (handle_ > 0) dds_delete(handle_);
}

Qos::Qos() : qos_(dds_create_qos()) {}
Qos::Qos(const Qos& other) : qos_(dds_create_qos()) { dds_copy_qos(qos_, other.qos_); }
Qos::~Qos() { dds_delete_qos(qos_); }

Qos& Qos::reliable() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  return *this;
}
Qos& Qos::best_effort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::transient_local() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}
Qos& Qos::keep_last(int depth) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::keep_all() {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, 0);
  return *this;
}
Qos& Qos::deadline(std::chrono::milliseconds period) {
  dds_qset_deadline(qos_, DDS_MSECS(period.count()));
  return *this;
}
Qos& Qos::liveliness_automatic(std::chrono::milliseconds lease) {
  dds_qset_liveliness(qos_, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(lease.count()));
  return *this;
}
Qos& Qos::exclusive_ownership(int strength) {
  dds_qset_ownership(qos_, DDS_OWNERSHIP_EXCLUSIVE);
  dds_qset_ownership_strength(qos_, strength);
  return *this;
}

Qos& Qos::partition(const std::string& name) {
  dds_qset_partition1(qos_, name.c_str());
  return *this;
}


namespace {

// Every writer's count of samples written, by topic, for the whole process.
struct SentCounters {
  std::mutex mutex;
  std::map<std::string, std::atomic<std::uint64_t>> by_topic;  // a map: its counters never move
};

SentCounters& sent_counters() {
  static SentCounters counters;
  return counters;
}

}  // namespace

std::atomic<std::uint64_t>& sent_counter(dds_entity_t topic) {
  std::array<char, 256> name{};
  check(dds_get_name(topic, name.data(), name.size()), "dds_get_name");
  SentCounters& counters = sent_counters();
  const std::lock_guard lock(counters.mutex);
  return counters.by_topic[name.data()];
}

std::map<std::string, std::uint64_t> samples_sent() {
  SentCounters& counters = sent_counters();
  const std::lock_guard lock(counters.mutex);
  std::map<std::string, std::uint64_t> sent;
  for (const auto& [topic, n] : counters.by_topic) sent[topic] = n.load();
  return sent;
}

std::string describe_samples_sent() {
  std::string text;
  for (const auto& [topic, n] : samples_sent()) text += (text.empty() ? "" : ", ") + topic + " " + std::to_string(n);
  return text.empty() ? "none" : text;
}

namespace {

std::filesystem::path identity_file(const Credentials& c, const char* name) { return c.dir / c.identity / name; }

/// The participant QoS of a secure node: DDS Security's three plugins and the node's files.
Qos secure_participant_qos(const Credentials& c) {
  c.check_files();
  Qos qos;
  const auto set = [&](const std::string& name, const std::string& value) { dds_qset_prop(qos.get(), name.c_str(), value.c_str()); };
  const auto file = [](const std::filesystem::path& path) { return "file:" + std::filesystem::absolute(path).string(); };
  const std::string plugins = CINEMESH_DDS_SECURITY_PLUGIN_DIR;
  for (const auto& [kind, library, init, finalize] :
       {std::tuple{"auth", "libdds_security_auth.so", "init_authentication", "finalize_authentication"},
        std::tuple{"crypto", "libdds_security_crypto.so", "init_crypto", "finalize_crypto"},
        std::tuple{"access", "libdds_security_ac.so", "init_access_control", "finalize_access_control"}}) {
    const std::string prefix = std::string("dds.sec.") + kind + ".library.";
    set(prefix + "path", plugins + "/" + library);
    set(prefix + "init", init);
    set(prefix + "finalize", finalize);
  }
  set("dds.sec.auth.identity_ca", file(c.dir / "ca.pem"));
  set("dds.sec.auth.identity_certificate", file(identity_file(c, "identity.pem")));
  set("dds.sec.auth.private_key", file(identity_file(c, "identity.key")));
  set("dds.sec.access.permissions_ca", file(c.dir / "ca.pem"));
  set("dds.sec.access.governance", file(c.dir / "governance.p7s"));
  set("dds.sec.access.permissions", file(c.dir / "permissions.p7s"));
  return qos;
}

}  // namespace

void Credentials::check_files() const {
  const std::filesystem::path plugin = std::filesystem::path(CINEMESH_DDS_SECURITY_PLUGIN_DIR) / "libdds_security_auth.so";
  if (!std::filesystem::is_regular_file(plugin)) {
    throw std::runtime_error("DDS Security: no plugin " + plugin.string() + " (Debian package libddsc0debian)");
  }
  // A machine holds its own private key only: a folder with the CA's or another
  // node's would let whoever takes the machine act as that node.
  if (std::filesystem::exists(dir / "ca.key")) {
    throw std::runtime_error("DDS Security: " + dir.string() + " holds the CA's private key (ca.key), which stays on the "
                             "operator's laptop: start '" + identity + "' from its bundle, `cinemesh keys export " + dir.string() +
                             " --for " + identity + " OUT`");
  }
  std::vector<std::string> others;
  if (std::filesystem::is_directory(dir)) {
    for (const std::filesystem::directory_entry& entry : std::filesystem::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name != identity && std::filesystem::exists(entry.path() / "identity.key")) others.push_back(name);
    }
  }
  if (!others.empty()) {
    std::sort(others.begin(), others.end());
    const std::size_t shown = std::min<std::size_t>(others.size(), 4);
    std::string names;
    for (std::size_t k = 0; k < shown; ++k) names += (k > 0 ? ", " : "") + others[k];
    throw std::runtime_error("DDS Security: " + dir.string() + " holds the private keys of " + std::to_string(others.size()) +
                             " other identities (" + names + (others.size() > shown ? ", ..." : "") +
                             "): a node starts from its own bundle only, `cinemesh keys export DIR --for " + identity + " OUT`");
  }
  for (const std::filesystem::path& f : {dir / "ca.pem", dir / "governance.p7s", dir / "permissions.p7s",
                                         identity_file(*this, "identity.pem"), identity_file(*this, "identity.key")}) {
    if (!std::filesystem::is_regular_file(f)) {
      throw std::runtime_error("DDS Security: no " + f.string() + " for identity '" + identity +
                               "' (make the keys with `cinemesh keys init " + dir.string() + "`)");
    }
  }
}

Participant::Participant(dds_domainid_t domain, const std::optional<Credentials>& credentials)
    : entity_(check(dds_create_participant(domain, credentials ? secure_participant_qos(*credentials).get() : nullptr, nullptr),
                    credentials ? "dds_create_participant (secure)" : "dds_create_participant")) {}

std::string first_partition(const dds_qos_t* qos) {
  uint32_t count = 0;
  char** names = nullptr;
  std::string first;
  if (dds_qget_partition(qos, &count, &names)) {
    if (count > 0) first = names[0];
    for (uint32_t i = 0; i < count; ++i) dds_free(names[i]);
    dds_free(names);
  }
  return first;
}

std::optional<std::string> WriterPartitions::of(dds_entity_t reader, dds_instance_handle_t writer) {
  if (const auto found = known_.find(writer); found != known_.end()) return found->second;
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, writer);
  if (endpoint == nullptr) return std::nullopt;
  const std::string first = first_partition(endpoint->qos);
  dds_builtintopic_free_endpoint(endpoint);
  return known_.emplace(writer, first).first->second;
}

WaitSet::WaitSet(const Participant& participant)
    : entity_(check(dds_create_waitset(participant.get()), "dds_create_waitset")) {}

void WaitSet::attach_entity(dds_entity_t reader) {
  Entity condition(check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition"));
  check(dds_waitset_attach(entity_.get(), condition.get(), reader), "dds_waitset_attach");
  conditions_.push_back(std::move(condition));
}

bool WaitSet::wait(std::chrono::milliseconds timeout) const {
  return check(dds_waitset_wait(entity_.get(), nullptr, 0, DDS_MSECS(timeout.count())), "dds_waitset_wait") > 0;
}

}  // namespace cinemesh::dds

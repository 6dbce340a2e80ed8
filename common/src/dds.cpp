#include "cinemesh/common/dds.hpp"

namespace cinemesh::dds {

DdsError::DdsError(const std::string& call, dds_return_t code)
    : std::runtime_error(call + " failed: " + dds_strretcode(code) + " (" + std::to_string(code) + ")"), code_(code) {}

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

Participant::Participant(dds_domainid_t domain)
    : entity_(check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant")) {}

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

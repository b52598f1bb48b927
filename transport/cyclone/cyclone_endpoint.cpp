#include "cyclone_endpoint.hpp"

#include "cyclone_string_scan.hpp"
#include "mitl/transport/transport_error.hpp"

namespace mitl::transport::cyclone {
namespace {

std::string topic_name(dds_entity_t topic) {
  char name[256] = {};
  return dds_get_name(topic, name, sizeof name) >= 0 ? std::string(name) : std::string("?");
}

}  // namespace

dds_entity_t make_reader(dds_entity_t participant, dds_entity_t topic, const dds_qos_t* qos,
                         const dds_listener_t* listener, const std::string& who) {
  const dds_entity_t r = dds_create_reader(participant, topic, qos, listener);
  if (r < 0) throw TransportError(who + ": cannot create the reader of " + topic_name(topic) + ": " + dds_strretcode(r));
  return r;
}

dds_entity_t make_writer(dds_entity_t participant, dds_entity_t topic, const dds_qos_t* qos,
                         const dds_listener_t* listener, const std::string& who) {
  const dds_entity_t w = dds_create_writer(participant, topic, qos, listener);
  if (w < 0) throw TransportError(who + ": cannot create the writer of " + topic_name(topic) + ": " + dds_strretcode(w));
  return w;
}

std::vector<dds_instance_handle_t> matched_now(dds_entity_t local, bool local_is_reader) {
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n = local_is_reader ? dds_get_matched_publications(local, handles.data(), handles.size())
                                           : dds_get_matched_subscriptions(local, handles.data(), handles.size());
    if (n < 0) return {};
    if (static_cast<std::size_t>(n) <= handles.size()) {
      handles.resize(static_cast<std::size_t>(n));
      return handles;
    }
    handles.resize(static_cast<std::size_t>(n));  // more matched than room: ask again
  }
}

void detach_listener(dds_entity_t entity) {
  if (entity > 0) (void)dds_set_listener(entity, nullptr);
}

void require_scannable(const dds_topic_descriptor_t& type) {
  if (!scannable(type.m_ops)) {
    throw TransportError(std::string("Cyclone DDS: type ") + type.m_typename +
                         " has a construct transport/cyclone/cyclone_string_scan.cpp does not cover");
  }
}

std::optional<protocol::ParticipantId> sender(MatchedEndpoints& guids, const CycloneEndpoint& e,
                                              dds_instance_handle_t writer, Take t) {
  if (t == Take::NoData || t == Take::Unheard) return std::nullopt;  // Unheard: the session logged it
  const auto guid = guids.writer(e.entity, writer);
  if (t == Take::Rejected) {
    protocol::log_limited("cyclone-rejected-" + e.topic,
                          "rejected a sample on " + e.topic + " from participant " +
                              (guid ? guid->participant().hex() : std::string("?")) +
                              ": a string in it has a NUL inside, or its payload is cut short");
    return std::nullopt;
  }
  if (!guid) {
    log_unknown(e, "writer");
    return std::nullopt;
  }
  return guid->participant();
}

void log_unknown(const CycloneEndpoint& e, const char* what) {
  protocol::log_limited("cyclone-unknown-" + e.topic, "ignored an event of a " + std::string(what) + " on " + e.topic +
                                                          " that Cyclone no longer knows");
}

}  // namespace mitl::transport::cyclone

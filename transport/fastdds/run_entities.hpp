#pragma once
/// \file run_entities.hpp
/// What the world's bus and an agent's link both create first on their participant (private to
/// transport/): the run's four wire types and one publisher and one subscriber.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <string>

#include "dds_util.hpp"
#include "mitlPubSubTypes.h"

namespace mitl::transport::detail {

struct RunEntities {
  std::string obs_type, dec_type, status_type, control_type;  ///< registered type names
  std::string task_order_type, task_reply_type;                 ///< live tasks (task_desk.hpp)
  eprosima::fastdds::dds::Publisher* publisher = nullptr;     ///< owned by the participant
  eprosima::fastdds::dds::Subscriber* subscriber = nullptr;   ///< owned by the participant
};

/// Registers the wire types with `participant` and creates its publisher and subscriber.
/// Throws TransportError (naming `who`) when the middleware refuses.
inline RunEntities create_run_entities(eprosima::fastdds::dds::DomainParticipant& participant, const std::string& who) {
  namespace dds = eprosima::fastdds::dds;
  RunEntities e;
  e.obs_type = register_type<mitl_wire::ObservationPubSubType>(participant);
  e.dec_type = register_type<mitl_wire::DecisionPubSubType>(participant);
  e.status_type = register_type<mitl_wire::StatusPubSubType>(participant);
  e.control_type = register_type<mitl_wire::ControlPubSubType>(participant);
  e.task_order_type = register_type<mitl_wire::TaskOrderPubSubType>(participant);
  e.task_reply_type = register_type<mitl_wire::TaskReplyPubSubType>(participant);
  e.publisher = participant.create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  e.subscriber = participant.create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!e.publisher || !e.subscriber) throw TransportError(who + ": cannot create publisher/subscriber");
  return e;
}

}  // namespace mitl::transport::detail

#include "dds/participant.hpp"
#include "dds/participant_qos.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <cstdlib>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>
#include <thread>

namespace canopy::detail {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

std::string dds_topic_name(const std::string& topic) { return "rt" + topic; }

bool wait_for_match(dds::DataWriter* writer, std::chrono::milliseconds timeout, dds::DataReader* reader) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    dds::PublicationMatchedStatus published;
    writer->get_publication_matched_status(published);
    dds::SubscriptionMatchedStatus subscribed;
    if (reader != nullptr) reader->get_subscription_matched_status(subscribed);
    if (published.current_count > 0 && (reader == nullptr || subscribed.current_count > 0)) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string ros_topic_name(const std::string& dds_topic) {
  return dds_topic.starts_with("rt/") ? dds_topic.substr(2) : dds_topic;
}

std::string ros_type_name(const std::string& dds_type) {
  const auto marker = dds_type.find("::dds_::");
  if (marker == std::string::npos || !dds_type.ends_with("_")) return dds_type;
  std::string package = dds_type.substr(0, marker);
  for (auto pos = package.find("::"); pos != std::string::npos; pos = package.find("::"))
    package.replace(pos, 2, "/");
  return package + "/" + dds_type.substr(marker + 8, dds_type.size() - marker - 9);
}

namespace {

rtps::Locator_t loopback_locator() {
  rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, 127, 0, 0, 1);
  return locator;
}

}  // namespace

// Everything on 127.0.0.1: no builtin transports, UDPv4 bound to loopback, unicast
// metatraffic (so no multicast socket), peers found on loopback ports, plus shared
// memory with a segment large enough for camera frames.
dds::DomainParticipantQos localhost_participant_qos(const std::string& name, LoopbackTransports transports) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(name);
  qos.transport().use_builtin_transports = false;
  if (!transports.udp) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(16 * 1024 * 1024);
    qos.transport().user_transports.push_back(shm);
    return qos;  // discovery runs over shared memory too
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = 32;
  udp->sendBufferSize = 4 * 1024 * 1024;
  udp->receiveBufferSize = 4 * 1024 * 1024;
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(16 * 1024 * 1024);
  if (transports.shm) qos.transport().user_transports.push_back(shm);
  qos.transport().user_transports.push_back(udp);
  qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(loopback_locator());
  qos.wire_protocol().builtin.initialPeersList.push_back(loopback_locator());
  // A participant that starts after another's initial announcements learns of it
  // at its next periodic one: every second instead of every 3 s (cheap on loopback).
  qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(1, 0);
  return qos;
}

namespace {

template <class Qos>
void apply(const TopicQos& topic_qos, Qos& qos) {
  qos.reliability().kind = topic_qos.reliability == Reliability::reliable ? dds::RELIABLE_RELIABILITY_QOS
                                                                          : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = topic_qos.durability == Durability::transient_local
                              ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = static_cast<std::int32_t>(topic_qos.depth);
}

}  // namespace

DdsParticipant::DdsParticipant(Discovery discovery, int domain, const std::string& name,
                               dds::DomainParticipantListener* listener) {
  if (discovery == Discovery::off) {
    throw std::runtime_error("DDS is disabled (dds.discovery: off or CANOPY_DISCOVERY=off)");
  }
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE") != nullptr) {
    factory->get_default_participant_qos(qos);  // the user's XML wins
    qos.name(name);
  } else if (discovery == Discovery::localhost) {
    qos = localhost_participant_qos(name, {});
  } else {
    qos = dds::PARTICIPANT_QOS_DEFAULT;
    qos.name(name);
  }
  create(domain, qos, listener);
}

DdsParticipant::DdsParticipant(int domain, const dds::DomainParticipantQos& qos) {
  create(domain, qos, nullptr);
}

void DdsParticipant::create(int domain, const dds::DomainParticipantQos& qos,
                            dds::DomainParticipantListener* listener) {
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(domain, qos, listener,
                                                                                   dds::StatusMask::all());
  if (participant_ == nullptr) {
    throw std::runtime_error("Fast DDS could not create participant '" + qos.name().to_string() +
                             "' on domain " + std::to_string(domain));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error("Fast DDS could not create a publisher or subscriber");
  }
}

DdsParticipant::~DdsParticipant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* DdsParticipant::topic(const std::string& name, const msgs::MessageTypeSupport& type) {
  if (!registered_types_.contains(type.dds_name)) {
    dds::TypeSupport support(type.make_dds_type());
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS refused to register type " + type.dds_name);
    }
    registered_types_.insert(type.dds_name);
  }
  const std::string dds_name = dds_topic_name(name);
  auto& slot = topics_[dds_name];
  if (slot == nullptr) {
    slot = participant_->create_topic(dds_name, type.dds_name, dds::TOPIC_QOS_DEFAULT);
    if (slot == nullptr)
      throw std::runtime_error("Fast DDS could not create topic " + dds_name + " (" + type.name + ")");
  }
  return slot;
}

dds::DataWriter* DdsParticipant::create_writer(const std::string& name, const msgs::MessageTypeSupport& type,
                                               const TopicQos& topic_qos) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  apply(topic_qos, qos);
  qos.data_sharing().off();  // unbounded types: Fast DDS would fall back anyway; SHM carries them
  auto* writer = publisher_->create_datawriter(topic(name, type), qos);
  if (writer == nullptr)
    throw std::runtime_error("Fast DDS could not create a writer on " + dds_topic_name(name));
  return writer;
}

dds::DataReader* DdsParticipant::create_reader(const std::string& name, const msgs::MessageTypeSupport& type,
                                               const TopicQos& topic_qos, dds::DataReaderListener* listener) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  apply(topic_qos, qos);
  qos.data_sharing().off();
  auto* reader = subscriber_->create_datareader(topic(name, type), qos, listener);
  if (reader == nullptr)
    throw std::runtime_error("Fast DDS could not create a reader on " + dds_topic_name(name));
  return reader;
}

}  // namespace canopy::detail

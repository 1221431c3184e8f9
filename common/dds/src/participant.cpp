#include "flydar/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "flydar/common/config.hpp"

namespace flydar::dds {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastrtps::types::ReturnCode_t;

int default_domain() {
  const char* env = std::getenv("FLYDAR_DDS_DOMAIN");
  if (env && *env) {
    char* end = nullptr;
    const long d = std::strtol(env, &end, 10);
    if (end && *end == '\0' && d >= 0 && d <= 232) return static_cast<int>(d);
    throw std::runtime_error(std::string("FLYDAR_DDS_DOMAIN='") + env + "' is not a domain id 0..232");
  }
  return 0;
}

namespace {
// True if Fast DDS's own start-up would have found an XML file (env variable or ./DEFAULT file).
bool default_xml_present() {
  const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  if (env && *env) return true;
  std::error_code ec;
  return std::filesystem::exists("DEFAULT_FASTRTPS_PROFILES.xml", ec);
}
}  // namespace

Participant::Participant(const ParticipantOptions& options) : name_(options.name) {
  auto* factory = DomainParticipantFactory::get_instance();
  // Must come before any default QoS is read, or the XML profiles are ignored.
  factory->load_profiles();
  bool from_xml = default_xml_present();
  if (!options.profile_file.empty()) {
    std::error_code ec;
    if (!std::filesystem::exists(options.profile_file, ec))
      throw ConfigError(options.profile_file, "", 0, "DDS profile file does not exist");
    if (factory->load_XML_profiles_file(options.profile_file) != ReturnCode_t::RETCODE_OK)
      throw ConfigError(options.profile_file, "", 0, "is not a valid Fast DDS XML profiles file");
    // Fast DDS 2.9 keeps the default participant QoS it computed before this file was loaded;
    // resetting it makes the file's default participant profile (transports, discovery,
    // security properties) the default.
    factory->set_default_participant_qos(eprosima::fastdds::dds::PARTICIPANT_QOS_DEFAULT);
    from_xml = true;
  }

  DomainParticipantQos qos;
  if (!options.participant_profile.empty()) {
    if (factory->get_participant_qos_from_profile(options.participant_profile, qos) != ReturnCode_t::RETCODE_OK)
      throw ConfigError(options.profile_file, options.participant_profile, 0, "DDS participant profile not found");
    from_xml = true;
  } else {
    qos = factory->get_default_participant_qos();
  }
  if (!options.name.empty()) qos.name(options.name);
  if (!from_xml) {
    // No XML: UDPv4 only. The shared-memory transport dies with SIGBUS on a small /dev/shm.
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = 4 << 20;
    udp->receiveBufferSize = 4 << 20;
    qos.transport().user_transports.push_back(udp);
    qos.transport().send_socket_buffer_size = 4 << 20;
    qos.transport().listen_socket_buffer_size = 4 << 20;
    // Discovery of a restarted process: the running participants learn of it from its initial
    // announcements, but it learns of them only from their periodic ones (Fast DDS default every
    // 3 s), which dominated kill -9 recovery (test-fault-kill). Announce every 0.5 s (tiny
    // multicast messages) and send the initial burst faster; the lease stays at its default.
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(0, 500'000'000);
    discovery.initial_announcements.count = 10;
    discovery.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 50'000'000);
  }
  domain_ = options.domain >= 0 ? options.domain : default_domain();
  participant_ = factory->create_participant(static_cast<eprosima::fastdds::dds::DomainId_t>(domain_), qos);
  if (!participant_) throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(domain_));
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create DDS publisher/subscriber");
  spdlog::debug("DDS participant '{}' on domain {}{}", name_, domain_, from_xml ? " (XML profiles)" : " (UDPv4)");
}

Participant::~Participant() {
  if (participant_) {
    // Entities go before the participant; listeners of Writer/Reader were detached by their owners.
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

eprosima::fastdds::dds::Topic* Participant::topic(const std::string& name, eprosima::fastdds::dds::TypeSupport type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register DDS type " + type_name);
  }
  auto* t = participant_->create_topic(name, type_name, eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create DDS topic " + name + " (" + type_name + ")");
  topics_[name] = t;
  return t;
}

}  // namespace flydar::dds

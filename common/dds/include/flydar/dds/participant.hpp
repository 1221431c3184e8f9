#pragma once
// One Fast DDS DomainParticipant per process, created from XML profiles.
//
// Profiles: load_profiles() runs first, so FASTRTPS_DEFAULT_PROFILES_FILE (the variable Fast DDS
// 2.9 reads) and ./DEFAULT_FASTRTPS_PROFILES.xml are honoured; --dds-profile FILE loads another
// file on top. The participant takes the default participant profile of the loaded XML. Without
// any XML file the participant uses UDPv4 only (no shared memory: a small /dev/shm makes the SHM
// transport die with SIGBUS) on domain FLYDAR_DDS_DOMAIN (env) or 0.
//
// Destruction deletes every contained entity (delete_contained_entities) before the participant;
// Writer/Reader objects must be destroyed first (they are owned by the node, which ends before).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace flydar::dds {

struct ParticipantOptions {
  std::string name;                  // participant name (shows in discovery), e.g. "rate-estimator"
  std::string profile_file;          // --dds-profile: XML file to load (empty: defaults only)
  std::string participant_profile;   // profile name in the XML (empty: the default profile)
  int domain = -1;                   // -1: FLYDAR_DDS_DOMAIN or 0
};

class Participant {
 public:
  // A missing or invalid XML file or profile: ConfigError naming it (exit code 2 in a node);
  // other failures: std::runtime_error.
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* raw() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domain() const { return domain_; }
  const std::string& name() const { return name_; }

  // Registers the type (once) and returns the topic (created once per name).
  eprosima::fastdds::dds::Topic* topic(const std::string& name, eprosima::fastdds::dds::TypeSupport type);

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  int domain_ = 0;
  std::string name_;
};

// The domain a participant without explicit options joins: FLYDAR_DDS_DOMAIN or 0.
int default_domain();

}  // namespace flydar::dds

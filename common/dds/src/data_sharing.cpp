#include "data_sharing.hpp"

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <spdlog/spdlog.h>
#include <sys/statvfs.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>

namespace flydar::dds::data_sharing {

namespace fs = std::filesystem;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastdds::dds::TopicDataType;
using eprosima::fastdds::dds::TypeSupport;
using eprosima::fastrtps::rtps::PropertyPolicyHelper;

namespace {
constexpr const char* kShmDir = "/dev/shm";
constexpr std::string_view kSegmentPrefix = "fast_datasharing_";

std::optional<bool> parse_switch(std::string_view v) {
  if (v == "1" || v == "on" || v == "true") return true;
  if (v == "0" || v == "off" || v == "false") return false;
  return std::nullopt;
}

void record(DomainParticipantQos& qos, bool on) {
  if (auto* p = PropertyPolicyHelper::find_property(qos.properties(), kProperty)) {
    *p = on ? "on" : "off";
  } else {
    qos.properties().properties().emplace_back(kProperty, on ? "on" : "off");
  }
}

// Delegates everything to the generated type; only claims what the IDL guarantees: a fixed size.
class FixedSizeType : public TopicDataType {
 public:
  explicit FixedSizeType(TypeSupport inner) : inner_(std::move(inner)) {
    setName(inner_->getName());
    m_typeSize = inner_->m_typeSize;
    m_isGetKeyDefined = inner_->m_isGetKeyDefined;
    auto_fill_type_information(inner_->auto_fill_type_information());
    auto_fill_type_object(inner_->auto_fill_type_object());
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    return inner_->serialize(data, payload);
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    return inner_->deserialize(payload, data);
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return inner_->getSerializedSizeProvider(data);
  }
  void* createData() override { return inner_->createData(); }
  void deleteData(void* data) override { inner_->deleteData(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    return inner_->getKey(data, handle, force_md5);
  }
  bool is_bounded() const override { return true; }

 private:
  TypeSupport inner_;
};

// Hex octet list of a GUID prefix as Fast DDS names segments: "01.0f.1d.90.d8.ac.a8.ff.01.00.00.00".
std::optional<std::array<unsigned, 12>> parse_prefix(std::string_view s) {
  std::array<unsigned, 12> out{};
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::size_t dot = s.find_first_of("._");
    const std::string_view octet = s.substr(0, dot);
    if (octet.empty() || octet.size() > 2) return std::nullopt;
    unsigned v = 0;
    for (char c : octet) {
      const int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
      if (d < 0) return std::nullopt;
      v = v * 16 + static_cast<unsigned>(d);
    }
    out[i] = v;
    if (dot == std::string_view::npos) return i + 1 == out.size() ? std::optional(out) : std::nullopt;
    s.remove_prefix(dot + 1);
  }
  return out;
}

// Low 16 bits of every live pid (Fast DDS puts only those into a GUID prefix).
std::set<unsigned> live_pid_low_bits() {
  std::set<unsigned> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos) continue;
    out.insert(static_cast<unsigned>(std::stoul(n)) & 0xffffu);
  }
  return out;
}
}  // namespace

bool decide(DomainParticipantQos& qos, const std::string& participant_name) {
  std::optional<bool> on;
  if (const char* env = std::getenv("FLYDAR_DDS_DATA_SHARING"); env && *env) {
    on = parse_switch(env);
    if (!on) spdlog::warn("FLYDAR_DDS_DATA_SHARING='{}' is not 0/1/on/off; data-sharing stays off", env);
  } else if (const auto* p = PropertyPolicyHelper::find_property(qos.properties(), kProperty)) {
    on = parse_switch(*p);
    if (!on) spdlog::warn("DDS profile property {}='{}' is not on/off; data-sharing stays off", kProperty, *p);
  }
  bool result = on.value_or(false);
  if (result) {
    struct statvfs st {};
    const std::uint64_t free_bytes =
        ::statvfs(kShmDir, &st) == 0 ? static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize : 0;
    if (free_bytes < kMinFreeShmBytes) {
      spdlog::warn("{}: data-sharing requested but {} has {} MB free (< {} MB): staying on UDP", participant_name,
                   kShmDir, free_bytes >> 20, kMinFreeShmBytes >> 20);
      result = false;
    }
  }
  record(qos, result);
  return result;
}

bool enabled(const eprosima::fastdds::dds::DomainParticipant* participant) {
  if (!participant) return false;
  const auto* p = PropertyPolicyHelper::find_property(participant->get_qos().properties(), kProperty);
  return p && *p == "on";
}

int remove_stale_segments(const eprosima::fastrtps::rtps::GuidPrefix_t& own_prefix) {
  std::error_code ec;
  std::set<unsigned> live;
  bool live_read = false;
  int removed = 0;
  for (const auto& e : fs::directory_iterator(kShmDir, ec)) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with(kSegmentPrefix)) continue;
    const auto prefix = parse_prefix(std::string_view(name).substr(kSegmentPrefix.size()));
    // Only this host's segments (octets 2-3: host id); octets 4-5: the creator's pid, low 16 bits.
    if (!prefix || (*prefix)[2] != own_prefix.value[2] || (*prefix)[3] != own_prefix.value[3]) continue;
    if (!live_read) {
      live = live_pid_low_bits();
      live_read = true;
    }
    const unsigned pid16 = (*prefix)[4] | ((*prefix)[5] << 8);
    if (live.count(pid16)) continue;
    if (fs::remove(e.path(), ec)) ++removed;
  }
  if (removed) spdlog::info("removed {} data-sharing segment(s) of killed processes from {}", removed, kShmDir);
  return removed;
}

bool is_fixed_size(std::string_view type_name) {
  // Structs of fixed-size members only (idl/Imu.idl, idl/Rate.idl): their CDR size never varies.
  return type_name == "flydar::msg::ImuSample" || type_name == "flydar::msg::RateEstimate";
}

TypeSupport fixed_size_type(TypeSupport type) {
  if (!type || !is_fixed_size(type.get_type_name())) return type;
  return TypeSupport(new FixedSizeType(std::move(type)));
}

}  // namespace flydar::dds::data_sharing

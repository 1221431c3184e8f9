#include "config.hpp"

#include "flydar/common/config.hpp"

namespace flydar::record {

void load_recording_config(const std::string& path, RecordingConfig& config) {
  ConfigMap m = ConfigMap::load_file(path);
  m.get_enum("compression", config.compression, {{"zstd", mcap::Compression::Zstd}, {"none", mcap::Compression::None}});
  m.get("zstd_level", config.zstd_level, 1, 19);
  m.get("chunk_size_kib", config.chunk_size_kib, std::uint64_t{1}, std::uint64_t{1} << 20);
  m.get("flush_interval_s", config.flush_interval_s, 0.0, 3600.0);
  m.get("queue_limit_mib", config.queue_limit_mib, std::uint64_t{1}, std::uint64_t{1} << 16);
  m.get("fsync", config.fsync);
  m.finish();
}

}  // namespace flydar::record

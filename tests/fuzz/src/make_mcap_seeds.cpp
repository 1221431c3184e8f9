// Writes the MCAP seed files of tests/fuzz/corpus/mcap_reader/ with the project's writer: a few
// ImuSample-like messages on two channels, metadata, an attachment, several small chunks; zstd
// and uncompressed, plus an unfinished file (cut inside its last chunk, as after a SIGKILL).
//   build/bin/flydar-fuzz-make-mcap-seeds --out OUTPUT_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/mcap/writer.hpp"

namespace {

void write_seed(const std::string& path, flydar::mcap::Compression compression, const std::string& idl) {
  flydar::mcap::WriterOptions o;
  o.compression = compression;
  o.chunk_size_bytes = 256;
  o.library = "flydar-fuzz-seed";
  flydar::mcap::Writer w(path, o);
  const flydar::mcap::Bytes schema(idl.begin(), idl.end());
  const auto s = w.add_schema("flydar::msg::ImuSample", "omgidl", schema);
  const auto imu = w.add_channel(s, "flydar/imu", "cdr", {{"reliability", "reliable"}});
  const auto rate = w.add_channel(s, "flydar/rate", "cdr");
  w.add_metadata({"flydar.recording", {{"dropped", "0"}, {"topics", "flydar/imu flydar/rate"}}});
  for (std::uint32_t i = 0; i < 24; ++i) {
    flydar::mcap::Bytes payload(48);
    for (std::size_t k = 0; k < payload.size(); ++k) payload[k] = static_cast<std::uint8_t>(i * 7 + k);
    const std::uint64_t t = 1'700'000'000'000'000'000ull + i * 1'000'000ull;
    w.write(i % 3 == 0 ? rate : imu, i, t, t, payload);
  }
  flydar::mcap::Attachment a;
  a.name = "map.txt";
  a.media_type = "text/plain";
  a.data = {'o', 'k'};
  w.add_attachment(a);
  w.close();
}

}  // namespace

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-fuzz-make-mcap-seeds", [&] {
    if (auto path = flydar::cli::find_config_path(argc, argv)) {
      flydar::ConfigMap c = flydar::ConfigMap::load_file(*path);  // no keys: any key is an error
      c.finish();
    }
    std::string out, config_path;
    CLI::App app{"Writes the MCAP seed files of tests/fuzz/corpus/mcap_reader/", "flydar-fuzz-make-mcap-seeds"};
    app.add_option("--config", config_path, "YAML configuration (no keys)");
    app.add_option("--out", out, "Output folder")->required();
    if (auto rc = flydar::cli::parse(app, argc, argv)) return *rc;
    const std::filesystem::path dir(out);
    std::filesystem::create_directories(dir);
    std::ifstream in(std::string(FLYDAR_SOURCE_DIR) + "/idl/Imu.idl");
    const std::string idl((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write_seed((dir / "zstd.mcap").string(), flydar::mcap::Compression::Zstd, idl.substr(0, 400));
    write_seed((dir / "none.mcap").string(), flydar::mcap::Compression::None, idl.substr(0, 400));
    // Unfinished: the uncompressed file cut in half (inside a chunk), as after a SIGKILL.
    std::ifstream full(dir / "none.mcap", std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(full)), std::istreambuf_iterator<char>());
    const std::size_t cut = bytes.size() > 600 ? bytes.size() / 2 : bytes.size();
    std::ofstream(dir / "unfinished.mcap", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
    std::printf("wrote %s/{zstd,none,unfinished}.mcap\n", dir.string().c_str());
    return flydar::cli::kExitOk;
  });
}

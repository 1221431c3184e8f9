// The disk fills up under flydar-record: a 2 MB tmpfs (root only; skipped with the reason
// otherwise) receives a recording of flydar-sim's DDS output (IMU, laser, truth, uncompressed).
// The recorder must stop by itself with exit code 1 and an error naming the file, and what it
// wrote must stay readable: the reader gets the complete chunks and `--recover` rewrites them
// into a complete file elsewhere.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "flydar/mcap/reader.hpp"
#include "flydar/testing/process.hpp"

namespace flydar {
namespace {

using namespace std::chrono_literals;
using flydar::testing::bin_path;
using flydar::testing::ChildProcess;

class Tmpfs {
 public:
  explicit Tmpfs(const std::string& dir, const char* size) : dir_(dir) {
    std::filesystem::create_directories(dir);
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, (std::string("size=") + size).c_str()) == 0;
    if (!mounted_) error_ = std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  std::string dir_, error_;
  bool mounted_ = false;
};

std::uint64_t count_messages(const std::string& path, bool scan) {
  mcap::ReaderOptions o;
  o.force_scan = scan;
  mcap::Reader reader(path, o);
  auto cursor = reader.messages();
  mcap::MessageView v;
  std::uint64_t n = 0;
  while (cursor.next(v)) ++n;
  return n;
}

TEST(FaultDiskFull, RecorderStopsCleanlyAndTheFileStaysReadable) {
  if (::geteuid() != 0) GTEST_SKIP() << "SKIPPED: needs root to mount a 2 MB tmpfs (run as root, e.g. in CI)";
  const std::string dir = flydar::testing::temp_dir("fault-disk");
  const std::string mnt = dir + "/full";
  Tmpfs fs(mnt, "2m");
  if (!fs.mounted()) GTEST_SKIP() << "SKIPPED: cannot mount a tmpfs here: " << fs.error();
  const std::string domain = std::to_string(flydar::testing::unique_domain());
  const std::map<std::string, std::string> env = {{"FLYDAR_DDS_DOMAIN", domain}, {"FLYDAR_LOG_LEVEL", "info"}};
  const std::string out = mnt + "/run.mcap";

  ChildProcess recorder(bin_path("flydar-record"), {"-o", out, "--compression", "none", "--flush-interval-s", "0.2"}, env);
  ASSERT_TRUE(recorder.wait_for_output("recording", 10s) || recorder.running()) << recorder.stderr_text();
  ChildProcess sim(bin_path("flydar-sim"), {"--scenario", "hover", "--dds", "--quiet"}, env);

  const auto code = recorder.wait(60s);
  ASSERT_TRUE(code) << "the recorder did not stop on a full disk";
  const std::string log = recorder.stdout_text() + recorder.stderr_text();
  std::printf("recorder exit code %d; file %s is %ju bytes; log tail:\n%s\n", *code, out.c_str(),
              static_cast<std::uintmax_t>(std::filesystem::file_size(out)),
              log.substr(log.size() > 600 ? log.size() - 600 : 0).c_str());
  EXPECT_EQ(*code, 1) << log;
  EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
  EXPECT_NE(log.find(out), std::string::npos) << "the error names the file";

  // What is on the disk is readable: the complete chunks by the scan, all of them by --recover.
  std::uint64_t scanned = 0;
  EXPECT_NO_THROW(scanned = count_messages(out, true));
  EXPECT_GT(scanned, 1000u);
  const std::string fixed = dir + "/fixed.mcap";
  ChildProcess recover(bin_path("flydar-record"), {"--recover", out, "-o", fixed}, env);
  const auto rc = recover.wait(60s);
  ASSERT_TRUE(rc);
  EXPECT_EQ(*rc, 0) << recover.stderr_text();
  std::uint64_t recovered = 0;
  EXPECT_NO_THROW(recovered = count_messages(fixed, false));
  std::printf("readable after the disk filled: %ju messages by scan, %ju after --recover\n",
              static_cast<std::uintmax_t>(scanned), static_cast<std::uintmax_t>(recovered));
  EXPECT_EQ(recovered, scanned);
  sim.stop();
  std::filesystem::remove_all(dir + "/fixed.mcap");
}

}  // namespace
}  // namespace flydar

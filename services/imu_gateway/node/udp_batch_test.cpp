// Batched UDP receive: every queued datagram in one call, intact and in order, with the kernel's
// receive time rather than the read time; limits on count and buffer space hold.
#include "udp_batch.hpp"

#include <gtest/gtest.h>

#include <thread>

#include <poll.h>

#include "flydar/common/io/udp.hpp"
#include "flydar/common/time.hpp"

namespace flydar::imu {
namespace {

struct Link {
  io::UdpSocket rx = *io::UdpSocket::bind({"127.0.0.1", 0});
  io::UdpSocket tx = *io::UdpSocket::bind({"127.0.0.1", 0});
  Link() { EXPECT_TRUE(tx.connect({"127.0.0.1", rx.local_port()})); }
  void send(std::size_t size, std::uint8_t tag) {
    std::vector<std::uint8_t> d(size, tag);
    ASSERT_TRUE(tx.send(d).ok());
  }
};

// The kernel turns receive stamping on through deferred work after the first socket asks: on a
// fresh host the first datagrams may be stamped at recvmsg. Probe until stamps are live (2 s).
void wait_for_live_stamps(Link& link) {
  std::vector<std::uint8_t> buf(256 * 1024);
  for (int attempt = 0; attempt < 200; ++attempt) {
    link.send(4, 0xAA);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::vector<Chunk> chunks;
    const auto r = receive_batch(link.rx.fd(), buf, 100, chunks);
    ASSERT_TRUE(r.ok()) << r.message;
    if (!chunks.empty() && chunks.back().kernel_time) return;
  }
  FAIL() << "the kernel never stamped a received datagram within 2 s";
}

TEST(UdpBatch, TakesEveryQueuedDatagramWithItsKernelReceiveTime) {
  Link link;
  ASSERT_TRUE(enable_receive_timestamps(link.rx.fd()));
  ASSERT_NO_FATAL_FAILURE(wait_for_live_stamps(link));
  for (std::uint8_t i = 0; i < 20; ++i) link.send(10u + i, i);
  const std::int64_t sent = host_now_ns();
  // On a loaded host the kernel may deliver loopback datagrams (and stamp them) a while after the
  // send call: take the reference once the socket is readable, then let 30 ms pass before reading.
  pollfd p{link.rx.fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 2000), 1);
  const std::int64_t queued = host_now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  const std::int64_t before_read = host_now_ns();

  std::vector<std::uint8_t> buf(256 * 1024);
  std::vector<Chunk> chunks;
  const auto r = receive_batch(link.rx.fd(), buf, 100, chunks);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.count, 20u);
  ASSERT_EQ(chunks.size(), 20u);
  std::size_t offset = 0;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    EXPECT_EQ(chunks[i].offset, offset);
    EXPECT_EQ(chunks[i].size, 10 + i);
    EXPECT_EQ(buf[chunks[i].offset], i);
    EXPECT_EQ(buf[chunks[i].offset + chunks[i].size - 1], i);
    offset += chunks[i].size;
    if (i > 0) {
      EXPECT_GE(chunks[i].arrival_ns, chunks[i - 1].arrival_ns);
    }
    // Kernel delivery times: by the time the socket was readable (the rest of the burst within
    // 10 ms of it), well before the read 30 ms later; not the read time.
    EXPECT_TRUE(chunks[i].kernel_time) << i;
    EXPECT_LE(chunks[i].arrival_ns, queued + 10'000'000) << i;
    EXPECT_LT(chunks[i].arrival_ns, before_read - 15'000'000) << i;
    EXPECT_GT(chunks[i].arrival_ns, sent - kNsPerSec) << i;
  }
  chunks.clear();
  EXPECT_EQ(receive_batch(link.rx.fd(), buf, 10, chunks).status, io::IoStatus::Timeout);
  EXPECT_TRUE(chunks.empty());
}

TEST(UdpBatch, WithoutTimestampsArrivalIsTheReadTime) {
  Link link;
  link.send(8, 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::int64_t before = host_now_ns();
  std::vector<std::uint8_t> buf(1024);
  std::vector<Chunk> chunks;
  ASSERT_TRUE(receive_batch(link.rx.fd(), buf, 100, chunks).ok());
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_GE(chunks[0].arrival_ns, before);
  EXPECT_FALSE(chunks[0].kernel_time);
}

TEST(UdpBatch, StopsAtTheDatagramLimitAndWhenTheBufferIsFull) {
  Link link;
  for (std::uint8_t i = 0; i < 5; ++i) link.send(40, i);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::vector<std::uint8_t> big(256 * 1024);
  std::vector<Chunk> chunks;
  auto r = receive_batch(link.rx.fd(), big, 100, chunks, 2);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.count, 2u);
  // A buffer smaller than a largest datagram takes one datagram per call (never a truncated one).
  std::vector<std::uint8_t> small(100);
  chunks.clear();
  r = receive_batch(link.rx.fd(), small, 100, chunks);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.count, 1u);
  EXPECT_EQ(small[0], 2);
  chunks.clear();
  r = receive_batch(link.rx.fd(), big, 100, chunks);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.count, 2u);
  EXPECT_EQ(big[chunks[1].offset], 4);
}

}  // namespace
}  // namespace flydar::imu

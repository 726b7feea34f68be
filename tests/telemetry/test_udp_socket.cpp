// UdpSocket over the loopback interface: a datagram arrives whole with its sender, a longer one
// is cut to the buffer and says so, nothing pending returns at once, the tick's receive and send
// allocate nothing, and set-up errors name the address with the system's reason (strerror).

#include "mpcue/telemetry/udp_socket.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include "support/allocation_counter.hpp"

namespace mpcue {
namespace {

// The message of what `f` throws as E; a failure if it throws nothing.
template <class E, class F>
std::string thrown(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "nothing thrown";
  return {};
}

TEST(UdpSocket, ADatagramCrossesTheLoopbackWholeWithItsSender) {
  const UdpSocket receiver(UdpEndpoint{kLoopbackAddress, 0}),
      sender(UdpEndpoint{kLoopbackAddress, 0});
  const UdpEndpoint to = receiver.local_endpoint(), from = sender.local_endpoint();
  ASSERT_EQ(to.address, kLoopbackAddress);
  ASSERT_GT(to.port, 0);
  std::array<std::uint8_t, 144> bytes{};
  std::iota(bytes.begin(), bytes.end(), std::uint8_t{1});
  ASSERT_EQ(sender.send(bytes, to), 0);
  ASSERT_TRUE(receiver.wait_readable(1000));
  std::array<std::uint8_t, 2048> buffer{};
  const UdpReceipt r = receiver.receive(buffer);
  ASSERT_TRUE(r.has_datagram());
  EXPECT_EQ(r.size, bytes.size());
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.from, from);
  EXPECT_EQ(std::memcmp(buffer.data(), bytes.data(), bytes.size()), 0);
  // One datagram sent, one received: the next receive finds nothing.
  EXPECT_EQ(receiver.receive(buffer).status, UdpReceipt::Status::kNothingPending);
}

TEST(UdpSocket, ReceiveWithNothingPendingReturnsAtOnce) {
  const UdpSocket socket(UdpEndpoint{kLoopbackAddress, 0});
  std::array<std::uint8_t, 64> buffer{};
  // A blocking socket would hang here (ctest's timeout would end the test).
  for (int i = 0; i < 3; ++i) {
    const UdpReceipt r = socket.receive(buffer);
    EXPECT_EQ(r.status, UdpReceipt::Status::kNothingPending);
    EXPECT_EQ(r.size, 0u);
    EXPECT_FALSE(r.has_datagram());
  }
  EXPECT_FALSE(socket.wait_readable(0));
}

TEST(UdpSocket, ALongerDatagramIsCutToTheBufferAndSaysSo) {
  const UdpSocket receiver(UdpEndpoint{kLoopbackAddress, 0}), sender;
  std::array<std::uint8_t, 300> bytes{};
  bytes.fill(7);
  ASSERT_EQ(sender.send(bytes, receiver.local_endpoint()), 0);
  ASSERT_TRUE(receiver.wait_readable(1000));
  std::array<std::uint8_t, 100> buffer{};
  const UdpReceipt r = receiver.receive(buffer);
  ASSERT_TRUE(r.has_datagram());
  EXPECT_EQ(r.size, buffer.size());
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(buffer.back(), 7);
}

TEST(UdpSocket, ReceiveAndSendInTheTickAllocateNothing) {
  const UdpSocket receiver(UdpEndpoint{kLoopbackAddress, 0}), sender;
  const UdpEndpoint to = receiver.local_endpoint();
  std::array<std::uint8_t, 216> bytes{};
  std::array<std::uint8_t, 2048> buffer{};
  const long before = test_support::allocations();
  int sent = 0, received = 0;
  for (int i = 0; i < 100; ++i) {
    sent += sender.send(bytes, to) == 0 ? 1 : 0;
    received += receiver.receive(buffer).has_datagram() ? 1 : 0;
  }
  EXPECT_EQ(test_support::allocations(), before);
  EXPECT_EQ(sent, 100);
  EXPECT_GT(received, 0);
}

TEST(UdpSocket, ASendThatCannotGoOutReturnsTheErrno) {
  // Broadcast without SO_BROADCAST: POSIX refuses every such send with EACCES.
  const UdpSocket sender;
  const std::array<std::uint8_t, 4> bytes{};
  EXPECT_EQ(sender.send(bytes, UdpEndpoint{0xffffffff, 5602}), EACCES);
}

TEST(UdpSocket, SetUpErrorsNameTheAddressAndTheReason) {
  const UdpSocket taken(UdpEndpoint{kLoopbackAddress, 0});
  const UdpEndpoint busy = taken.local_endpoint();
  const std::string in_use = thrown<std::runtime_error>([&] { UdpSocket again(busy); });
  EXPECT_EQ(in_use, "cannot listen on 127.0.0.1:" + std::to_string(busy.port) + ": " +
                        std::strerror(EADDRINUSE));
  // 192.0.2.1 (TEST-NET-1, RFC 5737) is no address of this machine.
  const std::string foreign = thrown<std::runtime_error>([] {
    UdpSocket s(UdpEndpoint{0xc0000201, 5601});
  });
  EXPECT_EQ(foreign,
            std::string("cannot listen on 192.0.2.1:5601: ") + std::strerror(EADDRNOTAVAIL));
}

TEST(UdpSocket, EndpointsParseOrSayWhatIsWrong) {
  EXPECT_EQ(parse_udp_endpoint("127.0.0.1:5601"), (UdpEndpoint{kLoopbackAddress, 5601}));
  EXPECT_EQ(parse_udp_endpoint("localhost:1"), (UdpEndpoint{kLoopbackAddress, 1}));
  EXPECT_EQ(parse_udp_endpoint("10.1.2.3:65535"), (UdpEndpoint{0x0a010203, 65535}));
  EXPECT_EQ(to_string(UdpEndpoint{0xc0a80a01, 5602}), "192.168.10.1:5602");
  EXPECT_EQ(parse_ipv4_address("0.0.0.0"), 0u);
  EXPECT_EQ(thrown<std::invalid_argument>([] { (void)parse_udp_endpoint("nowhere:5601"); }),
            "not an IPv4 address: 'nowhere'");
  EXPECT_EQ(thrown<std::invalid_argument>([] { (void)parse_udp_endpoint("127.0.0.1"); }),
            "expected HOST:PORT, got '127.0.0.1'");
  EXPECT_EQ(thrown<std::invalid_argument>([] { (void)parse_udp_endpoint("127.0.0.1:99999"); }),
            "port out of range in '127.0.0.1:99999'");
  EXPECT_EQ(thrown<std::invalid_argument>([] { (void)parse_udp_endpoint("127.0.0.1:0"); }),
            "port out of range in '127.0.0.1:0'");
  for (const char* bad : {":5601", "127.0.0.1:", "127.0.0.1:56x", "127.0.0.1:-1", "1.2.3:5601",
                          "256.0.0.1:5601", "::1:5601"})
    EXPECT_THROW((void)parse_udp_endpoint(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace mpcue

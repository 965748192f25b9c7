#include "handpose/robot/udp_joint_stream.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "handpose/core/error.h"

namespace handpose {
namespace {

TEST(UdpJointStreamTest, OneDatagramPerFrameWithAnglesAndTargets) {
  // A listener on a loopback port the kernel picks.
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  socklen_t len = sizeof(addr);
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  UdpJointStream stream("127.0.0.1:" + std::to_string(ntohs(addr.sin_port)));
  RobotFrame f;
  f.frame = 42;
  f.hand = true;
  f.confidence = 0.8;
  f.pose[Dof::kIndexPipFlexion] = 37.5;
  f.command.counts = {1250, 2500, 3750, 175};
  stream.Publish(f);
  f.frame = 43;
  f.hand = false;
  f.command.state = SafetyState::kWatchdog;
  stream.Publish(f);
  char buf[4096];
  std::vector<nlohmann::json> got;
  for (int i = 0; i < 2; ++i) {
    pollfd p{fd, POLLIN, 0};
    ASSERT_EQ(poll(&p, 1, 2000), 1);
    const ssize_t n = recv(fd, buf, sizeof(buf), 0);
    ASSERT_GT(n, 0);
    got.push_back(nlohmann::json::parse(std::string(buf, n)));
  }
  close(fd);
  EXPECT_EQ(got[0]["frame"], 42);
  EXPECT_EQ(got[0]["angles_deg"]["index_pip_flexion"], 37.5);
  EXPECT_EQ(got[0]["angles_deg"].size(), 21u);
  EXPECT_EQ(got[0]["robot"]["counts"], (std::vector<int>{1250, 2500, 3750, 175}));
  EXPECT_NEAR(got[0]["robot"]["joints_deg"]["f1_inner"].get<double>(), 12.46, 1e-6);
  EXPECT_NEAR(got[0]["robot"]["joints_deg"]["spread"].get<double>(), 10, 1e-6);
  EXPECT_EQ(got[1]["state"], "watchdog");
  EXPECT_TRUE(got[1]["angles_deg"].is_null());
  EXPECT_NE(stream.Summary().find("2 datagrams sent"), std::string::npos);
}

TEST(UdpJointStreamTest, BadAddressesAreInputErrors) {
  EXPECT_THROW(UdpJointStream("localhost"), InputError);  // no port
  EXPECT_THROW(UdpJointStream("127.0.0.1:99999"), InputError);
  EXPECT_THROW(UdpJointStream("127.0.0.1:0"), InputError);
  EXPECT_NO_THROW(UdpJointStream("9870"));  // loopback
  EXPECT_THROW(UdpJointStream("no.such.host.invalid:9"), InputError);
}

}  // namespace
}  // namespace handpose

#include "handpose/robot/udp_joint_stream.h"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "handpose/core/error.h"

namespace handpose {
namespace {

double Round(double v, double unit) { return std::round(v / unit) * unit; }

}  // namespace

UdpJointStream::UdpJointStream(const std::string& address) : address_(address) {
  // "PORT", ":PORT" and "HOST:PORT"; the host defaults to loopback.
  const size_t colon = address.rfind(':');
  const std::string host =
      colon == std::string::npos || colon == 0 ? "127.0.0.1" : address.substr(0, colon);
  const std::string port = colon == std::string::npos ? address : address.substr(colon + 1);
  if (port.empty() || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoul(port.substr(0, 6)) > 65535 || std::stoul(port.substr(0, 6)) == 0) {
    throw InputError(address, "a UDP address is [HOST:]PORT, the port 1 to 65535");
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &found);
  if (rc != 0) throw InputError(address, fmt::format("cannot resolve: {}", gai_strerror(rc)));
  std::memcpy(peer_, found->ai_addr, found->ai_addrlen);
  peer_len_ = found->ai_addrlen;
  freeaddrinfo(found);
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0)
    throw InputError(address, fmt::format("cannot open a socket: {}", std::strerror(errno)));
}

UdpJointStream::~UdpJointStream() {
  if (fd_ >= 0) close(fd_);
}

std::string UdpJointStream::Datagram(const RobotFrame& f) {
  nlohmann::ordered_json j;
  j["v"] = 1;
  j["frame"] = f.frame;
  j["time"] = Round(f.time_s, 1e-6);
  j["wall"] = Round(f.wall_s, 1e-6);
  j["hand"] = f.hand;
  j["confidence"] = Round(f.confidence, 1e-3);
  j["state"] = SafetyStateName(f.command.state);
  nlohmann::ordered_json angles;
  for (int d = 0; d < kNumDofs; ++d) angles[DofTable()[d].name] = Round(f.pose.deg[d], 0.01);
  j["angles_deg"] = f.hand ? angles : nlohmann::ordered_json();
  const BarrettJoints joints = JointsFromCounts(f.command.counts);
  nlohmann::ordered_json robot;
  robot["counts"] = f.command.counts;  // F1, F2, F3, spread
  robot["joints_deg"] = {{"spread", Round(joints.spread_deg, 0.01)},
                         {"f1_inner", Round(joints.fingers[0].inner_deg, 0.01)},
                         {"f1_outer", Round(joints.fingers[0].outer_deg, 0.01)},
                         {"f2_inner", Round(joints.fingers[1].inner_deg, 0.01)},
                         {"f2_outer", Round(joints.fingers[1].outer_deg, 0.01)},
                         {"f3_inner", Round(joints.fingers[2].inner_deg, 0.01)},
                         {"f3_outer", Round(joints.fingers[2].outer_deg, 0.01)}};
  j["robot"] = robot;
  return j.dump();
}

void UdpJointStream::Publish(const RobotFrame& frame) {
  const std::string d = Datagram(frame);
  const ssize_t n = sendto(fd_, d.data(), d.size(), MSG_DONTWAIT,
                           reinterpret_cast<const sockaddr*>(peer_), peer_len_);
  if (n == static_cast<ssize_t>(d.size())) {
    ++sent_;
  } else {
    ++failed_;
  }
}

std::string UdpJointStream::Summary() const {
  return fmt::format("udp {}: {} datagrams sent, {} dropped", address_, sent_, failed_);
}

}  // namespace handpose

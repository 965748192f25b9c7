// The generic stream: one JSON datagram per frame to host:port (loopback by
// default) with the 21 estimated angles and the 4 robot targets, for any other
// robot or middleware. docs/robot.md gives the fields. Sending never blocks; a
// datagram the network refuses is counted and dropped.
#pragma once

#include <string>

#include "handpose/robot/robot_output.h"

namespace handpose {

class UdpJointStream : public RobotOutput {
 public:
  // "HOST:PORT", or "PORT" / ":PORT" for 127.0.0.1. Throws InputError on a bad address.
  explicit UdpJointStream(const std::string& address);
  ~UdpJointStream() override;

  void Publish(const RobotFrame& frame) override;
  std::string Summary() const override;

  // The datagram for a frame (what Publish sends).
  static std::string Datagram(const RobotFrame& frame);

 private:
  std::string address_;
  int fd_ = -1;
  unsigned char peer_[128] = {};  // sockaddr storage
  unsigned peer_len_ = 0;
  long long sent_ = 0, failed_ = 0;
};

}  // namespace handpose

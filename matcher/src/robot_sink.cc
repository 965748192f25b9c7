#include "handpose/matcher/robot_sink.h"

#include <fmt/format.h>
#include <chrono>

#include "handpose/core/error.h"
#include "handpose/robot/udp_joint_stream.h"

namespace handpose {

RobotSink::RobotSink(const RobotSinkOptions& options, const HandModel& model, Handedness hand)
    : mapper_(BarrettMapping::Load(options.mapping_path), model, hand), guard_(mapper_.mapping()) {
  for (const std::string& spec : options.outputs) {
    if (spec.rfind("barrett:", 0) == 0) {
      BarrettLinkOptions o;
      o.device = spec.substr(8);
      o.baud = options.baud;
      auto link = std::make_unique<BarrettSerialLink>(o);
      links_.push_back(link.get());
      outputs_.push_back(std::move(link));
    } else if (spec.rfind("udp:", 0) == 0) {
      outputs_.push_back(std::make_unique<UdpJointStream>(spec.substr(4)));
    } else {
      throw InputError("--robot",
                       fmt::format("'{}' is neither barrett:DEVICE nor udp:HOST:PORT", spec));
    }
  }
}

void RobotSink::Consume(FrameResult* r) {
  const Estimate& e = r->estimate;
  const BarrettTarget mapped = e.hand ? mapper_.Map(e.pose, r->joints) : BarrettTarget{};
  r->robot = Drive(r->input->index, r->input->time_s, e.hand, e.confidence, e.pose, mapped);
}

RobotFrame RobotSink::Drive(long long frame, double time_s, bool hand, double confidence,
                            const HandPose& pose, const BarrettTarget& mapped) {
  RobotFrame f;
  f.frame = frame;
  f.time_s = time_s;
  f.hand = hand;
  f.confidence = confidence;
  f.pose = pose;
  if (hand) f.mapped = mapped;
  for (BarrettSerialLink* link : links_) {
    MotorCounts actual;
    if (link->TakeReconnected(&actual)) guard_.Reset(actual);
  }
  f.command = guard_.Step(f.time_s, hand, confidence, f.mapped.counts);
  f.wall_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  for (auto& output : outputs_) output->Publish(f);
  for (BarrettSerialLink* link : links_) {
    MotorCounts actual;
    if (!f.read_back && link->Positions(&actual)) f.read_back = actual;
  }
  return f;
}

std::vector<std::string> RobotSink::Summaries() const {
  std::vector<std::string> out;
  for (const auto& output : outputs_) out.push_back(output->Summary());
  return out;
}

bool RobotSink::ok() const {
  for (const auto& output : outputs_) {
    if (!output->ok()) return false;
  }
  return true;
}

}  // namespace handpose

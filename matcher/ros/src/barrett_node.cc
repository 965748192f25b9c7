// barrett_ros: the Barrett BH8 as a ROS node, as in Gil et al.'s system: it
// serves the hand over its serial line and publishes the joint state read back
// from it (FGET P).
//   subscribes  command          sensor_msgs/JointState: f1_inner, f2_inner,
//                                f3_inner, spread (radians; handpose_ros's
//                                ~barrett_command, or any), names matched, others kept
//   publishes   ~joint_states    sensor_msgs/JointState: the eight joints of
//                                barrett_bh8.urdf, radians, at ~rate
//   serves      ~move            handpose_ros/MoveHand (srv/MoveHand.srv): joint
//                                angles to go to, optionally waiting until there
//   parameters  ~device (required), ~baud (9600), ~rate (20 Hz), ~home (true)
// The link reconnects by itself after a drop (BarrettSerialLink); while it is
// down the joint state is not published.
#include <atomic>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <algorithm>

#include "barrett_names.h"
#include "handpose/core/error.h"
#include "handpose/core/log.h"
#include "handpose/robot/barrett_serial_link.h"
#include "node_main.h"
#include "ros_messages.h"

namespace handpose::ros_node {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr double kReachedDeg = 2.0;  // ~move's "there": every motor within this

// The motor counts of a command message; motors it does not name keep `previous`.
MotorCounts CountsOf(const JointState& m, const MotorCounts& previous) {
  MotorCounts counts = previous;
  for (size_t i = 0; i < m.name.size() && i < m.position.size(); ++i) {
    for (int motor = 0; motor < kBarrettMotors; ++motor) {
      if (m.name[i] != kBarrettCommandNames[motor] || !std::isfinite(m.position[i])) continue;
      const double deg = m.position[i] * kDegPerRad;
      counts[motor] = motor == kSpread ? CountsFromSpreadDeg(deg) : CountsFromInnerDeg(deg);
    }
  }
  return counts;
}

JointState JointStateOf(const MotorCounts& counts) {
  const BarrettJoints j = JointsFromCounts(counts);
  JointState m;
  m.header.stamp = ros::Time::now();
  const double values[] = {j.spread_deg,           j.fingers[0].inner_deg, j.fingers[0].outer_deg,
                           j.spread_deg,           j.fingers[1].inner_deg, j.fingers[1].outer_deg,
                           j.fingers[2].inner_deg, j.fingers[2].outer_deg};
  for (size_t k = 0; k < kBarrettJointNames.size(); ++k) {
    m.name.push_back(kBarrettJointNames[k]);
    m.position.push_back(values[k] / kDegPerRad);
  }
  return m;
}

// Degrees of every motor's read-back position from its target, the largest.
double WorstErrorDeg(const MotorCounts& actual, const MotorCounts& target) {
  double worst = 0;
  for (int motor = 0; motor < kBarrettMotors; ++motor) {
    const double per_deg =
        motor == kSpread ? BarrettSpec{}.spread_counts_per_deg : BarrettSpec{}.inner_counts_per_deg;
    worst = std::max(worst, std::abs(actual[motor] - target[motor]) / per_deg);
  }
  return worst;
}

// The node's state: the link, the newest target, the joint-state publisher.
class BarrettNode {
 public:
  BarrettNode(ros::NodeHandle* node, ros::NodeHandle* private_node, const BarrettLinkOptions& o)
      : link_(o), state_(private_node->advertise<JointState>("joint_states", 100)) {
    const boost::function<void(const JointStatePtr&)> on_command = [this](const JointStatePtr& m) {
      Send(CountsOf(*m, Commanded()));
    };
    command_ = node->subscribe<JointState>("command", 10, on_command);
    move_ = private_node->advertiseService("move", &BarrettNode::OnMove, this);
  }
  void PublishState() {
    MotorCounts actual;
    if (link_.connected() && link_.Positions(&actual)) state_.publish(JointStateOf(actual));
  }
  const BarrettSerialLink& link() const { return link_; }

 private:
  // The last target, or where the hand is before the first (so that motors a
  // command does not name stay put).
  MotorCounts Commanded() {
    if (!have_command_) link_.Positions(&commanded_);
    return commanded_;
  }
  void Send(const MotorCounts& counts) {
    commanded_ = counts;
    have_command_ = true;
    RobotFrame f;
    f.hand = true;
    f.command.counts = counts;
    link_.Publish(f);
  }
  bool OnMove(MoveHand::Request& request, MoveHand::Response& response);

  BarrettSerialLink link_;
  ros::Publisher state_;
  ros::Subscriber command_;
  ros::ServiceServer move_;
  MotorCounts commanded_{};
  bool have_command_ = false;
};

bool BarrettNode::OnMove(MoveHand::Request& request, MoveHand::Response& response) {
  const double angles[kBarrettMotors] = {request.f1_inner, request.f2_inner, request.f3_inner,
                                         request.spread};
  const BarrettSpec spec;
  const double inner_min = InnerDegFromCounts(0);
  const double inner_max = InnerDegFromCounts(spec.finger_max_counts);
  const double spread_max = SpreadDegFromCounts(spec.spread_max_counts);
  response.accepted = false;
  JointState target;
  for (int motor = 0; motor < kBarrettMotors; ++motor) {
    if (std::isnan(angles[motor])) continue;  // keep this motor's target
    const double deg = angles[motor] * kDegPerRad;
    const bool in_range = motor == kSpread ? deg >= -1e-6 && deg <= spread_max + 1e-6
                                           : deg >= inner_min - 1e-6 && deg <= inner_max + 1e-6;
    if (!in_range) {
      response.message = fmt::format("{} = {:.1f} deg is outside the hand's range",
                                     kBarrettCommandNames[motor], deg);
      return true;
    }
    target.name.push_back(kBarrettCommandNames[motor]);
    target.position.push_back(angles[motor]);
  }
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(request.timeout_s);
  while (request.wait && !link_.connected() && ros::WallTime::now() < until && !g_stop) {
    ros::WallDuration(0.02).sleep();  // (re)connecting: HI and GHOME take a few seconds
  }
  if (!link_.connected()) {
    response.message = "the serial line to the hand is down";
    return true;
  }
  const MotorCounts counts = CountsOf(target, Commanded());
  Send(counts);
  response.accepted = true;
  MotorCounts actual{};
  while (request.wait && ros::WallTime::now() < until && !g_stop) {
    if (link_.Positions(&actual) && WorstErrorDeg(actual, counts) <= kReachedDeg) break;
    PublishState();  // the joint state goes on while the service waits
    ros::WallDuration(0.02).sleep();
  }
  link_.Positions(&actual);
  response.reached = WorstErrorDeg(actual, counts) <= kReachedDeg;
  const JointState now = JointStateOf(actual);
  std::copy(now.position.begin(), now.position.end(), response.position.begin());
  response.message = response.reached ? "reached" : request.wait ? "not reached in time" : "sent";
  return true;
}

int Run() {
  ros::NodeHandle node, private_node("~");
  BarrettLinkOptions o;
  if (!private_node.getParam("device", o.device)) {
    throw InputError("~device", "the BH8's serial device is required");
  }
  private_node.getParam("baud", o.baud);
  private_node.getParam("home", o.home);
  double rate = 20;
  private_node.getParam("rate", rate);
  if (!(rate > 0 && rate <= 1000)) throw InputError("~rate", "must be in (0, 1000] Hz");
  o.read_back_s = 1.0 / rate;
  BarrettNode barrett(&node, &private_node, o);
  ros::Rate loop(rate);
  while (ros::ok() && !g_stop) {
    ros::spinOnce();
    barrett.PublishState();
    loop.sleep();
  }
  LogInfo("{}", barrett.link().Summary());
  return barrett.link().ok() ? kExitOk : kExitRobotUnreachable;
}

}  // namespace
}  // namespace handpose::ros_node

int main(int argc, char** argv) {
  return handpose::ros_node::RunNode(argc, argv, "barrett", "barrett_ros", handpose::ros_node::Run);
}

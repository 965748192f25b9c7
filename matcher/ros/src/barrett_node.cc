// barrett_ros: the Barrett BH8 as a ROS node, as in Gil et al.'s system: it
// serves the hand over its serial line and publishes the joint state read back
// from it (FGET P).
//   subscribes  command          sensor_msgs/JointState: f1_inner, f2_inner,
//                                f3_inner, spread (radians; handpose_ros's
//                                ~barrett_command, or any), names matched, others kept
//   publishes   ~joint_states    sensor_msgs/JointState: the eight joints of
//                                barrett_bh8.urdf, radians, at ~rate
//   parameters  ~device (required), ~baud (9600), ~rate (20 Hz), ~home (true)
// The link reconnects by itself after a drop (BarrettSerialLink); while it is
// down the joint state is not published.
#include <atomic>
#include <cmath>
#include <cstring>

#include "barrett_names.h"
#include "handpose/core/error.h"
#include "handpose/core/log.h"
#include "handpose/robot/barrett_serial_link.h"
#include "node_main.h"
#include "ros_messages.h"

namespace handpose::ros_node {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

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
  BarrettSerialLink link(o);
  MotorCounts commanded{};
  bool have_command = false;
  ros::Publisher state = private_node.advertise<JointState>("joint_states", 100);
  const boost::function<void(const JointStatePtr&)> on_command = [&](const JointStatePtr& m) {
    if (!have_command) link.Positions(&commanded);  // unnamed motors stay where they are
    commanded = CountsOf(*m, commanded);
    have_command = true;
    RobotFrame f;
    f.hand = true;
    f.command.counts = commanded;
    link.Publish(f);
  };
  ros::Subscriber command = node.subscribe<JointState>("command", 10, on_command);
  ros::Rate loop(rate);
  while (ros::ok() && !g_stop) {
    ros::spinOnce();
    MotorCounts actual;
    if (link.connected() && link.Positions(&actual)) state.publish(JointStateOf(actual));
    loop.sleep();
  }
  LogInfo("{}", link.Summary());
  return link.ok() ? kExitOk : kExitRobotUnreachable;
}

}  // namespace
}  // namespace handpose::ros_node

int main(int argc, char** argv) {
  return handpose::ros_node::RunNode(argc, argv, "barrett", "barrett_ros", handpose::ros_node::Run);
}

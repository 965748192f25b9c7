"""Records the handpose nodes' topics with rospy until the estimator's stream
ends (or a timeout), then writes them as JSON for check_ros_topics.py.

  python3 record_topics.py OUT.json EXPECTED_FRAMES TIMEOUT_S
"""
import json
import sys
import time

import rospy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float32, String
from tf2_msgs.msg import TFMessage

out_path, expected, timeout = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
record = {"estimate": [], "confidence": [], "hand_joints": [], "barrett_command": [],
          "barrett_joint_states": [], "tf_frames": set()}


def joint_state(topic):
    def store(m):
        record[topic].append({"t": time.time(), "name": list(m.name), "position": list(m.position)})
    return store


rospy.init_node("recorder", anonymous=True)
rospy.Subscriber("/handpose/estimate", String, lambda m: record["estimate"].append(m.data))
rospy.Subscriber("/handpose/confidence", Float32, lambda m: record["confidence"].append(m.data))
rospy.Subscriber("/handpose/hand_joints", JointState, joint_state("hand_joints"))
rospy.Subscriber("/handpose/barrett_command", JointState, joint_state("barrett_command"))
rospy.Subscriber("/barrett/joint_states", JointState, joint_state("barrett_joint_states"))
rospy.Subscriber("/tf", TFMessage,
                 lambda m: record["tf_frames"].update(t.child_frame_id for t in m.transforms))
start = time.time()
while not rospy.is_shutdown() and time.time() - start < timeout:
    if len(record["estimate"]) >= expected:
        time.sleep(0.5)  # the read-back after the last command
        break
    time.sleep(0.05)
record["tf_frames"] = sorted(record["tf_frames"])
with open(out_path, "w") as f:
    json.dump(record, f)
print(f"recorded {len(record['estimate'])} estimates, "
      f"{len(record['barrett_joint_states'])} BH8 joint states")

"""Drives barrett_ros's ~move service (handpose_ros/MoveHand) with rospy: the
fingers closed to 80 degrees and back to 10, each waited for and read back;
an angle beyond the hand's range refused, naming the joint.

  python3 call_move.py
"""
import math
import sys

import rospy
from handpose_ros.srv import MoveHand

NAN = float("nan")


def fail(message):
    print(f"call_move: {message}")
    sys.exit(1)


rospy.init_node("move_client", anonymous=True)
rospy.wait_for_service("/barrett/move", timeout=20)
move = rospy.ServiceProxy("/barrett/move", MoveHand)
for deg in (80, 10):
    a = math.radians(deg)
    r = move(f1_inner=a, f2_inner=a, f3_inner=a, spread=NAN, wait=True, timeout_s=15)
    inner = [math.degrees(r.position[i]) for i in (1, 4, 6)]
    print(f"move to {deg} deg: accepted {r.accepted}, {r.message}, inner joints read back "
          + " ".join(f"{x:.1f}" for x in inner))
    if not r.accepted or not r.reached or max(abs(x - deg) for x in inner) > 2.5:
        fail(f"the hand did not go to {deg} deg")
r = move(f1_inner=math.radians(200), f2_inner=NAN, f3_inner=NAN, spread=NAN, wait=False, timeout_s=0)
if r.accepted or "f1_inner" not in r.message:
    fail(f"200 deg was not refused by name: {r.accepted} {r.message}")
print(f"200 deg refused: {r.message}")
print("call_move: ok")

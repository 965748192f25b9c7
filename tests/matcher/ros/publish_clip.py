"""Publishes a two-camera clip as sensor_msgs/Image on /handpose/cam0/image and
/handpose/cam1/image (bgr8, equal stamps: the stream time), once the node
subscribes; frames read with the handpose module's FrameSource.

  python3 publish_clip.py CAM0 CAM1
"""
import sys
import time

import rospy
from sensor_msgs.msg import Image

import handpose

rospy.init_node("clip_publisher", anonymous=True)
publishers = [rospy.Publisher(f"/handpose/cam{c}/image", Image, queue_size=200) for c in (0, 1)]
deadline = time.time() + 20
while any(p.get_num_connections() == 0 for p in publishers) and time.time() < deadline:
    time.sleep(0.05)
pairs = zip(handpose.FrameSource(sys.argv[1]), handpose.FrameSource(sys.argv[2]))
count = 0
for (frame0, t), (frame1, _) in pairs:
    stamp = rospy.Time.from_sec(t)
    for publisher, frame in zip(publishers, (frame0, frame1)):
        m = Image(height=frame.shape[0], width=frame.shape[1], encoding="bgr8",
                  step=frame.shape[1] * 3, data=frame.tobytes())
        m.header.stamp = stamp
        publisher.publish(m)
    count += 1
    time.sleep(1 / 60)
time.sleep(1)
print(f"published {count} frame pairs")

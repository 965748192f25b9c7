"""Checks what record_topics.py recorded against handmatch run's JSON lines of
the same clip: the same estimate every frame pair (but the latency and wall
clock), the 21 angles in radians on hand_joints, the guarded command on
barrett_command, the 25 joints on /tf, and the BH8's read-back joint state at
the node's rate, following the command.

  python3 check_ros_topics.py RECORD.json RUN.jsonl [--no-robot]
(--no-robot: no Barrett node ran; its joint state is not checked)
"""
import json
import math
import sys

record = json.load(open(sys.argv[1]))
expected = [json.loads(line) for line in open(sys.argv[2])]


def fail(message):
    print(f"check_ros_topics: {message}")
    sys.exit(1)


def comparable(line):
    line.pop("latency_us", None)
    if "robot" in line:
        line["robot"].pop("wall", None)
    return line


got = [comparable(json.loads(s)) for s in record["estimate"]]
want = [comparable(e) for e in expected]
if len(got) != len(want):
    fail(f"{len(got)} estimates on /handpose/estimate, handmatch run wrote {len(want)}")
for g, w in zip(got, want):
    if g != w:
        fail(f"frame {w['frame']}: the node's estimate differs from run's:\n{g}\n{w}")
with_hand = [w for w in want if w["hand"]]
if len(with_hand) < len(want) // 2:
    fail(f"a hand in only {len(with_hand)} of {len(want)} frames")
if len(record["hand_joints"]) != len(with_hand):
    fail(f"{len(record['hand_joints'])} hand_joints messages for {len(with_hand)} frames with a hand")
for m, w in zip(record["hand_joints"], with_hand):
    for name, rad in zip(m["name"], m["position"]):
        if abs(math.degrees(rad) - w["angles"][name]) > 0.006:
            fail(f"frame {w['frame']}: hand_joints {name} {math.degrees(rad)} deg, run {w['angles'][name]}")
if len(record["barrett_command"]) != len(want):
    fail(f"{len(record['barrett_command'])} barrett_command messages for {len(want)} frames")
joints = {n for w in with_hand for n in w["joints"]}
if not {f"hand/{n}" for n in joints} <= set(record["tf_frames"]):
    fail(f"/tf lacks joints: {sorted(joints)[:3]}... vs {record['tf_frames'][:3]}...")

if "--no-robot" in sys.argv:
    print(f"{len(got)} estimates identical to handmatch run's ({len(with_hand)} with a hand)")
    print("check_ros_topics: ok")
    sys.exit(0)
states = record["barrett_joint_states"]
if len(states) < 2:
    fail("no joint state from the Barrett node")
rate = (len(states) - 1) / (states[-1]["t"] - states[0]["t"])
f1 = [math.degrees(s["position"][s["name"].index("f1_inner")]) for s in states]
commanded = [math.degrees(c["position"][0]) for c in record["barrett_command"]]
print(f"{len(got)} estimates identical to handmatch run's ({len(with_hand)} with a hand); "
      f"BH8 joint state at {rate:.1f} Hz, f1_inner read back {min(f1):.1f} to {max(f1):.1f} deg "
      f"(commanded {min(commanded):.1f} to {max(commanded):.1f}), last {f1[-1]:.1f} vs {commanded[-1]:.1f}")
if rate < 10:
    fail(f"the Barrett node's joint state came at {rate:.1f} Hz, not 20")
if max(commanded) - min(commanded) > 20 and max(f1) - min(f1) < 0.5 * (max(commanded) - min(commanded)):
    fail("the hand's read-back position did not follow the command")
if abs(f1[-1] - commanded[-1]) > 10:
    fail(f"the hand ended at {f1[-1]:.1f} deg, commanded {commanded[-1]:.1f}")
print("check_ros_topics: ok")

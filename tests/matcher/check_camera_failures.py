#!/usr/bin/env python3
"""Checks what the robot was sent while a camera failed (handdb clip --script
cap0,glare1,...): every such frame is "no hand", the safety guard is not
tracking, and no motor closes beyond where it was at the last tracked frame.
With --open, the fingers also open once the watchdog fires.

usage: check_camera_failures.py GROUND_TRUTH.jsonl ESTIMATE.jsonl [--open]
"""
import json
import sys


def main():
    truth_path, estimate_path = sys.argv[1], sys.argv[2]
    expect_open = "--open" in sys.argv[3:]
    failures = {}
    with open(truth_path) as f:
        for line in f:
            j = json.loads(line)
            if "camera_failure" in j:
                failures[j["frame"]] = j["camera_failure"]
    if not failures:
        sys.exit("check_camera_failures: the clip has no camera failures")
    last_tracked = None
    checked = opened = 0
    with open(estimate_path) as f:
        for line in f:
            j = json.loads(line)
            robot = j.get("robot")
            if robot is None:
                sys.exit(f"frame {j['frame']}: no robot command in the output")
            kind = failures.get(j["frame"])
            if kind is None:
                if robot["state"] == "tracking":
                    last_tracked = robot["counts"]
                continue
            checked += 1
            if j["hand"]:
                sys.exit(f"frame {j['frame']} ({kind}): taken as a hand")
            if robot["state"] == "tracking":
                sys.exit(f"frame {j['frame']} ({kind}): the robot is tracking")
            if last_tracked is None:
                continue
            for motor in range(3):
                if robot["counts"][motor] > last_tracked[motor]:
                    sys.exit(f"frame {j['frame']} ({kind}): motor {motor + 1} closes from "
                             f"{last_tracked[motor]} to {robot['counts'][motor]}")
            if robot["state"] == "watchdog" and all(c == 0 for c in robot["counts"][:3]):
                opened += 1
    if checked != len(failures):
        sys.exit(f"check_camera_failures: {checked} of {len(failures)} failure frames in the output")
    if expect_open and opened == 0:
        sys.exit("check_camera_failures: the fingers never opened under the watchdog")
    print(f"check_camera_failures: {checked} frames of failed cameras, the robot never closed"
          + (f", opened on {opened}" if expect_open else ""))


main()

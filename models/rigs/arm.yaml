# A rig that sees the whole forearm and the upper arm's start, for the arm pose
# (paper section 3.4; handdb clip --arm, handmatch run --arm). In the hand frame
# of the upright rest pose (metres): origin at the wrist, +Y towards the
# fingers, +X towards the thumb (right hand), +Z out of the palm. Both cameras
# stand 1 m from a point 8 cm below the wrist; fy = 400 px at 240 rows shows
# 0.6 m of height there (a 33-degree vertical field of view): the fingertips at
# the top, the elbow (25 cm below the wrist) well inside, the upper arm leaving
# at the bottom. The hand is about a third of the image height.
format: handpose-rig
version: 2
cameras:
  - name: palm        # camera 0: faces the palm
    width: 320
    height: 240
    fx: 400
    fy: 400
    cx: 159.5
    cy: 119.5
    position: [0.0, -0.08, 1.0]
    look_at: [0.0, -0.08, 0.0]
    up: [0.0, 1.0, 0.0]
  - name: side        # camera 1: 90 degrees round, on the little-finger side
    width: 320
    height: 240
    fx: 400
    fy: 400
    cx: 159.5
    cy: 119.5
    position: [-1.0, -0.08, 0.0]
    look_at: [0.0, -0.08, 0.0]
    up: [0.0, 1.0, 0.0]

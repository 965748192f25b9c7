# The default two-camera rig, in the hand frame (metres): origin at the wrist,
# +Y towards the fingers, +X towards the thumb (right hand), +Z out of the palm.
# Both cameras stand about 1 m from the hand and look at a point 5 cm above the
# wrist, with +Y up, so that the hand is upright and the forearm (25 cm long)
# leaves the image at the bottom border, as in the paper's database images.
# fy = 600 px at 240 rows shows 0.4 m of height at 1 m: the hand (about 19 cm)
# fills about half of the image height.
format: handpose-rig
version: 1
cameras:
  - name: palm        # camera 0: faces the palm
    width: 320
    height: 240
    fx: 600
    fy: 600
    cx: 159.5
    cy: 119.5
    position: [0.0, 0.05, 1.0]
    look_at: [0.0, 0.05, 0.0]
    up: [0.0, 1.0, 0.0]
  - name: side        # camera 1: 90 degrees round, on the little-finger side
    width: 320
    height: 240
    fx: 600
    fy: 600
    cx: 159.5
    cy: 119.5
    position: [-1.0, 0.05, 0.0]
    look_at: [0.0, 0.05, 0.0]
    up: [0.0, 1.0, 0.0]

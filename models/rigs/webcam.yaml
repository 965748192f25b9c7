# A webcam-like rig: 65 degrees across at 320x240, each camera 0.42 m from the
# wrist, so that the hand fills the image as in the default rig (docs/rig.md: a
# database built through the default rig serves it). A real webcam's lens adds
# distortion: calibrate (handmatch calibrate) and run with --cameras.
format: handpose-rig
version: 2
cameras:
  - name: palm        # camera 0: faces the palm
    width: 320
    height: 240
    fx: 250
    fy: 250
    cx: 159.5
    cy: 119.5
    position: [0.0, 0.05, 0.42]
    look_at: [0.0, 0.05, 0.0]
    up: [0.0, 1.0, 0.0]
  - name: side        # camera 1: 90 degrees round, on the little-finger side
    width: 320
    height: 240
    fx: 250
    fy: 250
    cx: 159.5
    cy: 119.5
    position: [-0.42, 0.05, 0.0]
    look_at: [0.0, 0.05, 0.0]
    up: [0.0, 1.0, 0.0]

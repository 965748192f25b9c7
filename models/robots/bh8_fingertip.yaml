# Human hand -> Barrett BH8, fingertip mapping (Gil et al. 2014, section 4.1):
# each robot finger follows one human fingertip relative to its finger's base,
# scaled to the robot finger's reach, solved with eq. 18 and the motor coupling.
# docs/robot.md describes every key.
format: handpose-robot-mapping
version: 1
robot: barrett-bh8
mode: fingertip
fingers:
  F1: {human: index, scale: 1.0, counts: [0, 17500]}
  F2: {human: middle, scale: 1.0, counts: [0, 17500]}
  F3: {human: thumb, scale: 1.0, counts: [0, 17500]}
spread:
  source: human_spread   # human_spread | fingertips | fixed
  scale: 3.0             # robot spread degrees per degree of index-middle spread
  counts: [0, 3150]
safety:
  max_finger_speed: 17500   # counts per second
  max_spread_speed: 3150
  watchdog_timeout_s: 0.5
  min_confidence: 0.05
  on_lost: hold             # hold | open

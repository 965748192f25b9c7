# Human hand -> Barrett BH8, direct joint mapping: each robot finger closes by the
# fraction of its human finger's flexion range (MCP + PIP; thumb CM + MCP + IP).
format: handpose-robot-mapping
version: 1
robot: barrett-bh8
mode: direct
fingers:
  F1: {human: index, scale: 1.2, counts: [0, 17500]}
  F2: {human: middle, scale: 1.2, counts: [0, 17500]}
  F3: {human: thumb, scale: 1.5, counts: [0, 17500]}
spread:
  source: human_spread
  scale: 3.0
  counts: [0, 3150]
safety:
  watchdog_timeout_s: 0.5
  on_lost: hold

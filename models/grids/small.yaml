# A small database for tests and the README's demo: 3,440 poses over the same
# space as paper.yaml, coarsely.
# coarse (1,440 = 5 x 3 x 3 x 2 x 16): 5 forearm rotations, 3 wrist flexions, 3
#   thumb stages, 2 spread stages, each finger straight or bent (2^4 = 16).
# natural (2,000): a sample of the natural-pose prior (see natural.yaml).
format: handpose-grid
version: 1
patterns:
  - name: coarse
    axes:
      - {forearm_rotation: [-90, -45, 0, 45, 90]}
      - {wrist_flexion: [-40, 0, 40]}
      - thumb_cm_flexion: [-10, 15, 40]
        thumb_cm_abduction: [5, 22, 40]
        thumb_opposition: [0, 17, 35]
        thumb_mcp_flexion: [0, 25, 50]
        thumb_ip_flexion: [0, 30, 60]
      - {index_spread: [0, 15], middle_spread: [0, 5], ring_spread: [0, 12], little_spread: [0, 20]}
      - {index_mcp_flexion: [0, 80], index_pip_flexion: [0, 95]}
      - {middle_mcp_flexion: [0, 80], middle_pip_flexion: [0, 95]}
      - {ring_mcp_flexion: [0, 80], ring_pip_flexion: [0, 95]}
      - {little_mcp_flexion: [0, 80], little_pip_flexion: [0, 95]}
  - name: natural
    sample: natural
    count: 2000
    seed: 1

# The paper's database composition (Hoshino et al., section 2.1), 771,456 poses
# (the paper had 772,576). DOF names and ranges: docs/hand-model.md. Each axis is
# a set of DOFs that move together through the same stages; a pattern is the
# product of its axes (the last varies fastest); unlisted DOFs stay at 0.
#
# basic (376,320 = 256 x 5 x 6 x 7 x 7): each of the index, middle, ring and little
#   fingers bends and extends in 4 stages (MCP and PIP together; 4^4 = 256
#   combinations), the fingers spread in 5 stages, the thumb moves in 6 stages,
#   the wrist flexes in 7 stages (in one plane, as the paper's wrist motion) for
#   each of 7 forearm rotations.
# additional (395,136 = 3 x 7 x 6 x 16 x 7 x 7 x 4): the palm or the back facing a
#   camera (forearm rotation -90: back to camera 1, 0: palm to camera 0, 90: palm
#   to camera 1), the same 7 wrist and 6 thumb stages, the four fingers spreading
#   independently (each closed or spread: 2^4 = 16), with finer bending: index and
#   middle in 7 stages each, ring and little together in 4.
# total: 376,320 + 395,136 = 771,456.
format: handpose-grid
version: 1
patterns:
  - name: basic
    axes:
      - {forearm_rotation: [-90, -60, -30, 0, 30, 60, 90]}
      - {wrist_flexion: [-60, -40, -20, 0, 20, 40, 60]}
      - thumb_cm_flexion: [-10, 0, 10, 20, 30, 40]
        thumb_cm_abduction: [5, 12, 19, 26, 33, 40]
        thumb_opposition: [0, 7, 14, 21, 28, 35]
        thumb_mcp_flexion: [0, 10, 20, 30, 40, 50]
        thumb_ip_flexion: [0, 12, 24, 36, 48, 60]
      - index_spread: [-5, 0, 5, 10, 15]
        middle_spread: [-2, 0, 2, 4, 6]
        ring_spread: [-5, 0, 5, 10, 15]
        little_spread: [-5, 0, 7, 14, 21]
      - {index_mcp_flexion: [0, 30, 60, 90], index_pip_flexion: [0, 35, 70, 105]}
      - {middle_mcp_flexion: [0, 30, 60, 90], middle_pip_flexion: [0, 35, 70, 105]}
      - {ring_mcp_flexion: [0, 30, 60, 90], ring_pip_flexion: [0, 35, 70, 105]}
      - {little_mcp_flexion: [0, 30, 60, 90], little_pip_flexion: [0, 35, 70, 105]}
  - name: additional
    axes:
      - {forearm_rotation: [-90, 0, 90]}
      - {wrist_flexion: [-60, -40, -20, 0, 20, 40, 60]}
      - thumb_cm_flexion: [-10, 0, 10, 20, 30, 40]
        thumb_cm_abduction: [5, 12, 19, 26, 33, 40]
        thumb_opposition: [0, 7, 14, 21, 28, 35]
        thumb_mcp_flexion: [0, 10, 20, 30, 40, 50]
        thumb_ip_flexion: [0, 12, 24, 36, 48, 60]
      - {index_spread: [0, 15]}
      - {middle_spread: [0, 6]}
      - {ring_spread: [0, 12]}
      - {little_spread: [0, 22]}
      - index_mcp_flexion: [0, 15, 30, 45, 60, 75, 90]
        index_pip_flexion: [0, 18, 36, 54, 72, 90, 108]
      - middle_mcp_flexion: [0, 15, 30, 45, 60, 75, 90]
        middle_pip_flexion: [0, 18, 36, 54, 72, 90, 108]
      - ring_mcp_flexion: [0, 30, 60, 90]
        ring_pip_flexion: [0, 35, 70, 105]
        little_mcp_flexion: [0, 30, 60, 90]
        little_pip_flexion: [0, 35, 70, 105]

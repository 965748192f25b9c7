# 771,456 poses, half from the natural-pose prior (natural.yaml's, without its
# MCP-PIP decoupling) and half with every joint independent and uniform over
# its range: for poses far from natural motion (the evaluation's uniform stress
# set), at some cost on natural motion.
format: handpose-grid
version: 1
patterns:
  - name: natural
    sample: natural
    count: 385728
    seed: 20261213
  - name: uniform
    sample: uniform
    count: 385728
    seed: 77

# 771,456 poses (as many as paper.yaml, so the two can be compared at the same
# size) drawn from the natural-pose prior: fingers that move together as real
# hands do. The prior (builder/include/handpose/builder/natural_pose_prior.h):
#  - one hand closure, uniform; per-finger deviations correlated along the hand
#    (index-middle 0.6, middle-ring 0.7, ring-little 0.8), and in 30% of poses one
#    finger on its own (pointing, a raised little finger);
#  - MCP and PIP follow each finger's closure, moved apart by `decoupling`
#    (the sd of a normal share of the closure, half common to the hand and half
#    each finger's own: hooked fingers, MCP straight and PIP bent, and flat ones,
#    the reverse; 0 keeps them together); the DIP follows the PIP;
#  - spread shrinks as the hand closes; the palm arches with ring and little;
#  - the thumb on its usual path from extended to opposed, following the index
#    in 40% of poses (pinching); its abduction off the path by a normal 100 x
#    `decoupling` degrees;
#  - wrist flexion and deviation normal about neutral (sd 25 and 10 degrees),
#    forearm rotation uniform over its range.
# Entry i depends only on (seed, i) and the decoupling.
format: handpose-grid
version: 1
patterns:
  - name: natural
    sample: natural
    count: 771456
    seed: 20261213
    # Set on the tuning seed's out-of-prior test set (docs/matcher.md, "How the
    # database's prior was set").
    decoupling: 0.15

"""The Python module against the tools, on the same files.

  python3 handpose_module_test.py HANDDB HANDMATCH GRID CLIP_DIR

1. handpose.Database: its NumPy arrays are read-only views of the mapping with
   the database's values (handdb inspect's entry count, a rendered entry's cells).
2. handpose.features of a mask rendered by handdb render equals the stored cells.
3. handpose.Estimator on the clip's frames (read with handpose.FrameSource, the
   background from the first 10) gives what handmatch run writes for the same
   clip: the same frames with a hand, angles, joints, confidence, and Barrett
   targets; detect_placement says what run's automatic placement says.
4. Bad input raises handpose.InputError naming the argument.
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

import handpose

handdb, handmatch, grid, clip = sys.argv[1:5]
work = tempfile.mkdtemp()


def fail(message):
    print(f"handpose_module_test: {message}")
    sys.exit(1)


def run(*args, **kwargs):
    return subprocess.run(args, check=True, capture_output=True, text=True, **kwargs)


db_path = os.path.join(work, "small.h5")
run(handdb, "build", "--grid", grid, "--out", db_path, "--quiet")

# 1. The database's arrays.
db = handpose.Database(db_path)
if not db.mapped:
    fail("the database is not memory-mapped")
if db.angles.shape != (len(db), 21) or db.cells(1).shape != (len(db), 64):
    fail(f"array shapes {db.angles.shape} {db.cells(1).shape}")
if db.angles.flags.writeable or db.angles.flags.owndata:
    fail("the angles are a writeable or owned copy, not a view of the mapping")
inspect = run(handdb, "inspect", db_path).stdout
if f"entries      {len(db)}\n" not in inspect:
    fail(f"{len(db)} entries, handdb inspect says otherwise: {inspect}")

# 2. A rendered entry's features are its stored cells.
entry = 0
pose = ",".join(f"{n}={v:g}" for n, v in zip(handpose.DOF_NAMES, db.angles[entry]))
for cam in (0, 1):
    run(handdb, "render", "--camera", str(cam), "--pose", pose,
        "--out", os.path.join(work, f"mask_{cam:04d}.png"))
masks = [frame[:, :, 0] for frame, _ in handpose.FrameSource(os.path.join(work, "mask_%04d.png"))]
for cam in (0, 1):
    f = handpose.features(masks[cam])
    cells = np.round(255 * f["cells"]).astype(np.uint8)
    if f["status"] != "ok" or np.abs(cells.astype(int) - db.cells(cam)[entry]).max() > 1:
        fail(f"camera {cam}: features of the rendered entry differ from the stored cells")
    if np.abs(f["proportions"] - db.proportions(cam)[entry]).max() > 1e-6:
        fail(f"camera {cam}: proportions differ from the stored ones")

# 3. The estimator against handmatch run on the same clip.
cams = [os.path.join(clip, "cam0.avi"), os.path.join(clip, "cam1.avi")]
out = os.path.join(work, "run.jsonl")
log = run(handmatch, "run", "--db", db_path, "--cam0", cams[0], "--cam1", cams[1],
          "--out", out, "--robot", "udp:127.0.0.1:9").stderr
expected = [json.loads(line) for line in open(out)]
streams = [handpose.FrameSource(c, max_size=db.header["image_size"]) for c in cams]
pairs = [(f0, f1, t0) for (f0, t0), (f1, _) in zip(*streams)]
background = (np.stack([p[0] for p in pairs[:10]]), np.stack([p[1] for p in pairs[:10]]))
frames = pairs[10:]
placement = handpose.detect_placement(db, [(p[0], p[1]) for p in frames[:20]], background)
if placement["description"] not in log:
    fail(f"placement '{placement['description']}' is not run's: {log}")
estimator = handpose.Estimator(db, background, mirror=placement["mirror"])
got = [estimator.estimate(f0, f1, t) for f0, f1, t in frames]
if len(got) != len(expected):
    fail(f"{len(got)} estimates, handmatch run wrote {len(expected)}")
with_hand = 0
for g, e in zip(got, expected):
    if g["hand"] != e["hand"]:
        fail(f"frame {e['frame']}: hand {g['hand']}, run says {e['hand']} ({g['note']})")
    if abs(g["time"] - e["time"]) > 1e-6:
        fail(f"frame {e['frame']}: time {g['time']} vs {e['time']}")
    if g["robot"]["counts"] != e["robot"]["counts"] or g["robot"]["state"] != e["robot"]["state"]:
        fail(f"frame {e['frame']}: robot {g['robot']} vs {e['robot']}")
    if not e["hand"]:
        continue
    with_hand += 1
    angles = np.array([e["angles"][n] for n in handpose.DOF_NAMES])
    joints = np.array([e["joints"][n] for n in handpose.JOINT_NAMES])
    if np.abs(g["angles"] - angles).max() > 0.006 or np.abs(g["joints"] - joints).max() > 6e-6:
        fail(f"frame {e['frame']}: angles or joints differ from run's")
    if abs(g["confidence"] - e["confidence"]) > 6e-4 or g["robot"]["mapped"] != e["robot"]["mapped"]:
        fail(f"frame {e['frame']}: confidence or mapped targets differ from run's")
if with_hand < len(expected) // 2:
    fail(f"a hand in only {with_hand} of {len(expected)} frames")
m0, m1 = estimator.last_masks()
if m0.shape != frames[0][0].shape[:2] or m0.max() == 0:
    fail("no hand mask for the last frame")

truth = handpose.read_ground_truth(os.path.join(clip, "ground_truth.jsonl"))
finger = [i for i, n in enumerate(handpose.DOF_NAMES) if not n.startswith(("wrist", "forearm"))]
errors = [np.abs(g["angles"] - truth[e["frame"]])[finger].mean()
          for g, e in zip(got, expected) if g["hand"] and e["frame"] in truth]
print(f"{with_hand} of {len(got)} frames with a hand, identical to handmatch run; "
      f"finger MAE {np.mean(errors):.2f} deg against the clip's truth")

# 4. Bad input.
for call, name in [(lambda: estimator.estimate(frames[0][0][:10], frames[0][1], 0.0), "frame0"),
                   (lambda: estimator.estimate(frames[0][0], frames[0][1][:, :, 0], 0.0), "frame1"),
                   (lambda: handpose.Database(os.path.join(work, "none.h5")), "none.h5"),
                   (lambda: db.cells(2), "camera")]:
    try:
        call()
        fail(f"no error for a bad {name}")
    except handpose.InputError as error:
        if name not in str(error):
            fail(f"the error does not name {name}: {error}")
print("handpose_module_test: ok")

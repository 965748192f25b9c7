"""The operator's viewer as a user runs it: handmatch run --record and --show.

  python3 handmatch_viewer_test.py HANDDB HANDMATCH GRID SCREENSHOT.png

1. --record writes the picture of every frame pair: as many frames as pairs
   estimated, 1280x744, the masks' green outlines on the camera panels and the
   estimated hand below them; a video type it cannot write, or a folder that
   does not exist, is one line and exit code 2 before anything runs.
2. SIGUSR1 takes the background afresh from the next 10 frame pairs: the log
   says so and those pairs are not estimated.
3. --show under a virtual display (Xvfb): the window shows exactly the
   recorded picture (a screenshot, saved to SCREENSHOT.png to look at, matches
   one of the recorded frames), b takes the background afresh and q ends the
   run early with its summary and exit code 0. Without Xvfb, xwd and xdotool
   (scripts/install-deps.sh installs them) this part says so and is skipped.
"""
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np

import handpose

handdb, handmatch, grid, screenshot_png = sys.argv[1:5]
work = tempfile.mkdtemp()
VIEW = (744, 1280, 3)


def fail(message):
    print(f"handmatch_viewer_test: {message}")
    sys.exit(1)


def run(*args, **kwargs):
    return subprocess.run(args, check=True, capture_output=True, text=True, **kwargs)


def frames_of(video):
    return [np.asarray(frame) for frame, _ in handpose.FrameSource(video)]


def near(picture, bgr, tolerance=60):
    return np.all(np.abs(picture.astype(int) - np.array(bgr)) <= tolerance, axis=-1)


def write_png(path, bgr):
    h, w, _ = bgr.shape
    raw = b"".join(b"\x00" + bgr[y, :, ::-1].tobytes() for y in range(h))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def read_xwd(path):
    """The root window of an xwd dump as BGR (ZPixmap, 24 or 32 bits, LSB first)."""
    data = open(path, "rb").read()
    h = struct.unpack(">25I", data[:100])
    header_size, width, height, bits, line, colours = h[0], h[4], h[5], h[11], h[12], h[19]
    start = header_size + 12 * colours
    rows = np.frombuffer(data[start:start + line * height], np.uint8).reshape(height, line)
    return rows[:, :width * (bits // 8)].reshape(height, width, bits // 8)[:, :, :3]


db = os.path.join(work, "db.h5")
clip = os.path.join(work, "clip")
run(handdb, "build", "--grid", grid, "--out", db, "--quiet")
run(handdb, "clip", "--out", clip, "--frames", "90", "--background-frames", "10", "--seed", "3")
base = [handmatch, "run", "--db", db, "--cam0", os.path.join(clip, "cam0.avi"),
        "--cam1", os.path.join(clip, "cam1.avi")]

# 1. --record.
video = os.path.join(work, "view.avi")
run(*base, "--out", os.path.join(work, "out.jsonl"), "--record", video)
frames = frames_of(video)
if len(frames) != 90 or frames[0].shape != VIEW:
    fail(f"{len(frames)} recorded frames of {frames[0].shape}, expected 90 of {VIEW}")
for i, frame in enumerate(frames):
    for cam in (0, 1):
        panel = frame[24:24 + 360, 480 * cam:480 * (cam + 1)]
        estimate = frame[24 + 360 + 24:, 480 * cam:480 * (cam + 1)]
        if near(panel, (0, 255, 0)).sum() < 500:
            fail(f"frame {i} camera {cam}: no outline of the mask")
        if near(estimate, (90, 110, 140), 25).sum() < 5000:
            fail(f"frame {i} camera {cam}: no estimated hand")
for bad, message in (("view.txt", "writes .avi (MJPEG) or .mp4"),
                     ("none/view.avi", "cannot write the video")):
    r = subprocess.run(base + ["--record", os.path.join(work, bad)], capture_output=True, text=True)
    if r.returncode != 2 or message not in r.stderr or r.stderr.count("\n") != 1:
        fail(f"--record {bad}: exit {r.returncode}, {r.stderr!r}")

# 2. SIGUSR1 while a paced run goes on.
out = os.path.join(work, "usr1.jsonl")
p = subprocess.Popen(base + ["--realtime", "--out", out], stderr=subprocess.PIPE, text=True)
time.sleep(2.0)
p.send_signal(signal.SIGUSR1)
_, err = p.communicate(timeout=60)
if p.returncode != 0 or "background taken afresh from 10 frame pairs" not in err:
    fail(f"SIGUSR1: exit {p.returncode}, {err}")
lines = open(out).read().count("\n")
if lines != 80:
    fail(f"{lines} lines after SIGUSR1, expected 80 (10 pairs taken as the background)")

# 3. --show under Xvfb.
tools = ("Xvfb", "xwd", "xdotool", "xwininfo")
if not all(shutil.which(t) for t in tools):
    print(f"handmatch_viewer_test: --show not tested: needs {', '.join(tools)}")
    sys.exit(0)
read_fd, write_fd = os.pipe()
xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1400x900x24",
                         "-nolisten", "tcp"], pass_fds=(write_fd,), stderr=subprocess.DEVNULL)
os.close(write_fd)
try:
    display = ":" + os.read(read_fd, 16).decode().strip()
    env = dict(os.environ, DISPLAY=display)
    shown = os.path.join(work, "shown.avi")
    out = os.path.join(work, "show.jsonl")
    p = subprocess.Popen(base + ["--realtime", "--show", "--record", shown, "--out", out],
                         stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.time() + 30
    while subprocess.run(["xwininfo", "-name", "handmatch"], env=env,
                         capture_output=True).returncode != 0:
        if time.time() > deadline or p.poll() is not None:
            fail("no window named handmatch appeared")
        time.sleep(0.2)
    time.sleep(0.5)
    geometry = run("xwininfo", "-name", "handmatch", env=env).stdout
    dump = os.path.join(work, "root.xwd")
    with open(dump, "wb") as f:
        subprocess.run(["xwd", "-root", "-silent"], env=env, stdout=f, check=True)
    # Soon enough that q comes before the paced run's 3 seconds are over on a
    # loaded machine (ctest -j2), late enough apart to be two frames' keys.
    for key in ("b", "q"):
        time.sleep(0.3)
        subprocess.run(["xdotool", "search", "--name", "^handmatch$", "key", key], env=env,
                       capture_output=True, check=True)
    _, err = p.communicate(timeout=60)
    if p.returncode != 0 or "background taken afresh" not in err or "(stopped" not in err:
        fail(f"--show: exit {p.returncode}, b or q not taken: {err}")
    lines = open(out).read().count("\n")
    if not 10 <= lines < 80:
        fail(f"--show: {lines} lines, expected a run cut short by q")
    root = read_xwd(dump)
    write_png(screenshot_png, root)
    field = {k.strip(): v.strip() for k, v in
             (line.split(":", 1) for line in geometry.splitlines() if ":" in line)}
    x, y = int(field["Absolute upper-left X"]), int(field["Absolute upper-left Y"])
    size = (int(field["Height"]), int(field["Width"]))
    if size != VIEW[:2]:
        fail(f"the window is {size}, the picture {VIEW[:2]}")
    # The window shows the picture the recording holds (MJPEG: a few levels off).
    crop = root[y:y + VIEW[0], x:x + VIEW[1]].astype(int)
    best = min(np.abs(crop - f.astype(int)).mean() for f in frames_of(shown))
    if best > 6:
        fail(f"the window ({screenshot_png}) differs from every recorded picture "
             f"by {best:.1f} levels or more")
    print(f"handmatch_viewer_test: the window shows a recorded picture (mean difference "
          f"{best:.1f} levels); screenshot {screenshot_png}")
finally:
    xvfb.terminate()
    xvfb.wait(timeout=10)

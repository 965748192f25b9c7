#!/usr/bin/env bash
# The ROS nodes as a user runs them: a real roscore on loopback (a free port,
# its own ROS_HOME), handrobot-sim on a pseudo-terminal, and
# `roslaunch handpose_ros handpose.launch` with both nodes on a rendered
# grasping clip; a rospy recorder takes every topic, and check_ros_topics.py
# compares them with handmatch run's JSON lines of the same clip. Then the
# estimator node alone on sensor_msgs/Image topics that a rospy publisher fills
# with the same clip, against the same lines. Last, barrett_ros's ~move service
# from a rospy client. Everything
# is stopped at the end. Exits 77 (skipped) without ROS.
set -euo pipefail
handdb=$1
handmatch=$2
sim=$3
grid=$4
ros_package_path=$5
python_module_dir=$6
here=$(cd "$(dirname "$0")" && pwd)
test_name=ros_nodes_test
for tool in roscore roslaunch; do
  command -v "$tool" > /dev/null || { echo "$test_name: skipped: no $tool (apt install ros-base)"; exit 77; }
done
dir=$(mktemp -d)
source "$here/../../test_lib.sh"
pids=()
cleanup() {
  [ ${#pids[@]} -eq 0 ] || kill "${pids[@]}" 2> /dev/null || true
  for _ in $(seq 50); do
    [ ${#pids[@]} -eq 0 ] || kill -0 "${pids[@]}" 2> /dev/null || break
    sleep 0.1
  done
  [ ${#pids[@]} -eq 0 ] || kill -9 "${pids[@]}" 2> /dev/null || true
  rm -rf "$dir"
}
trap cleanup EXIT
show() { for f in "$dir"/*.err "$dir"/*.log; do [ -f "$f" ] && { echo "== $f"; tail -15 "$f"; }; done; }

"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet > /dev/null
"$handdb" clip --out "$dir/clip" --script open,grasp,grasp --frames 90 --frames-per-pose 30 \
  --seed 5 > /dev/null
"$handmatch" run --db "$dir/db.h5" --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/clip/cam1.avi" \
  --out "$dir/run.jsonl" --robot udp:127.0.0.1:9 2> "$dir/run.err"
frames=$(wc -l < "$dir/run.jsonl")

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$dir/ros
export ROS_PACKAGE_PATH=$ros_package_path
roscore -p "$port" > "$dir/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  /usr/bin/python3 -c "import rosgraph, sys; sys.exit(not rosgraph.is_master_online())" 2> /dev/null && break
  sleep 0.1
done
/usr/bin/python3 -c "import rosgraph, sys; sys.exit(not rosgraph.is_master_online())" ||
  { show; fail "roscore did not come up"; }

"$sim" --log "$dir/sim.jsonl" > "$dir/sim.pty" 2> "$dir/sim.err" &
pids+=($!)
for _ in $(seq 100); do [ -s "$dir/sim.pty" ] && break; sleep 0.05; done
[ -s "$dir/sim.pty" ] || { show; fail "handrobot-sim gave no pseudo-terminal"; }

/usr/bin/python3 "$here/record_topics.py" "$dir/record.json" "$frames" 60 > "$dir/record.log" 2>&1 &
recorder=$!
pids+=("$recorder")
start=$(date +%s%N)
set +e
timeout 120 roslaunch --wait handpose_ros handpose.launch db:="$dir/db.h5" \
  cam0:="$dir/clip/cam0.avi" cam1:="$dir/clip/cam1.avi" device:="$(head -1 "$dir/sim.pty")" \
  realtime:=true wait_for_subscribers:=1 > "$dir/roslaunch.log" 2>&1
set -e
wait "$recorder" || { cat "$dir/record.log"; fail "the recorder failed"; }
echo "nodes ran for $((($(date +%s%N) - start) / 1000000)) ms; $(cat "$dir/record.log")"
grep -q "handpose_ros.*error\|process has died.*exit code [^0]" "$dir/roslaunch.log" &&
  { show; fail "a node failed"; }
/usr/bin/python3 "$here/check_ros_topics.py" "$dir/record.json" "$dir/run.jsonl" || { show; exit 1; }

# The node on image topics: the clip published as sensor_msgs/Image.
nodes=$ros_package_path/handpose_ros
rosparam delete /handpose  # the launch's parameters (cam0, cam1) stay on the server
/usr/bin/python3 "$here/record_topics.py" "$dir/record_topics.json" "$frames" 60 \
  > "$dir/record.log" 2>&1 &
recorder=$!
pids+=("$recorder")
"$nodes/handpose_ros" __name:=handpose _db:="$dir/db.h5" _wait_for_subscribers:=1 \
  > "$dir/node.log" 2>&1 &
node=$!
pids+=("$node")
PYTHONPATH=$python_module_dir /usr/bin/python3 "$here/publish_clip.py" "$dir/clip/cam0.avi" \
  "$dir/clip/cam1.avi" > "$dir/publish.log" 2>&1 || { show; fail "the publisher failed"; }
wait "$recorder" || { cat "$dir/record.log"; fail "the recorder failed"; }
kill "$node" 2> /dev/null || { cat "$dir/node.log" "$dir/record.log" "$dir/publish.log"; fail "the node on topics ended early"; }
wait "$node" || { show; fail "the node on topics exited $?"; }
echo "on topics: $(cat "$dir/publish.log"), $(cat "$dir/record.log")"
# The robot is not driven here: the read-back is not checked, the rest is.
/usr/bin/python3 "$here/check_ros_topics.py" "$dir/record_topics.json" "$dir/run.jsonl" --no-robot || { cat "$dir/node.log"; exit 1; } ||
  { show; exit 1; }

# The Barrett node's service, from a rospy client, on the same simulated hand.
rosparam delete /barrett
"$nodes/barrett_ros" __name:=barrett _device:="$(head -1 "$dir/sim.pty")" > "$dir/barrett.log" 2>&1 &
barrett=$!
pids+=("$barrett")
PYTHONPATH=$ros_package_path/python /usr/bin/python3 "$here/call_move.py" > "$dir/move.log" 2>&1 ||
  { cat "$dir/move.log" "$dir/barrett.log"; fail "the move service"; }
cat "$dir/move.log"
kill "$barrett"
wait "$barrett" || { cat "$dir/barrett.log"; fail "barrett_ros exited $? on SIGTERM"; }

# Bad parameters: one line naming the parameter, exit 2.
expect 2 "~db: the pose database is required" "$nodes/handpose_ros" __name:=bad1
expect 2 "~device: the BH8's serial device is required" "$nodes/barrett_ros" __name:=bad2
echo "$test_name: ok"

#!/usr/bin/env bash
# Installs every Debian package the project needs to build, test and benchmark.
# Idempotent and non-interactive: a package already installed is left as it is.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format
  python3                # test scripts that read JSON lines
  libassimp-dev          # glTF hand mesh loading
  libosmesa6-dev         # off-screen software rendering (llvmpipe)
  libeigen3-dev          # kinematics and skinning
  libopencv-dev          # image processing and video decoding
  gnome-backgrounds      # photographs for the test sets' photo backgrounds
  gstreamer1.0-plugins-base gstreamer1.0-plugins-good gstreamer1.0-tools # GStreamer camera pipelines
  libhdf5-dev hdf5-tools # the pose database (h5ls/h5dump to look inside)
  libxxhash-dev          # checksums of the database and the build journal
  libtbb-dev             # parallel database build
  libcli11-dev           # command-line parsing
  libfmt-dev libspdlog-dev
  nlohmann-json3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev          # simulated Barrett hand
  libfaiss-dev libhnswlib-dev # benchmark peers for the search
  pybind11-dev python3-dev python3-numpy # the Python module
  ros-base libroscpp-dev libsensor-msgs-dev libtf2-msgs-dev # the ROS nodes
  python3-gencpp python3-genpy # ... their service's generated C++ and Python
  liburdfdom-dev         # the BH8's URDF checked against its MJCF
  python3-rospy python3-sensor-msgs python3-std-msgs python3-tf2-msgs # ... and their test
  slurm-wlm munge        # the cluster scripts' test on a one-node Slurm
  libpcl-dev libfreenect-dev # the RGB-D front end (PCL; a live Kinect v1)
  xvfb x11-apps x11-utils xdotool # the viewer's test: a virtual display, a screenshot, keys
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"

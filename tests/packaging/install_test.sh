#!/usr/bin/env bash
# The package as a user gets it: `cmake --install` into a fresh prefix, the
# installed tools finding their models under the prefix (no source tree), and
# a downstream project (examples/downstream) that finds the installed package,
# opens a database and estimates a frame pair.
set -euo pipefail
build=$1
source_dir=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "install_test: $*"; exit 1; }

cmake --install "$build" --prefix "$dir/prefix" > /dev/null
bin=$dir/prefix/bin
[ -x "$bin/handdb" ] && [ -x "$bin/handmatch" ] || fail "tools not installed"
[ -f "$dir/prefix/share/handpose/models/webxr-generic-hand/LICENSE.md" ] || fail "models not installed"
[ -f "$dir/prefix/lib/cmake/handpose/handposeConfig.cmake" ] || fail "no CMake package"
"$bin/handdb" --version | grep -q "^handdb 0\.2\.0 (commit " || fail "--version: $("$bin/handdb" --version)"
# Run from elsewhere, with the source tree out of reach: the models come from the prefix.
cd "$dir"
env -u HANDPOSE_MODELS "$bin/handdb" build --grid "$dir/prefix/share/handpose/models/grids/small.yaml" \
  --out "$dir/db.h5" --quiet > /dev/null
"$bin/handdb" clip --out "$dir/clip" --frames 20 --seed 3 > /dev/null
"$bin/handdb" render --pose index_pip_flexion=40 --out "$dir/r.png"
"$bin/handdb" render --help | grep -q -- "--mesh TEXT=$dir/prefix/share/handpose/models/" \
  || fail "an installed tool does not take its models from the prefix"

cmake -S "$source_dir/examples/downstream" -B "$dir/example" -G Ninja \
  -DCMAKE_PREFIX_PATH="$dir/prefix" > /dev/null || fail "the example does not configure"
cmake --build "$dir/example" > /dev/null || fail "the example does not build"
"$dir/example/estimate_one" "$dir/db.h5" "$dir/clip" 20 > "$dir/one.txt" || fail "$(cat "$dir/one.txt")"
grep -q "frame 20: hand yes" "$dir/one.txt" && grep -q "index_pip_flexion" "$dir/one.txt" \
  || fail "the example's estimate: $(cat "$dir/one.txt")"
# The Python module, installed beside the libraries, in Debian's python3.
if [ -n "$(ls "$dir"/prefix/lib/python3/dist-packages/handpose*.so 2> /dev/null)" ]; then
  env -u HANDPOSE_MODELS PYTHONPATH="$dir/prefix/lib/python3/dist-packages" /usr/bin/python3 -c "
import numpy as np, handpose
assert handpose.models_dir().startswith('$dir/prefix/share/handpose/models'), handpose.models_dir()
db = handpose.Database('$dir/db.h5')
pairs = list(zip(handpose.FrameSource('$dir/clip/cam0.avi'), handpose.FrameSource('$dir/clip/cam1.avi')))
bg = (np.stack([p[0][0] for p in pairs[:10]]), np.stack([p[1][0] for p in pairs[:10]]))
r = handpose.Estimator(db, bg).estimate(pairs[20][0][0], pairs[20][1][0], pairs[20][0][1])
assert r['hand'] and r['angles'].shape == (21,), r
print('python: frame 20 hand', r['hand'])
" > "$dir/python.txt" 2>&1 || fail "the installed Python module: $(cat "$dir/python.txt")"
fi
# A Debian package of the same tree.
(cd "$build" && cpack -G DEB > "$dir/cpack.txt") || fail "cpack: $(cat "$dir/cpack.txt")"
deb=$(ls "$build"/handpose_*_amd64.deb)
dpkg-deb -c "$deb" > "$dir/deb.txt"
grep -q "bin/handmatch" "$dir/deb.txt" || fail "the .deb lacks handmatch"
dpkg-deb -I "$deb" > "$dir/deb.txt"
grep -q "Depends: .*libopencv-core" "$dir/deb.txt" || fail "the .deb names no dependencies"

# The core alone builds with only its own dependencies (no OSMesa, TBB, CLI11, MuJoCo).
cmake -S "$source_dir" -B "$dir/core" -G Ninja -DHANDPOSE_BUILD_BUILDER=OFF \
  -DHANDPOSE_BUILD_MATCHER=OFF -DHANDPOSE_BUILD_SIMULATOR=OFF -DHANDPOSE_BUILD_TESTS=OFF \
  > "$dir/core.txt" 2>&1 || fail "core-only configure: $(tail -5 "$dir/core.txt")"
if grep -q "^OSMESA_FOUND:INTERNAL=1\|^TBB_DIR:\|^MUJOCO_LIBRARY:\|^CLI11_DIR:" \
  "$dir/core/CMakeCache.txt"; then
  fail "the core-only configure looked for an optional dependency"
fi
cmake --build "$dir/core" > "$dir/core.txt" 2>&1 || fail "core-only build: $(tail -5 "$dir/core.txt")"
[ -f "$dir/core/lib/libhandpose_database.so" ] || fail "core-only build made no database library"
echo "install_test: ok"

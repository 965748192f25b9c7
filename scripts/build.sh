#!/usr/bin/env bash
# Installs the dependencies and builds the project (Release) into build/: every
# part, the benchmarks and their FAISS/hnswlib peers included. HANDPOSE_WERROR=ON
# (CI sets it) makes warnings errors.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DHANDPOSE_BUILD_BENCHMARKS=ON \
  -DHANDPOSE_WITH_FAISS=ON -DHANDPOSE_WERROR="${HANDPOSE_WERROR:-OFF}" > /dev/null
cmake --build build --parallel "$(nproc)"

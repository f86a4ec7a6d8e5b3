#!/usr/bin/env bash
# Configures and builds hotrack in build/ (Release). Extra arguments go to CMake's configure,
# e.g. scripts/build.sh -DHOTRACK_SANITIZE=ON. BUILD_DIR overrides the folder.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-"$root/build"}
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build_dir" -j"$(nproc)"

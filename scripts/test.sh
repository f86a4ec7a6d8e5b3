#!/usr/bin/env bash
# README command (b): installs what is needed, builds, and runs the whole default test suite
# through ctest. Long accuracy runs carry the ctest label "long" and are left out here; run
# them with: ctest --test-dir build -L long
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "${BUILD_DIR:-$root/build}" --output-on-failure -j"$(nproc)" -LE long

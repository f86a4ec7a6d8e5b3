#!/usr/bin/env bash
# README command (b): installs what is needed, builds, and runs the whole default test suite
# through ctest. Long accuracy runs carry the ctest label "long" and are left out here; run
# them with: ctest --test-dir build -L long
# HOTRACK_CHECK=1 adds the sanitizer stage (scripts/check.sh asan: the fuzz targets' short runs
# and the readers' and bad-input tests under ASan + UBSan; 443 s on two cores). It is off by
# default, so CI does not run it: with it the suite took 26 min here (about 21 on an idle
# machine), past the 20 minutes CI is kept under. The TSan stage: bash scripts/check.sh tsan.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "${BUILD_DIR:-$root/build}" --output-on-failure -j"$(nproc)" -LE long
if [ "${HOTRACK_CHECK:-0}" = 1 ]; then
  start=$SECONDS
  bash "$root/scripts/check.sh" asan
  echo "test.sh: sanitizer stage took $((SECONDS - start)) s"
fi

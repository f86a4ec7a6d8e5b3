#!/usr/bin/env bash
# README command (b): installs what is needed, builds, and runs the whole default test suite
# through ctest, then its sanitizer stage (scripts/check.sh asan: the fuzz targets' short runs
# and the readers' and bad-input tests under ASan + UBSan). The TSan stage (check.sh tsan: a
# third build of the library) is left out to keep the whole well under 20 minutes on two
# cores; run it with: bash scripts/check.sh tsan. Long accuracy runs
# carry the ctest label "long" and are left out here; run them with: ctest --test-dir build -L long
# HOTRACK_CHECK=0 leaves the sanitizer stage out (a quicker local run; CI always runs it).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "${BUILD_DIR:-$root/build}" --output-on-failure -j"$(nproc)" -LE long
if [ "${HOTRACK_CHECK:-1}" != 0 ]; then
  start=$SECONDS
  bash "$root/scripts/check.sh" asan
  echo "test.sh: sanitizer stage took $((SECONDS - start)) s"
fi

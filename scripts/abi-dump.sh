#!/usr/bin/env bash
# Writes a release's ABI for scripts/abi-check.sh: builds the library of git revision REV
# (Release with -g, as the suite builds it) in a scratch tree and dumps it with abidw,
# restricted to the public headers.
#   scripts/abi-dump.sh REV OUT.abi.xz     e.g. scripts/abi-dump.sh v0.2.0 abi/libhotrack-0.2.0.abi.xz
# Takes a few minutes (one library build). Needs abigail-tools (scripts/setup.sh installs it).
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 REV OUT.abi.xz" >&2
  exit 2
fi
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
rev=$1
out=$(realpath -m "$2")
scratch=$(mktemp -d)
trap 'git -C "$root" worktree remove --force "$scratch/src" >/dev/null 2>&1 || true; rm -rf "$scratch"' EXIT
git -C "$root" worktree add --detach "$scratch/src" "$rev" >/dev/null
cmake -S "$scratch/src" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release -DHOTRACK_PYTHON=OFF \
  -DHOTRACK_ABI_DEBUG_INFO=ON -DCMAKE_CXX_FLAGS=-g >/dev/null
cmake --build "$scratch/build" -j"$(nproc)" --target hotrack >/dev/null
lib=$(find "$scratch/build/lib" -name 'libhotrack.so.*.*.*' | head -n1)
abidw --headers-dir "$scratch/src/include/hotrack" --no-corpus-path --no-comp-dir-path \
  --no-show-locs "$lib" | xz -9 -T"$(nproc)" >"$out"
echo "abi-dump: $rev ($(basename "$lib")) -> $out ($(wc -c <"$out") bytes)"

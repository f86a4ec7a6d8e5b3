#!/usr/bin/env bash
# README command (a): installs what is needed, builds, and runs the main job.
# The main job today writes a small synthetic sequence through the library's writer
# (out/demo: depth, colour and label PNGs, sequence.yaml, groundtruth.csv), reads it back
# through the library, and describes it with `hotrack info`.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
out=${1:-"$root/out/demo"}
rm -rf "$out"
"$root/build/examples/write_sequence" "$out" 60
"$root/build/bin/hotrack" info "$out"
echo "demo: results in $out (depth/, color/, labels/ are PNG pictures of every frame)"

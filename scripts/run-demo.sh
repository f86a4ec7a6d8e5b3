#!/usr/bin/env bash
# README command (a): installs what is needed, builds, and runs the main job: generates the six
# benchmark sequences (rendered hand and object with sensor noise, ground truth, labels), tracks
# each with `hotrack track` (the defaults: automatic initialisation, the shipped forests; the sequences' labels/ are
# used only to evaluate), and evaluates them
# with `hotrack eval`: the paper's Table 1 on the console and in accuracy.json, the Fig. 4b
# consistency plot, overlay pictures of the tracked skeleton and object, and a video per
# sequence.
#
#   bash scripts/run-demo.sh [OUT_DIR]     # default out/demo
#   FRAMES=60 bash scripts/run-demo.sh     # the first 60 frames of each sequence only
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
hotrack="$root/build/bin/hotrack"
out=${1:-"$root/out/demo"}
rm -rf "$out"
"$hotrack" synth benchmark --out "$out/sequences" --frames "${FRAMES:-0}"
for s in Rigid Rotate Occlusion Grasp1 Grasp2 Pinch; do
  "$hotrack" track "$out/sequences/$s" --out "$out/tracked/$s" --overlay-every 5 \
    --video "$out/tracked/$s/overlay.avi"
done
"$hotrack" eval "$out/sequences" "$out/tracked" --json "$out/accuracy.json" \
  --plot "$out/consistency.png"
echo "demo: sequences in $out/sequences; per sequence tracked.csv, summary.json, overlay/ and"
echo "      overlay.avi in $out/tracked/<name>; the table in $out/accuracy.json; the plot"
echo "      $out/consistency.png"

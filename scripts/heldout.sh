#!/usr/bin/env bash
# The held-out set of issue 18 §4, by one command with fixed seeds: the six scripts drawn with
# the WebXR mesh hand (models/meshes; no shipped forest was trained on it), a person behind the
# hand and things on a table (seed 12), at 320x240 and at 640x480 (the same field of view),
# tracked from scratch with oracle labels and with the shipped forests. Report it; never choose
# a weight or a rule by it. Needs a build (scripts/build.sh); writes OUT/320x240 and
# OUT/640x480 as scripts/accuracy.sh does.
#
#   bash scripts/heldout.sh [OUT_DIR]          # default out/heldout
#   FRAMES=60 bash scripts/heldout.sh          # the first 60 frames of each sequence only
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-"$root/out/heldout"}
mesh="$root/models/meshes/webxr-generic-hand/right.glb"
for resolution in 320x240 640x480; do
  echo "== held-out set, $resolution =="
  SYNTH_FLAGS="--seed 12 --hand-mesh $mesh --distractors person,table --resolution $resolution" \
    CONFIGS="${CONFIGS:-full forest}" bash "$root/scripts/accuracy.sh" "$out/$resolution"
done

#!/usr/bin/env bash
# The held-out set of issue 18 §4, by one command with fixed seeds: the six scripts drawn with
# the LibHand mesh hand (models/meshes/libhand; no forest is trained on it: the training sets of
# scripts/train-forests.sh use the capsule and the WebXR hands), a person behind the
# hand and things on a table (seed 12), at 320x240 and at 640x480 (the same field of view),
# tracked from scratch with oracle labels and with the shipped forests. Report it; never choose
# a weight or a rule by it. Needs a build (scripts/build.sh); writes OUT/320x240 and
# OUT/640x480 as scripts/accuracy.sh does.
#
#   bash scripts/heldout.sh [OUT_DIR]          # default out/heldout
#   FRAMES=60 bash scripts/heldout.sh          # the first 60 frames of each sequence only
#   HELDOUT_MESH=models/meshes/webxr-generic-hand/right.glb bash scripts/heldout.sh OUT
#                                              # the set as it was before 2026-12-25 (WebXR)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-"$root/out/heldout"}
mesh=${HELDOUT_MESH:-"$root/models/meshes/libhand/right.glb"}
for resolution in 320x240 640x480; do
  echo "== held-out set, $resolution =="
  SYNTH_FLAGS="--seed 12 --hand-mesh $mesh --distractors person,table --resolution $resolution" \
    CONFIGS="${CONFIGS:-full forest}" bash "$root/scripts/accuracy.sh" "$out/$resolution"
done

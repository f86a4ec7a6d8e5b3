#!/usr/bin/env bash
# Trains the forests of issue 18 §3 from scratch: a training set with two hand geometries (the
# capsule hand and, in a share of the images, the WebXR mesh hand of models/meshes), a person
# behind the hand and things on the table in a share of them, hand scales 0.8-1.2; then layer
# one (hand / arm / background) and the part forests. Resumable: a step whose output exists is
# skipped, so the script can be run again after an interruption. Needs a build.
#
#   bash scripts/train-forests.sh WORK_DIR [MODEL_DIR]   # MODEL_DIR default WORK_DIR/forest
#
# The held-out set (scripts/heldout.sh) must use a hand geometry that is not in this training set.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
hotrack=${HOTRACK:-"${BUILD_DIR:-$root/build}/bin/hotrack"}
work=${1:?usage: train-forests.sh WORK_DIR [MODEL_DIR]}
models=${2:-"$work/forest"}
count=${COUNT:-12000}
mkdir -p "$work" "$models"
set_dir="$work/train_mix"
if [ ! -f "$set_dir/training.yaml" ]; then
  rm -rf "$set_dir"
  "$hotrack" synth training --out "$set_dir" --count "$count" --seed 3 \
    --hand-mesh "$root/models/meshes/webxr-generic-hand/right.glb" --hand-mesh-share 0.4 \
    --person 0.4 --table-objects 0.6 --hand-scale 0.8,1.2
fi
if [ ! -f "$models/hand_arm.htf" ]; then
  "$hotrack" train-forest "$set_dir" --out "$work/layer1" --layers hand-arm --min-samples 80 \
    --seed 1
  cp "$work/layer1/hand_arm.htf" "$models/hand_arm.htf"
fi
if [ ! -f "$models/parts_any.htf" ]; then
  "$hotrack" train-forest "$set_dir" --out "$work/layer2" --layers parts --min-samples 80 \
    --any-images 4000 --seed 1
  cp "$work/layer2"/parts_*.htf "$models/"
fi
ls -l "$models"

#!/usr/bin/env bash
# The tracker's accuracy on the six generated benchmark sequences (issue 7 §6, paper §8):
# generates them with sensor noise and hand sizes that differ from the model, tracks each from
# scratch (automatic initialisation, oracle part labels from labels/; the configurations
# `forest` and `no-viewpoint` use the shipped forests instead), and evaluates: the
# paper's Table 1 and the Fig. 4b plot per configuration, then an ablation table in the manner
# of Fig. 6. Needs a build (scripts/build.sh).
#
#   bash scripts/accuracy.sh [OUT_DIR]          # default out/accuracy
#   FRAMES=60 bash scripts/accuracy.sh          # the first 60 frames of each sequence only
#   CONFIGS="full no-semantic" bash scripts/accuracy.sh
#   EXTRA_FLAGS="--labels forest" CONFIGS="full no-semantic" bash scripts/accuracy.sh OUT
#                                               # flags added to every configuration's run
#   SYNTH_FLAGS="--seed 11 --distractors person,table" bash scripts/accuracy.sh OUT
#                                               # flags of the sequences' synth (a new OUT)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
hotrack=${HOTRACK:-"${BUILD_DIR:-$root/build}/bin/hotrack"}
out=${1:-"$root/out/accuracy"}
frames=${FRAMES:-0}
configs=${CONFIGS:-"full forest no-viewpoint forest-keep-plane forest-gd data-only no-semantic no-occlusion no-contact no-coverage hand-beta-0.3 no-object-turns every-turn no-temporal align-only label-only raw-eq5 gd from-truth"}

flags_of() {
  case "$1" in
    full) echo "" ;;
    forest) echo "--labels forest" ;;  # the shipped forests instead of the true labels
    no-viewpoint) echo "--labels forest --no-viewpoint-selection" ;;  # parts_any.htf always
    forest-keep-plane) echo "--labels forest --keep-plane" ;;  # the table stays in the forests' input
    forest-gd) echo "--labels forest --optimizer gd" ;;  # the forests with the paper's gradient descent
    data-only) echo "--data-only" ;;
    no-semantic) echo "--no-semantic" ;;
    no-occlusion) echo "--no-occlusion" ;;
    no-contact) echo "--no-contact" ;;
    no-coverage) echo "--weight coverage=0" ;;  # without E_d, the data-coverage term
    hand-beta-0.3) echo "--self-overlap-weight 0.3" ;;  # the hand's β as the object's (0.3)
    no-object-turns) echo "--no-object-turns" ;;  # without the object's quarter-turn check
    every-turn) echo "--object-turn-min-difference 0" ;;  # turns also between near-equal edges
    no-temporal) echo "--no-temporal" ;;
    raw-eq5) echo "--raw-alignment" ;;  # E_a as Eq. 5 is written: mm³, β = 1
    align-only) echo "--proposals align" ;;
    label-only) echo "--proposals label" ;;
    gd) echo "--optimizer gd" ;;  # the paper's gradient descent instead of L-BFGS
    from-truth) echo "--init-from-groundtruth" ;;  # tracking alone, without initialisation
    truth-every-frame) echo "--truth-every-frame" ;;  # analysis: one frame from its truth, no drift
    *) echo "accuracy: unknown configuration $1" >&2; exit 2 ;;
  esac
}

mkdir -p "$out"
if [ ! -f "$out/sequences/Pinch/sequence.yaml" ] || [ "${REGENERATE:-0}" = 1 ]; then
  # shellcheck disable=SC2086  # SYNTH_FLAGS is a list of flags
  "$hotrack" synth benchmark --out "$out/sequences" --frames "$frames" ${SYNTH_FLAGS:-}
fi
sequences=(Rigid Rotate Occlusion Grasp1 Grasp2 Pinch)
summary="$out/ablation.txt"
printf "%-14s %14s %14s %14s %10s %10s\n" configuration fingertips_mm object_mm combined_mm \
  "<=30mm" median_ms > "$summary"
for config in $configs; do
  flags=$(flags_of "$config")
  # The oracle (the sequences' labels/) only by name: `hotrack track` defaults to the forests.
  case " $flags ${EXTRA_FLAGS:-} " in
    *" --labels "*) ;;
    *) flags="--labels oracle $flags" ;;
  esac
  overlay=0
  if [ "$config" = full ]; then overlay=10; fi
  for s in "${sequences[@]}"; do
    # shellcheck disable=SC2086
    "$hotrack" track "$out/sequences/$s" --out "$out/$config/$s" --quiet \
      --overlay-every "$overlay" $flags ${EXTRA_FLAGS:-} > /dev/null
  done
  echo "== $config =="
  "$hotrack" eval "$out/sequences" "$out/$config" --json "$out/$config.json" \
    --plot "$out/$config.png" | tee "$out/$config.txt"
  /usr/bin/python3 - "$out/$config.json" "$out/$config" "$config" >> "$summary" <<'PY'
import json, statistics, sys
report = json.load(open(sys.argv[1]))
ms = []
for seq in ("Rigid", "Rotate", "Occlusion", "Grasp1", "Grasp2", "Pinch"):
    ms.append(json.load(open(f"{sys.argv[2]}/{seq}/summary.json"))["median_ms"])
def f(v):
    return "n/a" if v is None else f"{v:.1f}"
below = report["fraction_below_mm"]["30"]
print(f"{sys.argv[3]:<14} {f(report['fingertips_mm']):>14} {f(report['object_mm']):>14} "
      f"{f(report['combined_mm']):>14} {100 * (below or 0):>9.1f}% {statistics.median(ms):>10.2f}")
PY
done
echo
echo "== ablation (all frames of the six sequences; goal: combined <= 10 mm, >= 98 % under 30 mm) =="
cat "$summary"
if [ -f "$out/full.json" ] && [ -f "$out/forest.json" ]; then
  # Issue 8's goal: the forests' combined error within 2 mm of the oracle's, same tracker.
  /usr/bin/python3 - "$out/full.json" "$out/forest.json" <<'PY'
import json, sys
oracle = json.load(open(sys.argv[1]))["combined_mm"]
forest = json.load(open(sys.argv[2]))["combined_mm"]
gap = forest - oracle
print(f"forests against oracle labels: {forest:.1f} against {oracle:.1f} mm, {gap:+.1f} mm "
      f"(goal <= 2 mm): {'met' if gap <= 2.0 else 'NOT met'}")
PY
fi
if [ "${CHECK_GOAL:-0}" = 1 ] && [ -f "$out/full.json" ]; then
  /usr/bin/python3 - "$out/full.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
combined, below = r["combined_mm"], r["fraction_below_mm"]["30"]
ok = combined is not None and combined <= 10.0 and below is not None and below >= 0.98
print(f"goal (combined <= 10 mm, >= 98 % under 30 mm): combined {combined:.1f} mm, "
      f"{100 * below:.1f} % under 30 mm: {'met' if ok else 'NOT met'}")
sys.exit(0 if ok else 1)
PY
fi
